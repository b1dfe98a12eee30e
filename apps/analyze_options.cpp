#include "analyze_options.h"

#include <cmath>

#include "exit_codes.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/output_files.h"

namespace demcal::cli {

namespace {

std::filesystem::path default_out(const std::string& snapshot_dir) {
  std::filesystem::path p = std::filesystem::path(snapshot_dir).lexically_normal();
  std::string name = p.filename().string();
  if (name.empty()) name = p.parent_path().filename().string();
  if (name.empty() || name == "." || name == "..") name = "snapshots";
  return std::filesystem::path("out") / ("analyze_" + name);
}

AnalyzeOutcome early_failure(AnalyzeOutcome r, int code, std::string error) {
  r.code = code;
  r.error = std::move(error);
  r.failed_early = true;
  return r;
}

}  // namespace

AnalyzeOutcome analyze_snapshots(const AnalyzeArguments& a) {
  AnalyzeOutcome r;
  analysis::ShorteningAnalysisOptions& o = r.options;
  const auto format = analysis::snapshot_format_from_string(a.format);
  if (!format)
    return early_failure(std::move(r), kExitInvalidInput,
                         "invalid input: --format must be auto, paper_km or csv (got " + a.format + ")");
  o.series.format = *format;
  o.wedge.trim_count = a.slope_trim == "points" ? analysis::SlopeTrimCount::kPoints
                                                : analysis::SlopeTrimCount::kIntervals;
  // Snapshots of a `demcal shortening` run: its run.json (one folder up) gives the shortening
  // per step (e.g. a faster wall); the paper's 0.1 m otherwise.
  std::filesystem::path snapshots = std::filesystem::path(a.snapshot_dir).lexically_normal();
  if (snapshots.filename().empty()) snapshots = snapshots.parent_path();  // a trailing '/'
  r.run_dir = snapshots.parent_path();
  try {
    r.settings = analysis::read_run_analysis_settings(r.run_dir);
    if (r.settings.found) analysis::apply_settings(r.settings, o);
  } catch (const scene::ConfigError& e) {
    return early_failure(std::move(r), kExitInvalidInput, std::string("invalid input: ") + e.what());
  }
  if (!a.origin.empty()) {
    if (a.origin.size() != 2 || !std::isfinite(a.origin[0]) || !std::isfinite(a.origin[1]))
      return early_failure(std::move(r), kExitInvalidInput,
                           "invalid input: --origin takes two finite numbers X,Y [m]");
    o.origin = Vec2{a.origin[0], a.origin[1]};
  }
  if (!a.paper.empty() && !std::filesystem::is_regular_file(std::filesystem::path(a.paper) / "wedge.csv"))
    return early_failure(std::move(r), kExitInvalidInput,
                         "invalid input: --paper " + a.paper + " holds no wedge.csv");

  analysis::StrainAnalysisOptions& so = r.strain_options;
  if (r.settings.length_scale() != 1.0) analysis::scale_lengths(so, r.settings.length_scale());
  so.length_unit = o.length_unit;
  if (a.strain_cell) so.grid.cell_size = *a.strain_cell;
  if (a.fit_radius) so.grid.fit_radius = *a.fit_radius;
  so.active_faults.threshold = a.fault_threshold;
  so.drawn_faults.threshold = a.drawn_threshold;
  if (std::string error; !a.no_fields && !so.IsValid(&error))
    return early_failure(std::move(r), kExitInvalidInput, "invalid input: " + error);

  // With fields the series is read once and kept (both analyses need it); without, the wedge
  // analysis reads one snapshot at a time.
  analysis::SnapshotSeries series;
  if (a.no_fields) {
    r.wedges = analysis::analyze_snapshot_folder(a.snapshot_dir, o);
  } else {
    series = analysis::read_snapshot_series(a.snapshot_dir, o.series);
    r.wedges = analysis::analyze_series(series, o);
  }
  if (!r.wedges.ok())
    return early_failure(std::move(r), kExitInvalidInput, "invalid input: " + r.wedges.message);
  r.dir = a.out.empty() ? default_out(a.snapshot_dir) : std::filesystem::path(a.out);
  r.fields = !a.no_fields && series.snapshots.size() >= 2;
  if (r.fields) {
    r.strain = analysis::analyze_strain(series, r.wedges.rows, o, so);
    series = {};  // the particles are no longer needed
  }
  try {
    analysis::write_analysis_outputs(r.wedges, o, r.dir);
    if (r.fields && r.strain.ok()) analysis::write_strain_outputs(r.strain, so, r.dir);
  } catch (const std::exception& e) {
    return early_failure(std::move(r), kExitError, std::string("error: ") + e.what());
  }
  // A demcal run folder (run.json beside the snapshots): stresses, overburden, bond breaks.
  if (!a.no_fields && std::filesystem::exists(r.run_dir / "run.json")) {
    r.run_fields = true;
    analysis::RunOutputOptions ro;
    if (r.settings.length_scale() != 1.0)
      analysis::scale_lengths(ro, r.settings.length_scale(), r.settings.output_every);
    r.field_report = analysis::analyze_run_outputs(r.run_dir, r.dir, ro);
    try {
      scene::write_file_atomically(r.dir / "run_fields.json", r.field_report.summary.dump(2) + "\n");
    } catch (const std::exception& e) {
      r.code = kExitError;
      r.error = std::string("error: ") + e.what();
      return r;
    }
    if (r.field_report.status == analysis::FieldReport::Status::kInvalidInput) r.code = kExitInvalidInput;
  }
  return r;
}

}  // namespace demcal::cli
