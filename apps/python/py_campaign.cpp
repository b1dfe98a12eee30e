// demcal._calibrate: a calibration campaign of `demcal calibrate CONFIG.toml` (calibration/
// campaign.h) from Python, read by the same code (apps/calibrate_options.h), run by the same
// search, and written into the same files (calibrated_material.toml, evaluations.csv,
// history.csv, summary.json, config.json, report.md; no figures). demcal/__init__.py wraps it
// as demcal.calibrate, which also takes a campaign given as Python objects.
//
// The campaign runs with the GIL released. progress(line) gets the command's progress lines
// (one per finished evaluation). Ctrl-C cancels the evaluations in progress at once
// (py_interrupt.h; they are not logged) and stops the campaign: every finished evaluation is
// in evaluations.csv, no other output is written, and KeyboardInterrupt is raised;
// resume=True continues it from the log.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>

#include "calibrate_options.h"
#include "calibration/campaign.h"
#include "calibration/campaign_report.h"
#include "py_bindings.h"
#include "py_interrupt.h"

namespace py = pybind11;

namespace demcal::python {

void register_campaign(py::module_& m) {
  m.def(
      "_calibrate",
      [](const std::filesystem::path& campaign, std::optional<std::filesystem::path> out, const std::string& method,
         bool quick, bool resume, py::object progress) {
        cli::CalibrateArguments a;
        a.config = campaign.string();
        a.method = method;
        a.quick = quick;
        a.resume = resume;
        if (out) a.out = out->string();
        const calibration::CampaignConfig c = cli::load_campaign(a);
        const std::filesystem::path dir = out ? *out : std::filesystem::path(cli::default_campaign_out(c));
        if (!resume && std::filesystem::exists(dir / "evaluations.csv"))
          throw py::value_error("calibrate: " + (dir / "evaluations.csv").string() +
                                " exists: give resume=True to continue that campaign, or another out");
        // Ctrl-C (py_interrupt.h) or an exception in progress cancels the evaluations in
        // progress (never logged) and stops the campaign at its next batch.
        std::optional<py::error_already_set> raised;
        calibration::CampaignRunOptions o;
        o.out_dir = dir;
        o.resume = resume;
        o.interrupt = [] { return cancellation_requested(); };
        if (!progress.is_none())
          o.progress = [&progress, &raised](const std::string& line) {
            py::gil_scoped_acquire acquire;
            if (raised) return;
            try {
              progress(line);
            } catch (py::error_already_set& e) {
              raised.emplace(std::move(e));
              request_cancellation();
            }
          };
        calibration::CampaignReportInfo info;
        info.command_line = "python: demcal.calibrate(" + campaign.string() +
                            (method.empty() ? "" : ", method=" + method) + (quick ? ", quick=True" : "") +
                            (resume ? ", resume=True" : "") + ", out=" + dir.string() + ")";
        calibration::CampaignResult r;
        try {
          r = run_interruptible([&] {
            calibration::CampaignResult r = calibration::run_campaign(c, o);
            if (r.status != calibration::CampaignResult::kInterrupted && !cancellation_requested())
              calibration::write_campaign_outputs(c, r, info, dir);
            return r;
          });
        } catch (py::error_already_set&) {
          if (raised) throw std::move(*raised);  // the callback's error, not the KeyboardInterrupt it caused
          throw;
        }
        py::dict summary = json_to_python(calibration::campaign_summary_json(c, r, info));
        summary["out"] = dir.string();
        return summary;
      },
      py::arg("campaign"), py::arg("out") = py::none(), py::arg("method") = "", py::arg("quick") = false,
      py::arg("resume") = false, py::arg("progress") = py::none());
}

}  // namespace demcal::python
