#include "analyze_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "exit_codes.h"
#include "figure_script.h"
#include "experiments/shortening/analysis_report.h"

namespace demcal::cli {

namespace {

/// Draws wedge.png and particles.png into `dir`; false (and why on `err`) when it could not.
bool draw_figures(const std::filesystem::path& dir, const std::string& paper, std::ostream& err) {
  std::vector<std::string> args = {dir.string(), "--quiet"};
  if (!paper.empty()) {
    args.push_back("--paper");
    args.push_back(paper);
  }
  return run_figure_script("reports/shortening/plot_wedge.py", args, err);
}

std::filesystem::path default_out(const std::string& snapshot_dir) {
  std::filesystem::path p = std::filesystem::path(snapshot_dir).lexically_normal();
  std::string name = p.filename().string();
  if (name.empty()) name = p.parent_path().filename().string();
  if (name.empty() || name == "." || name == "..") name = "snapshots";
  return std::filesystem::path("out") / ("analyze_" + name);
}

}  // namespace

CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Wedge geometry (crest, toe, height, width, slope angle) of every snapshot of "
                 "a shortening run, by the method of Li et al. 2022");
  cmd->footer(
      "Snapshots: the paper's x y r colour files in km (*.txt) or demcal particles_<step>.csv "
      "(experiments/shortening/snapshot_series.h).\nOutputs: wedge.csv, surface.csv, "
      "last_snapshot.csv, summary.json, wedge.png, particles.png "
      "(experiments/shortening/analysis_report.h).\nExit codes: 0 analysed, 2 a bad folder, "
      "snapshot or command line, 1 an output that cannot be written.\n");
  cmd->add_option("snapshot_dir", a.snapshot_dir, "Folder of the snapshots")->required();
  cmd->add_option("--out", a.out, "Output folder (default out/analyze_<folder name>)");
  cmd->add_option("--format", a.format, "Snapshot format: auto (default), paper_km or csv")
      ->check(CLI::IsMember({"auto", "paper_km", "csv"}));
  cmd->add_option("--origin", a.origin,
                  "X,Y [m] subtracted from every centre (e.g. 1000,1000 for a scene with the "
                  "authors' offset; default 0,0)")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--paper", a.paper, "Folder with a wedge.csv to overlay on wedge.png");
  cmd->add_flag("--no-figures", a.no_figures, "Do not draw the figures");
  cmd->add_flag("--quiet", a.quiet, "Print one line instead of the table");
  return cmd;
}

int run_analyze_command(const AnalyzeArguments& a, std::ostream& out, std::ostream& err) {
  shortening::ShorteningAnalysisOptions o;
  const auto format = shortening::snapshot_format_from_string(a.format);
  if (!format) {
    err << "demcal analyze: invalid input: --format must be auto, paper_km or csv (got "
        << a.format << ")\n";
    return kExitInvalidInput;
  }
  o.series.format = *format;
  if (!a.origin.empty()) {
    if (a.origin.size() != 2 || !std::isfinite(a.origin[0]) || !std::isfinite(a.origin[1])) {
      err << "demcal analyze: invalid input: --origin takes two finite numbers X,Y [m]\n";
      return kExitInvalidInput;
    }
    o.origin = Vec2{a.origin[0], a.origin[1]};
  }
  if (!a.paper.empty() && !std::filesystem::is_regular_file(std::filesystem::path(a.paper) / "wedge.csv")) {
    err << "demcal analyze: invalid input: --paper " << a.paper << " holds no wedge.csv\n";
    return kExitInvalidInput;
  }

  const shortening::ShorteningAnalysis r = shortening::analyze_snapshot_folder(a.snapshot_dir, o);
  if (!r.ok()) {
    err << "demcal analyze: invalid input: " << r.message << "\n";
    return kExitInvalidInput;
  }
  const std::filesystem::path dir = 
      a.out.empty() ? default_out(a.snapshot_dir) : std::filesystem::path(a.out);
  try {
    shortening::write_analysis_outputs(r, o, dir);
  } catch (const std::exception& e) {
    err << "demcal analyze: error: " << e.what() << "\n";
    return kExitError;
  }

  if (a.quiet) {
    char line[256];
    const shortening::SnapshotWedge& last = r.rows.back();
    if (last.wedge.ok())
      std::snprintf(line, sizeof line,
                    "%zu snapshots, %d wedges; last (%s): height %.3f km, width %.3f km, slope "
                    "%.2f deg\n",
                    r.rows.size(), r.wedges_found, last.snapshot.c_str(), last.wedge.height * 1e-3,
                    last.wedge.width * 1e-3, last.wedge.slope_angle_deg);
    else
      std::snprintf(line, sizeof line, "%zu snapshots, %d wedges; last (%s): no wedge\n",
                    r.rows.size(), r.wedges_found, last.snapshot.c_str());
    out << line;
  } else {
    out << "wedge geometry of " << r.rows.size() << " snapshots in " << a.snapshot_dir << " ("
        << shortening::to_string(r.format) << ")\n";
    out << shortening::wedge_table(r);
  }
  out.flush();
  for (const std::string& w : r.warnings) err << "demcal analyze: warning: " << w << "\n";
  if (!a.no_figures) draw_figures(dir, a.paper, err);
  if (!a.quiet) out << "outputs in " << dir.string() << "\n";
  return kExitOk;
}

}  // namespace demcal::cli
