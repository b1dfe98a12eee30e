// demcal.biaxial: the biaxial suite of `demcal biaxial` (calibration/biaxial_suite.h) from
// Python, from the same arguments through the same translation (apps/biaxial_options.h), so
// it runs the same tests and gives the same numbers, and with `out` writes the same files.
//
//   r = demcal.biaxial("data/materials/li2022.toml", profile="fast", pressures_mpa=[10, 40])
//   r["envelope"]["cohesion"], r["envelope"]["friction_angle_deg"]   # [Pa], [deg]
//   r["table"]["peak_deviator"]                                       # numpy, one per test
//
// The keyword arguments are the command's options with '-' as '_' (docs/python.md lists
// them); an unknown one is a TypeError naming it. The result is summary.json's dict
// (calibration/suite_report.h), to which demcal/__init__.py adds the per-test table.
// The suite releases the GIL; progress(test, done, total) is called (with the GIL) as each
// test finishes, from the worker that ran it.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <functional>
#include <map>
#include <string>

#include "biaxial_options.h"
#include "calibration/suite_report.h"
#include "experiments/material/material_file.h"
#include "py_bindings.h"
#include "py_interrupt.h"
#include "py_options.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

using cli::BiaxialArguments;

// The arguments Python may set, by name, each with its setter.
const Setters<BiaxialArguments>& setters() {
  static const Setters<BiaxialArguments> s = {
      {"pressures_mpa", [](BiaxialArguments& a, const py::handle& v) { a.pressures_mpa = v.cast<std::vector<double>>(); }},
      {"seed", [](BiaxialArguments& a, const py::handle& v) { a.seed = v.cast<uint64_t>(); }},
      {"seeds", [](BiaxialArguments& a, const py::handle& v) { a.seeds = v.cast<int>(); }},
      {"width", [](BiaxialArguments& a, const py::handle& v) { a.width = v.cast<double>(); }},
      {"height", [](BiaxialArguments& a, const py::handle& v) { a.height = v.cast<double>(); }},
      {"compaction_mpa", [](BiaxialArguments& a, const py::handle& v) { a.compaction_mpa = v.cast<double>(); }},
      {"preparation_friction", [](BiaxialArguments& a, const py::handle& v) { a.preparation_friction = v.cast<double>(); }},
      {"profile", [](BiaxialArguments& a, const py::handle& v) { a.profile = v.cast<std::string>(); }},
      {"strain_rate", [](BiaxialArguments& a, const py::handle& v) { a.strain_rate = v.cast<double>(); }},
      {"max_strain", [](BiaxialArguments& a, const py::handle& v) { a.max_strain = v.cast<double>(); }},
      {"post_peak_stop", [](BiaxialArguments& a, const py::handle& v) { a.post_peak_stop = v.cast<double>(); }},
      {"dt", [](BiaxialArguments& a, const py::handle& v) { a.dt = v.cast<double>(); }},
      {"dt_retries", [](BiaxialArguments& a, const py::handle& v) { a.dt_retries = v.cast<int>(); }},
      {"averaging_steps", [](BiaxialArguments& a, const py::handle& v) { a.averaging_steps = v.cast<int>(); }},
      {"boundary", [](BiaxialArguments& a, const py::handle& v) { a.boundary = v.cast<std::string>(); }},
      {"membrane_stiffness", [](BiaxialArguments& a, const py::handle& v) { a.membrane_stiffness = v.cast<double>(); }},
      {"membrane_ends", [](BiaxialArguments& a, const py::handle& v) { a.membrane_ends = v.cast<std::string>(); }},
      {"wall_friction", [](BiaxialArguments& a, const py::handle& v) { a.wall_friction = v.cast<double>(); }},
      {"gravity", [](BiaxialArguments& a, const py::handle& v) { a.gravity = v.cast<double>(); }},
      {"bond_after_confinement", [](BiaxialArguments& a, const py::handle& v) { a.bond_after_confinement = v.cast<bool>(); }},
      {"threads", [](BiaxialArguments& a, const py::handle& v) { a.threads = v.cast<int>(); }},
      {"jobs", [](BiaxialArguments& a, const py::handle& v) { a.jobs = v.cast<int>(); }},
  };
  return s;
}

// The command line's checks of the choices (CLI::IsMember there).
void check_choice(const std::string& key, const std::string& value,
                  std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* c : allowed) {
    if (value == c) return;
    list += std::string(list.empty() ? "" : ", ") + c;
  }
  throw py::value_error("biaxial: " + key + " = '" + value + "': must be one of " + list);
}

}  // namespace

void register_biaxial(py::module_& m) {
  m.def(
      "_biaxial",
      [](py::object material_arg, std::optional<std::filesystem::path> out, py::object progress,
         py::kwargs kwargs) {
        BiaxialArguments a;
        const material::DemMaterial mat = material_argument(material_arg, &a.material);
        apply_kwargs("biaxial", setters(), a, kwargs);
        // The command line's checks (biaxial_command.cpp).
        for (double p : a.pressures_mpa) check_positive("biaxial", "pressures_mpa", p);
        if (a.seeds < 1) throw py::value_error("biaxial: seeds must be >= 1");
        check_positive("biaxial", "width", a.width);
        check_positive("biaxial", "height", a.height);
        check_positive("biaxial", "compaction_mpa", a.compaction_mpa);
        check_non_negative("biaxial", "preparation_friction", a.preparation_friction);
        check_positive("biaxial", "strain_rate", a.strain_rate);
        check_range("biaxial", "max_strain", a.max_strain, 1e-9, 0.999, false);
        check_range("biaxial", "post_peak_stop", a.post_peak_stop, 0.0, 0.999, false);
        check_positive("biaxial", "dt", a.dt);
        if (a.dt_retries < 0) throw py::value_error("biaxial: dt_retries must be >= 0");
        if (a.averaging_steps < 0) throw py::value_error("biaxial: averaging_steps must be >= 1 (0: the default, 100)");
        check_non_negative("biaxial", "membrane_stiffness", a.membrane_stiffness);
        check_non_negative("biaxial", "wall_friction", a.wall_friction);
        check_non_negative("biaxial", "gravity", a.gravity);
        if (a.threads < 0 || a.jobs < 0) throw py::value_error("biaxial: threads and jobs must be >= 0");
        check_choice("profile", a.profile, {"paper", "fast"});
        check_choice("boundary", a.boundary, {"rigid", "membrane"});
        check_choice("membrane_ends", a.membrane_ends, {"free", "anchored", "clamped"});
        const calibration::BiaxialSuiteOptions o = cli::biaxial_suite_options(a, mat);
        std::string problem;
        if (!o.IsValid(&problem)) throw py::value_error("biaxial: " + problem);
        calibration::SuiteProgress on_test;
        if (!progress.is_none())
          on_test = [&progress](const calibration::SuiteTest& t, int done, int total) {
            py::gil_scoped_acquire acquire;
            try {
              progress(py::dict(py::arg("seed") = t.seed,
                              py::arg("confining_pressure") = t.confining_pressure,
                              py::arg("termination") = biaxial::to_string(t.result.summary.termination),
                              py::arg("peak_deviator") = t.result.peak_deviator),
                       done, total);
            } catch (py::error_already_set& e) {
              // An exception cannot cross the suite's worker threads: Python reports it as
              // unraisable (on stderr) and the suite goes on.
              e.discard_as_unraisable("demcal.biaxial progress callback");
            }
          };
        // Ctrl-C cancels the tests in progress (py_interrupt.h): then nothing is written.
        const calibration::BiaxialSuiteResult r = run_interruptible([&] {
          calibration::BiaxialSuiteResult r = calibration::run_biaxial_suite(mat, o, on_test);
          if (out && r.status != calibration::BiaxialSuiteResult::kInvalidInput && !cancellation_requested())
            cli::write_biaxial_outputs(mat, a.material, r, o, *out);
          return r;
        });
        if (r.status == calibration::BiaxialSuiteResult::kInvalidInput)
          throw py::value_error("biaxial: " + r.message);
        return json_to_python(calibration::suite_summary_json(r, o, a.material));
      },
      py::arg("material"), py::arg("out") = py::none(), py::arg("progress") = py::none());
}

}  // namespace demcal::python
