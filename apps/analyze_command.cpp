#include "analyze_command.h"

#include <cstdio>
#include <filesystem>

#include "exit_codes.h"
#include "figure_script.h"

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

/// Draws the strain maps into `dir` (plot_strain.py); false (and why on `err`) when it could not.
bool draw_strain_figures(const std::filesystem::path& dir, std::ostream& err) {
  return run_figure_script("reports/shortening/plot_strain.py", {dir.string(), "--quiet"}, err);
}

}  // namespace

CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Wedge geometry (crest, toe, height, width, slope angle) of every snapshot of "
                 "a shortening run, by the method of Li et al. 2022");
  cmd->footer(
      "Snapshots: the paper's x y r colour files in km (*.txt) or demcal particles_<step>.csv "
      "(experiments/analysis/snapshot_series.h).\nOutputs: wedge.csv, surface.csv, "
      "last_snapshot.csv, summary.json, wedge.png, particles.png "
      "(experiments/analysis/analysis_report.h).\nExit codes: 0 analysed, 2 a bad folder, "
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
  cmd->add_flag("--no-fields", a.no_fields,
                "Do not compute the strain fields and faults (on by default for >= 2 snapshots), nor, for a "
                "demcal run folder, the stress fields and bond breaks");
  cmd->add_option("--strain-cell", a.strain_cell, "Strain grid cell size [m] (default 200, times the run's length scale: "
                  "its [analysis] column_width / 200 m)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fit-radius", a.fit_radius,
                  "Strain neighbourhood radius [m] around a cell centre (default 250, times the "
                  "run's length scale)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fault-threshold", a.fault_threshold,
                  "Incremental |distortional strain| [-] of an active fault cell (default 0.2 "
                  "per snapshot step)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--drawn-threshold", a.drawn_threshold,
                  "Cumulative |distortional strain| [-] of a drawn fault cell (default 0.4)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--slope-trim", a.slope_trim,
                  "Points dropped at each end of the crest-toe range before the slope fit: intervals "
                  "(floor(0.2 (n - 1)), the authors' script; default) or points (floor(0.2 n), section 9 of "
                  "the brief as written)")
      ->check(CLI::IsMember({"intervals", "points"}));
  cmd->add_flag("--quiet", a.quiet, "Print one line instead of the table");
  return cmd;
}

int run_analyze_command(const AnalyzeArguments& a, std::ostream& out, std::ostream& err) {
  const AnalyzeOutcome res = analyze_snapshots(a);
  if (res.failed_early) {
    err << "demcal analyze: " << res.error << "\n";
    return res.code;
  }
  const analysis::ShorteningAnalysis& r = res.wedges;
  const analysis::StrainAnalysis& strain = res.strain;
  const bool fields = res.fields;
  const std::filesystem::path& dir = res.dir;
  if (a.quiet) {
    char line[256];
    const analysis::SnapshotWedge& last = r.rows.back();
    const bool metres = res.options.length_unit == "m";
    if (last.wedge.ok() && metres)
      std::snprintf(line, sizeof line,
                    "%zu snapshots, %d wedges; last (%s): height %.4f m, width %.4f m, slope "
                    "%.2f deg\n",
                    r.rows.size(), r.wedges_found, last.snapshot.c_str(), last.wedge.height,
                    last.wedge.width, last.wedge.slope_angle_deg);
    else if (last.wedge.ok())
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
        << analysis::to_string(r.format) << ")\n";
    out << analysis::wedge_table(r, res.options.length_unit);
  }
  if (fields && strain.ok()) {
    if (a.quiet) {
      out << strain.faults.size() << " faults, principal: " << strain.forward_faults()
          << " forward, " << strain.back_faults() << " back; strain fields in " << strain.seconds
          << " s\n";
    } else {
      out << "faults (strain fields of " << strain.snapshots.size() << " snapshots in "
          << strain.seconds << " s; onsets from the incremental fields):\n"
          << analysis::fault_table(strain);
    }
  }
  out.flush();
  for (const std::string& w : r.warnings) err << "demcal analyze: warning: " << w << "\n";
  if (fields && !strain.ok())
    err << "demcal analyze: warning: no strain fields: " << strain.message << "\n";
  for (const std::string& w : strain.warnings) err << "demcal analyze: warning: " << w << "\n";
  if (!a.no_fields && !fields)
    err << "demcal analyze: warning: no strain fields: the series has fewer than two snapshots\n";
  bool run_fields = false;
  if (res.run_fields) {
    const analysis::FieldReport& fr = res.field_report;
    out << fr.BriefReport();
    for (const std::string& e : fr.errors) err << "demcal analyze: error: " << e << "\n";
    if (res.code != kExitOk) {
      if (!res.error.empty()) err << "demcal analyze: " << res.error << "\n";
      return res.code;
    }
    run_fields = fr.ok();
  }
  if (!a.no_figures) draw_figures(dir, a.paper, err);
  if (!a.no_figures && fields && strain.ok()) draw_strain_figures(dir, err);
  if (!a.no_figures && run_fields) {
    run_figure_script("reports/shortening/plot_stress.py", {dir.string()}, err);
    run_figure_script("reports/shortening/plot_bonds.py", {dir.string(), "--run", res.run_dir.string()}, err);
  }
  if (!a.quiet) out << "outputs in " << dir.string() << "\n";
  return kExitOk;
}

}  // namespace demcal::cli
