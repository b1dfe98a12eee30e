#include "calibrate_command.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "calibration/campaign.h"
#include "calibration/campaign_config.h"
#include "calibration/campaign_report.h"
#include "calibration/objective.h"
#include "exit_codes.h"
#include "shortening_command.h"
#include "experiments/scene/config_error.h"
#include "figure_script.h"

namespace demcal::cli {

namespace {

using calibration::CampaignConfig;

void add_common(CLI::App* cmd, CalibrateArguments& a) {
  cmd->add_option("config", a.config, "Campaign file (TOML), e.g. data/calibrations/li2022.toml")->required();
  cmd->add_option("--out", a.out, "Output folder (default out/calibrate_<name>, _quick with --quick)");
  std::string names;
  for (const auto& n : calibration::campaign_method_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--method", a.method, "Search method (default: the file's): " + names);
  cmd->add_flag("--quick", a.quick, "Use the file's [quick] preset (a few minutes on 2 cores)");
  cmd->add_flag("--resume", a.resume, "Continue the campaign of --out from its evaluations.csv");
  cmd->add_flag("--no-figures", a.no_figures, "Do not draw the figures");
  cmd->add_flag("--quiet", a.quiet, "Only the result lines on stdout");
}

int calibrate(const CalibrateArguments& a, const calibration::MpiSession& mpi, std::ostream& out, std::ostream& err,
              const char* name, std::filesystem::path* out_dir, std::string* material_file) {
  CampaignConfig c;
  try {
    c = load_campaign(a);
  } catch (const scene::ConfigError& e) {
    if (mpi.rank() == 0) err << "error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    if (mpi.rank() == 0) err << "error: " << a.config << ": " << e.what() << "\n";
    return kExitInvalidInput;
  }
  const int cores = calibration::cores_per_rank();
  if (mpi.rank() > 0) {  // an MPI worker: simulate what rank 0 sends
    calibration::SuiteObjective f(c.material, c.space, c.targets, c.tests, nullptr);
    calibration::serve_mpi_worker(mpi, [&f](const std::vector<double>& v, int jobs) { return f.simulate(v, jobs); },
                                  cores);
    return kExitOk;
  }
  std::unique_ptr<calibration::MpiRunner> runner;
  if (mpi.active()) runner = std::make_unique<calibration::MpiRunner>(mpi, cores);
  const std::filesystem::path dir = a.out.empty() ? default_campaign_out(c) : a.out;
  if (out_dir) *out_dir = dir;
  if (!a.resume && std::filesystem::exists(dir / "evaluations.csv")) {
    err << "error: " << (dir / "evaluations.csv").string()
        << " exists: give --resume to continue that campaign, or another --out\n";
    return kExitInvalidInput;
  }
  if (!a.quiet) {
    out << "calibration " << c.name << (c.quick ? " (quick preset)" : "") << ": method " << c.method.name << ", "
        << c.space.size() << " parameters, " << c.targets.targets.size() << " targets, at most "
        << c.method.max_evaluations << " simulations; ";
    if (c.tests.run_biaxial)
      out << "suite " << c.profile << " (" << c.tests.suite.confining_pressures.size() << " pressures x "
          << c.tests.suite.seeds.size() << " seeds); ";
    if (c.tests.ucs || c.tests.brazilian || c.tests.repose)
      out << (c.tests.run_biaxial ? "and the " : "the ") << (c.tests.ucs ? "ucs " : "")
          << (c.tests.brazilian ? "brazilian " : "") << (c.tests.repose ? "repose " : "") << "test"
          << (c.tests.names().size() - (c.tests.run_biaxial ? 1 : 0) > 1 ? "s" : "") << " on "
          << c.tests.suite.seeds.size() << " seed" << (c.tests.suite.seeds.size() > 1 ? "s" : "") << "; ";
    out
        << (runner ? std::to_string(mpi.size()) + " MPI ranks x " : "") << cores << " cores\n";
  }
  calibration::CampaignRunOptions o;
  o.out_dir = dir;
  o.resume = a.resume;
  o.runner = runner.get();
  if (!a.quiet) o.progress = [&out](const std::string& line) { out << line << std::endl; };
  calibration::CampaignResult r;
  try {
    r = calibration::run_campaign(c, o);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitInvalidInput;
  }
  if (runner) runner->stop_workers();
  calibration::CampaignReportInfo info;
  info.mpi_ranks = mpi.size();
  info.command_line = campaign_command_line(a, name);
  try {
    calibration::write_campaign_outputs(c, r, info, dir);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }
  if (!a.no_figures) run_figure_script("reports/calibration/plot_calibration.py", {dir.string(), "--quiet"}, err);
  if (material_file && r.has_best) *material_file = (dir / "calibrated_material.toml").string();
  out << "result: " << calibration::to_string(r.status) << " after " << r.points << " simulations (" << r.simulations
      << " run, " << r.from_log << " from the log) in " << std::lround(r.wall_time_s) << " s: " << r.message << "\n";
  if (r.has_best) {
    for (std::size_t k = 0; k < c.targets.targets.size(); ++k) {
      const auto& t = c.targets.targets[k];
      std::string unit;
      calibration::is_observable(t.observable, &unit);
      const double scale = unit == "Pa" ? 1e-6 : 1.0;
      out << "  " << t.observable << " = " << r.best.observables[k] * scale << (unit == "Pa" ? " MPa" : "")
          << " (target " << t.value * scale << " +- " << t.tolerance * scale << ")\n";
    }
    for (std::size_t k = 0; k < c.space.parameters.size(); ++k)
      out << "  " << c.space.parameters[k].name << " = " << r.best.parameters[k] << " (start " << c.start[k] << ")\n";
  }
  for (const std::string& d : r.diagnosis) out << "  why: " << d << "\n";
  out << "outputs: " << dir.string() << "/ (calibrated_material.toml, evaluations.csv, summary.json, report.md)\n";
  return r.hit() ? kExitOk : kExitRunFailed;
}

}  // namespace

CLI::App* add_calibrate_command(CLI::App& app, CalibrateArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Calibrate micro-parameters to macro targets (NLopt, Ceres or a surrogate), from a campaign file");
  add_common(cmd, a);
  cmd->footer("Campaign format: calibration/campaign_config.h (example: data/calibrations/li2022.toml).\n"
              "Outputs: calibration/campaign_report.h. Under mpirun the evaluations of a batch are spread over the "
              "ranks.\nExit codes: 0 targets hit, 3 not reached (closest point written), 2 bad input, 1 output error.");
  return cmd;
}

CLI::App* add_pipeline_command(CLI::App& app, CalibrateArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "pipeline", "Calibrate, then run the model the material is for (the shortening experiment)");
  add_common(cmd, a);
  cmd->add_option("--sandbox", a.sandbox,
                  "Sandbox file of the shortening (default data/shortening/li2022.toml)");
  cmd->add_option("--from", a.from, "Initial model of the shortening (see `demcal shortening`)");
  cmd->add_option("--total-shortening", a.total_shortening, "Shortening to run [m]");
  cmd->footer("When every target is hit, runs `demcal shortening SANDBOX --material "
              "OUT/calibrated_material.toml --out OUT/shortening`; otherwise stops with the "
              "closest material (exit 3).");
  return cmd;
}

int run_calibrate_command(const CalibrateArguments& a, const calibration::MpiSession& mpi, std::ostream& out,
                          std::ostream& err) {
  return calibrate(a, mpi, out, err, "calibrate", nullptr, nullptr);
}

int run_pipeline_command(const CalibrateArguments& a, const calibration::MpiSession& mpi, std::ostream& out,
                         std::ostream& err) {
  std::filesystem::path dir;
  std::string material;
  const int code = calibrate(a, mpi, out, err, "pipeline", &dir, &material);
  if (mpi.rank() > 0 || code == kExitInvalidInput || code == kExitError) return code;
  if (code != kExitOk || material.empty()) {
    out << "pipeline: the targets were not all hit, so the shortening is not run with this "
           "material"
        << (material.empty() ? std::string(" (none: no evaluation succeeded)")
                             : " (closest: " + material + ")")
        << "\n";
    return code;
  }
  ShorteningArguments s;
  s.config = a.sandbox.empty()
                 ? (std::filesystem::path(DEMCAL_SOURCE_DIR) / "data/shortening/li2022.toml").string()
                 : a.sandbox;
  s.material = material;
  s.from = a.from;
  s.total_shortening = a.total_shortening;
  s.out = (dir / "shortening").string();
  // A resumed pipeline resumes its shortening too (a finished one is then left as it is).
  s.resume = a.resume && std::filesystem::exists(dir / "shortening" / "checkpoint.bin");
  s.quiet = a.quiet;
  s.no_figures = a.no_figures;
  out << "pipeline: shortening " << s.config << " with " << material << " into " << s.out << "\n";
  return run_shortening_command(s, mpi, out, err);
}

}  // namespace demcal::cli
