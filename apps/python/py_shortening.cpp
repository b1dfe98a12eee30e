// demcal._shortening: the sandbox (thrust wedge) run of `demcal shortening CONFIG.toml`
// (experiments/shortening/shortening_run.h) from Python, with the same outputs in the same
// folder; demcal/__init__.py wraps it as demcal.shortening and adds the analysis of the
// snapshots (demcal.analyze into OUT/analysis, as the command does).
//
// The run releases the GIL. Ctrl-C is honoured every 100 steps of the shortening (the
// generation and settling before it run to their end first): the run stops at a whole step
// with checkpoint.bin, timeseries.csv, breaks.csv and summary.json written there (termination
// "interrupted") and KeyboardInterrupt is raised; resume=True continues it bitwise. An
// exception raised by progress(step, end_step) stops the run the same way and is re-raised.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>

#include "experiments/material/material_file.h"
#include "experiments/shortening/sandbox_config.h"
#include "experiments/shortening/shortening_run.h"
#include "py_bindings.h"
#include "py_interrupt.h"

namespace py = pybind11;

namespace demcal::python {

void register_shortening(py::module_& m) {
  m.def(
      "_shortening",
      [](const std::filesystem::path& config, std::optional<std::filesystem::path> out,
         std::optional<std::filesystem::path> from, std::optional<double> total_shortening,
         py::object material, bool resume, bool overwrite, int threads, py::object progress) {
        shortening::SandboxConfig c = shortening::read_sandbox_config(config);
        if (!material.is_none()) {
          std::string name;
          const material::DemMaterial mat = material_argument(material, &name);
          shortening::replace_material(c, name, mat);
        }
        if (resume && overwrite)
          throw py::value_error("shortening: resume and overwrite exclude each other");
        if (resume && from)
          throw py::value_error("shortening: resume continues from OUT/initial_model.csv; do not give from_ with it");
        shortening::ShorteningRunOptions o;
        if (out) o.out_dir = *out;
        o.from = from;
        o.total_shortening = total_shortening;
        o.resume = resume;
        o.overwrite = overwrite;
        o.threads = threads;
        o.quiet = true;
        std::optional<py::error_already_set> raised;
        o.interrupt = [&raised] { return python_interrupt_pending(raised); };
        if (!progress.is_none())
          o.progress = [&progress, &raised](int64_t step, int64_t end) {
            if (raised) return;
            py::gil_scoped_acquire acquire;
            try {
              progress(step, end);
            } catch (py::error_already_set& e) {
              raised.emplace(std::move(e));  // stops the run at the next whole step, as Ctrl-C
            }
          };
        shortening::ShorteningSummary s;
        {
          py::gil_scoped_release release;
          s = shortening::run_shortening(c, o);
        }
        if (raised) throw std::move(*raised);
        return json_to_python(s.ToJson());
      },
      py::arg("config"), py::arg("out") = py::none(), py::arg("from_") = py::none(),
      py::arg("total_shortening") = py::none(), py::arg("material") = py::none(),
      py::arg("resume") = false, py::arg("overwrite") = false, py::arg("threads") = -1,
      py::arg("progress") = py::none());
}

}  // namespace demcal::python
