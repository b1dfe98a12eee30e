// demcal.Objective: a calibration campaign's objective as a Python callable, so that a
// user's own optimiser or sampler (scipy.optimize, SALib, GrainLearning) drives demcal's
// laboratory tests (calibration/objective.h: micro-parameters -> material -> the campaign's
// tests on its fixed specimen seeds -> observables -> weighted residuals).
//
//   f = demcal.Objective("data/calibrations/li2022.toml", quick=True, log="evals.csv")
//   e = f(f.start)          # {"status", "observables", "residuals", "objective", ...}
//   scipy.optimize.least_squares(lambda x: f(x)["residuals"], f.start, bounds=f.bounds)
//
// Values are physical, in the units of the material keys (f.parameters lists them). With
// `log`, every evaluation is appended to that evaluations.csv (calibration/evaluation_log.h,
// the campaign's format) as it completes, and a point already in the log is taken from it
// instead of being run again (so an interrupted study resumes where it stopped). A failed
// evaluation (an invalid material, a test that did not converge) is a record with status
// other than "ok" and NaN objective, never an exception. Calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>

#include "calibration/campaign_config.h"
#include "calibration/objective.h"
#include "py_bindings.h"
#include "py_interrupt.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

struct PyObjective {
  calibration::CampaignConfig config;
  std::unique_ptr<calibration::EvaluationLog> log;
  std::unique_ptr<calibration::SuiteObjective> f;
};

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) a.mutable_at(k) = v[k];
  return a;
}

py::dict evaluation_dict(const calibration::SuiteObjective& f, const calibration::Evaluation& e) {
  const calibration::EvaluationRecord& r = e.record;
  py::dict observables;
  const std::vector<calibration::LogColumn> cols = f.observable_columns();
  for (std::size_t k = 0; k < cols.size() && k < r.observables.size(); ++k)
    observables[py::str(cols[k].name)] = r.observables[k];
  return py::dict(py::arg("status") = r.status, py::arg("message") = r.message,
                  py::arg("parameters") = to_array(r.parameters),
                  py::arg("observables") = observables, py::arg("residuals") = to_array(r.residuals),
                  py::arg("objective") = r.objective, py::arg("wall_time_s") = r.wall_time_s,
                  py::arg("from_log") = e.from_log, py::arg("index") = r.index);
}

std::vector<double> checked_point(const PyObjective& o, const std::vector<double>& values) {
  const auto n = static_cast<std::size_t>(o.config.space.size());
  if (values.size() != n)
    throw py::value_error("Objective: " + std::to_string(values.size()) + " values for " +
                          std::to_string(n) + " parameters");
  return values;
}

}  // namespace

void register_objective(py::module_& m) {
  py::class_<PyObjective>(m, "Objective",
                          "A campaign's objective as a callable: values (physical, "
                          "parameter order) -> dict of status, observables, residuals, objective.")
      .def(py::init([](const std::filesystem::path& campaign, bool quick,
                       std::optional<std::filesystem::path> log, bool resume) {
             PyObjective o;
             o.config = calibration::read_campaign_config(campaign, quick);
             const calibration::CampaignConfig& c = o.config;
             if (log) {
               const calibration::SuiteObjective probe(c.material, c.space, c.targets, c.tests, nullptr);
               o.log = std::make_unique<calibration::EvaluationLog>(
                   *log, probe.parameter_columns(), probe.observable_columns(), resume,
                   "Python objective of campaign " + c.name + " (" + c.file.string() + ")",
                   c.tests.suite.seeds.size() > 1);
             }
             o.f = std::make_unique<calibration::SuiteObjective>(c.material, c.space, c.targets,
                                                                 c.tests, o.log.get());
             return o;
           }),
           py::arg("campaign"), py::arg("quick") = false, py::arg("log") = py::none(),
           py::arg("resume") = true,
           "Reads a campaign file (docs/calibration.md; quick: its [quick] preset). log: an "
           "evaluations.csv to append to (and, with resume, to take known points from).")
      .def(
          "__call__",
          [](PyObjective& o, const std::vector<double>& values) {
            const std::vector<double> x = checked_point(o, values);
            const calibration::Evaluation e = run_interruptible([&] { return o.f->evaluate(x); });
            return evaluation_dict(*o.f, e);
          },
          py::arg("values"), "Evaluates one point (physical values in parameter order).")
      .def(
          "evaluate_batch",
          [](PyObjective& o, const std::vector<std::vector<double>>& points) {
            for (const auto& p : points) checked_point(o, p);
            const std::vector<calibration::Evaluation> es =
                run_interruptible([&] { return o.f->evaluate_batch(points); });
            py::list out;
            for (const auto& e : es) out.append(evaluation_dict(*o.f, e));
            return out;
          },
          py::arg("points"),
          "Evaluates several points at once, spread over the cores; results in the order given.")
      .def_property_readonly(
          "parameters",
          [](const PyObjective& o) {
            py::list out;
            const std::vector<calibration::LogColumn> cols = o.f->parameter_columns();
            for (std::size_t k = 0; k < cols.size(); ++k) {
              const calibration::Parameter& p = o.config.space.parameters[k];
              out.append(py::dict(py::arg("name") = p.name, py::arg("unit") = cols[k].unit,
                                  py::arg("lower") = p.lower, py::arg("upper") = p.upper,
                                  py::arg("scaling") = calibration::to_string(p.scaling),
                                  py::arg("start") = o.config.start[k]));
            }
            return out;
          },
          "The parameters: name (material key), unit, lower, upper, scaling, start")
      .def_property_readonly("start", [](const PyObjective& o) { return to_array(o.config.start); },
                             "The campaign's start point (physical values)")
      .def_property_readonly(
          "bounds",
          [](const PyObjective& o) {
            std::vector<double> lo, hi;
            for (const calibration::Parameter& p : o.config.space.parameters) {
              lo.push_back(p.lower);
              hi.push_back(p.upper);
            }
            return py::make_tuple(to_array(lo), to_array(hi));
          },
          "(lower, upper) arrays, as scipy.optimize takes them")
      .def_property_readonly(
          "targets",
          [](const PyObjective& o) {
            py::list out;
            const std::vector<calibration::LogColumn> cols = o.f->observable_columns();
            for (std::size_t k = 0; k < cols.size(); ++k) {
              const calibration::Target& t = o.config.targets.targets[k];
              out.append(py::dict(py::arg("observable") = t.observable, py::arg("unit") = cols[k].unit,
                                  py::arg("value") = t.value, py::arg("tolerance") = t.tolerance,
                                  py::arg("weight") = t.weight));
            }
            return out;
          },
          "The targets: observable, unit, value, tolerance, weight (residual = weight x "
          "(observable - value) / tolerance)")
      .def("material", [](const PyObjective& o, const std::vector<double>& values) {
        return o.f->material(checked_point(o, values));
      }, py::arg("values"), "The material of a point")
      .def_property_readonly("simulations_run", [](const PyObjective& o) { return o.f->simulations_run(); });
}

}  // namespace demcal::python
