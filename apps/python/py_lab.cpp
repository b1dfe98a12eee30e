// demcal._ucs, _brazilian, _repose: the laboratory tests of `demcal ucs`, `demcal brazilian`
// and `demcal repose` (experiments/lab; docs/lab-tests.md) from Python, from the same
// arguments through the same translation (apps/lab_options.h), so they run the same tests and,
// with `out`, write the same files. demcal/__init__.py wraps them as demcal.ucs, demcal.brazilian
// and demcal.repose and adds the per-seed table.
//
// The result is summary.json's dict (lab::lab_summary_json; SI units, undefined numbers None)
// with, in each seed's entry, "curve_data" and "table_data": the curve and tables as dicts of
// numpy arrays keyed by their column names with units ("axial_strain[-]", "axial_stress[Pa]").
// The seeds run with the GIL released; progress(seed, done, total) is called (with the GIL) as
// each seed finishes, from the worker that ran it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "lab_options.h"
#include "experiments/material/material_file.h"
#include "py_bindings.h"
#include "py_interrupt.h"
#include "py_options.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

using cli::BrazilianArguments;
using cli::LabArguments;
using cli::ReposeArguments;
using cli::UcsArguments;

// Options of every lab test (repose: not the platen ones, see lab_options.h).
template <typename A>
void add_seed_setters(Setters<A>& s) {
  s["seed"] = [](A& a, const py::handle& v) { a.seed = v.cast<uint64_t>(); };
  s["seeds"] = [](A& a, const py::handle& v) { a.seeds = v.cast<int>(); };
  s["threads"] = [](A& a, const py::handle& v) { a.threads = v.cast<int>(); };
  s["jobs"] = [](A& a, const py::handle& v) { a.jobs = v.cast<int>(); };
}
template <typename A>
void add_platen_setters(Setters<A>& s) {
  add_seed_setters(s);
  s["compaction_mpa"] = [](A& a, const py::handle& v) { a.compaction_mpa = v.cast<double>(); };
  s["dt"] = [](A& a, const py::handle& v) { a.dt = v.cast<double>(); };
  s["dt_retries"] = [](A& a, const py::handle& v) { a.dt_retries = v.cast<int>(); };
  s["wall_friction"] = [](A& a, const py::handle& v) { a.wall_friction = v.cast<double>(); };
  s["seating_mpa"] = [](A& a, const py::handle& v) { a.seating_mpa = v.cast<double>(); };
  s["post_peak_stop"] = [](A& a, const py::handle& v) { a.stop_fraction = v.cast<double>(); };
}

const Setters<UcsArguments>& ucs_setters() {
  static const Setters<UcsArguments> s = [] {
    Setters<UcsArguments> m;
    add_platen_setters(m);
    m["strain_rate"] = [](UcsArguments& a, const py::handle& v) { a.strain_rate = v.cast<double>(); };
    m["width"] = [](UcsArguments& a, const py::handle& v) { a.width = v.cast<double>(); };
    m["height"] = [](UcsArguments& a, const py::handle& v) { a.height = v.cast<double>(); };
    m["max_strain"] = [](UcsArguments& a, const py::handle& v) { a.max_strain = v.cast<double>(); };
    return m;
  }();
  return s;
}

const Setters<BrazilianArguments>& brazilian_setters() {
  static const Setters<BrazilianArguments> s = [] {
    Setters<BrazilianArguments> m;
    add_platen_setters(m);
    m["loading_rate"] = [](BrazilianArguments& a, const py::handle& v) { a.loading_rate = v.cast<double>(); };
    m["diameter"] = [](BrazilianArguments& a, const py::handle& v) { a.diameter = v.cast<double>(); };
    m["ucs"] = [](BrazilianArguments& a, const py::handle& v) {
      a.ucs_summary = v.cast<std::filesystem::path>().string();
    };
    return m;
  }();
  return s;
}

const Setters<ReposeArguments>& repose_setters() {
  static const Setters<ReposeArguments> s = [] {
    Setters<ReposeArguments> m;
    add_seed_setters(m);
    auto d = [](double ReposeArguments::*field) {
      return [field](ReposeArguments& a, const py::handle& v) { a.*field = v.cast<double>(); };
    };
    m["friction"] = d(&ReposeArguments::friction);
    m["base_friction"] = d(&ReposeArguments::base_friction);
    m["width"] = d(&ReposeArguments::width);
    m["height"] = d(&ReposeArguments::height);
    m["base_length"] = d(&ReposeArguments::base_length);
    m["gravity"] = d(&ReposeArguments::gravity);
    m["compaction_pa"] = d(&ReposeArguments::compaction_pa);
    m["dt"] = [](ReposeArguments& a, const py::handle& v) { a.dt = v.cast<double>(); };
    m["max_time"] = d(&ReposeArguments::max_time);
    m["dt_safety"] = d(&ReposeArguments::dt_safety);
    m["rest_energy_ratio"] = d(&ReposeArguments::rest_energy_ratio);
    m["rest_window"] = d(&ReposeArguments::rest_window);
    return m;
  }();
  return s;
}

// The command line's checks of the options given (lab_command.cpp; py_options.h); NaN is
// "not given".
void check_seed_options(const char* test, const LabArguments& a) {
  if (a.seeds < 1) throw py::value_error(std::string(test) + ": seeds must be >= 1");
  if (a.threads < 0 || a.jobs < 0) throw py::value_error(std::string(test) + ": threads and jobs must be >= 0");
}
void check_platen_options(const char* test, const LabArguments& a) {
  check_seed_options(test, a);
  check_positive(test, "compaction_mpa", a.compaction_mpa);
  check_positive(test, "dt", a.dt);
  if (a.dt_retries < 0) throw py::value_error(std::string(test) + ": dt_retries must be >= 0");
  check_non_negative(test, "wall_friction", a.wall_friction);
  check_positive(test, "seating_mpa", a.seating_mpa);
  check_range(test, "post_peak_stop", a.stop_fraction, 0.01, 0.99, false);
}
void check_ranges(const char* test, const UcsArguments& a) {
  check_platen_options(test, a);
  check_positive(test, "strain_rate", a.strain_rate);
  check_positive(test, "width", a.width);
  check_positive(test, "height", a.height);
  check_range(test, "max_strain", a.max_strain, 1e-6, 0.999, false);
}
void check_ranges(const char* test, const BrazilianArguments& a) {
  check_platen_options(test, a);
  check_positive(test, "loading_rate", a.loading_rate);
  check_positive(test, "diameter", a.diameter);
}
void check_ranges(const char* test, const ReposeArguments& a) {
  check_seed_options(test, a);
  check_non_negative(test, "friction", a.friction);
  check_non_negative(test, "base_friction", a.base_friction);
  for (const auto& [key, v] : {std::pair<const char*, double>{"width", a.width}, {"height", a.height},
                               {"base_length", a.base_length}, {"gravity", a.gravity},
                               {"compaction_pa", a.compaction_pa}, {"dt", a.dt}, {"max_time", a.max_time},
                               {"rest_energy_ratio", a.rest_energy_ratio}, {"rest_window", a.rest_window}})
    check_positive(test, key, v);
  check_range(test, "dt_safety", a.dt_safety, 1e-3, 1.0, false);
}

/// The arguments of a test from the keyword arguments, and its material (a demcal.Material
/// or a file; `file`: the name summary.json gives it).
template <typename A>
material::DemMaterial lab_arguments(const char* test, const Setters<A>& setters, A& a, const py::object& arg,
                                    const py::kwargs& kwargs, std::string* file) {
  apply_kwargs(test, setters, a, kwargs);
  check_ranges(test, a);
  material::DemMaterial m = material_argument(arg, file);
  a.material = *file;
  return m;
}

py::dict curve_dict(const lab::Curve& c) {
  py::dict d;
  for (std::size_t k = 0; k < c.columns.size(); ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(c.rows.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t r = 0; r < c.rows.size(); ++r)
      m(static_cast<py::ssize_t>(r)) = k < c.rows[r].size() ? c.rows[r][k] : std::nan("");
    d[c.columns[k].c_str()] = a;
  }
  return d;
}

/// Runs the seeds (GIL released), writes the files into `out` when given, and returns the
/// summary dict with each seed's curve and tables as arrays.
template <typename A>
py::object run_lab(const std::string& test, const lab::LabTestFunction& function,
                   const std::map<std::string, lab::Property>& options, const material::DemMaterial& mat,
                   const std::string& material_file, const A& a, const std::optional<std::filesystem::path>& out,
                   const py::object& progress, const std::function<void(lab::LabSeedsResult&)>& amend = {}) {
  if (out) cli::prepare_lab_folder(*out, mat, material_file);
  std::function<void(const lab::LabResult&, int, int)> on_seed;
  if (!progress.is_none())
    on_seed = [&progress](const lab::LabResult& r, int done, int total) {
      py::gil_scoped_acquire acquire;
      try {
        py::dict props;
        for (const auto& [name, p] : r.properties) props[name.c_str()] = p.value;
        progress(py::dict(py::arg("seed") = r.seed, py::arg("status") = lab::to_string(r.status),
                          py::arg("message") = r.message, py::arg("properties") = props),
                 done, total);
      } catch (py::error_already_set& e) {
        // An exception cannot cross the workers: Python reports it as unraisable and the tests go on.
        e.discard_as_unraisable("demcal lab test progress callback");
      }
    };
  // Ctrl-C cancels the tests in progress (py_interrupt.h): then nothing more is written.
  lab::LabSeedsResult r = run_interruptible([&] {
    lab::LabSeedsResult r = lab::run_lab_seeds(test, function, mat, cli::lab_seed_list(a), a.threads, a.jobs, on_seed);
    r.options = options;
    if (amend) amend(r);
    if (out && !cancellation_requested()) lab::write_lab_outputs(r, material_file, *out);
    return r;
  });
  // As the command: invalid input (options, or e.g. a specimen too small for its particles) is
  // an error, raised after the files are written.
  if (r.status == lab::LabResult::kInvalidInput) throw py::value_error(test + ": " + r.message);
  py::object summary = json_to_python(lab::lab_summary_json(r, material_file));
  py::list seeds = summary["seeds"];
  for (std::size_t k = 0; k < r.seeds.size(); ++k) {
    py::dict entry = seeds[k];
    entry["curve_data"] = r.seeds[k].curve.rows.empty() ? py::object(py::none()) : py::object(curve_dict(r.seeds[k].curve));
    py::dict tables;
    for (const auto& [name, t] : r.seeds[k].tables) tables[name.c_str()] = curve_dict(t);
    entry["table_data"] = tables;
  }
  return summary;
}

template <typename O>
void check_valid(const char* test, const O& o) {
  std::string problem;
  if (!o.IsValid(&problem)) throw py::value_error(std::string(test) + ": " + problem);
}

}  // namespace

void register_lab(py::module_& m) {
  m.def(
      "_ucs",
      [](py::object material, std::optional<std::filesystem::path> out, py::object progress, py::kwargs kwargs) {
        UcsArguments a;
        std::string file;
        const material::DemMaterial mat = lab_arguments("ucs", ucs_setters(), a, material, kwargs, &file);
        const lab::UcsOptions o = cli::ucs_options(a, mat);
        check_valid("ucs", o);
        return run_lab("ucs", lab::ucs_test(o), lab::describe(o), mat, file, a, out, progress);
      },
      py::arg("material"), py::arg("out") = py::none(), py::arg("progress") = py::none());
  m.def(
      "_brazilian",
      [](py::object material, std::optional<std::filesystem::path> out, py::object progress, py::kwargs kwargs) {
        BrazilianArguments a;
        std::string file;
        const material::DemMaterial mat = lab_arguments("brazilian", brazilian_setters(), a, material, kwargs, &file);
        const lab::BrazilianOptions o = cli::brazilian_options(a, mat);
        check_valid("brazilian", o);
        std::optional<lab::PropertySpread> ucs;
        if (!a.ucs_summary.empty()) {
          try {
            ucs = cli::read_ucs_for_ratio(a.ucs_summary, mat, file);
          } catch (const std::exception& e) {
            throw py::value_error("brazilian: ucs " + a.ucs_summary + ": " + e.what());
          }
        }
        return run_lab("brazilian", lab::brazilian_test(o), lab::describe(o), mat, file, a, out, progress,
                       [&](lab::LabSeedsResult& r) {
                         if (ucs) cli::add_ucs_ratio(r, *ucs, a.ucs_summary);
                       });
      },
      py::arg("material"), py::arg("out") = py::none(), py::arg("progress") = py::none());
  m.def(
      "_repose",
      [](py::object material, std::optional<std::filesystem::path> out, py::object progress, py::kwargs kwargs) {
        ReposeArguments a;
        std::string file;
        const material::DemMaterial mat = lab_arguments("repose", repose_setters(), a, material, kwargs, &file);
        const lab::ReposeOptions o = cli::repose_options(a);
        check_valid("repose", o);
        return run_lab("repose", lab::repose_test(o), lab::describe(o), mat, file, a, out, progress);
      },
      py::arg("material"), py::arg("out") = py::none(), py::arg("progress") = py::none());
}

}  // namespace demcal::python
