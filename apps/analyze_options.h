// The arguments of `demcal analyze` (analyze_command.h) and the analysis they run: one
// implementation for the command line and the Python module (apps/python, demcal.analyze), so
// both analyse a snapshot series with the same options and write the same files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/analysis/analysis_report.h"
#include "experiments/analysis/run_analysis_settings.h"
#include "experiments/analysis/run_outputs.h"
#include "experiments/analysis/strain_analysis.h"

namespace demcal::cli {

struct AnalyzeArguments {
  std::string snapshot_dir;
  std::string out;               ///< empty = out/analyze_<name of snapshot_dir>
  std::string format = "auto";   ///< auto, paper_km or csv (snapshot_series.h)
  std::vector<double> origin;    ///< [m] x,y subtracted from every centre; empty = 0,0
  std::string paper;             ///< a folder with a wedge.csv to overlay on wedge.png
  bool no_figures = false;
  bool no_fields = false;           ///< skip the strain fields and faults
  /// [m] strain grid cell and neighbourhood radius; unset = 200 and 250 m, times the run's
  /// length scale (run_analysis_settings.h)
  std::optional<double> strain_cell, fit_radius;
  double fault_threshold = 0.2;     ///< [-] incremental |distortional strain| of an active fault
  double drawn_threshold = 0.4;     ///< [-] cumulative |distortional strain| of a drawn fault
  std::string slope_trim = "intervals";  ///< wedge slope trim count: intervals (the script) or points
  bool quiet = false;
};

/// What analyze_snapshots found and wrote. `code` (exit_codes.h) and `error` (the message
/// after "demcal analyze: ", e.g. "invalid input: ...") say whether it failed; `failed_early`
/// marks a failure before the wedge results exist (bad arguments, folder or snapshot, or
/// wedge outputs that cannot be written), after which nothing else is filled in.
struct AnalyzeOutcome {
  int code = 0;
  std::string error;
  bool failed_early = false;
  std::filesystem::path dir;       ///< output folder
  std::filesystem::path run_dir;   ///< the folder above the snapshots (a demcal run's)
  analysis::RunAnalysisSettings settings;           ///< from run_dir/run.json when found
  analysis::ShorteningAnalysisOptions options;      ///< of the wedge analysis
  analysis::StrainAnalysisOptions strain_options;
  analysis::ShorteningAnalysis wedges;
  bool fields = false;             ///< strain fields computed (>= 2 snapshots, not no_fields)
  analysis::StrainAnalysis strain;
  bool run_fields = false;         ///< run_dir/run.json exists and fields were asked for
  analysis::FieldReport field_report;  ///< stress fields and bond breaks (when run_fields)
};

/// The analysis of `args.snapshot_dir` into `args.out` (figures excepted: the caller draws
/// them): wedge.csv, surface.csv, last_snapshot.csv, summary.json; the strain fields and
/// faults; for a demcal run folder the stress fields, bond breaks and run_fields.json.
AnalyzeOutcome analyze_snapshots(const AnalyzeArguments& args);

}  // namespace demcal::cli
