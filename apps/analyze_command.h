// `demcal analyze SNAPSHOT_DIR [--out DIR] [--no-figures] [--format auto|paper_km|csv]
// [--origin X,Y] [--paper DIR2] [--quiet]`: the wedge geometry (crest, toe, height, width,
// slope angle; Li et al. 2022 section 9) of every snapshot of a shortening run, in file-name
// order (experiments/shortening/analysis_report.h).
//
// SNAPSHOT_DIR holds the paper's `x y r colour` km snapshots (*.txt, e.g.
// ../shared/data/li2022/snapshots) or the particles_<step>.csv snapshots of a demcal run
// (walls in the groups bottom/left/right; --origin removes a coordinate offset such as the
// authors' 1000,1000 m).
//
// Output folder (default out/analyze_<name of SNAPSHOT_DIR>):
//   wedge.csv, surface.csv, last_snapshot.csv, summary.json   see analysis_report.h
//   wedge.png, particles.png   drawn by reports/shortening/plot_wedge.py (python3 with
//                        matplotlib: $DEMCAL_PYTHON, else /usr/bin/python3, else python3 on the
//                        PATH); --no-figures skips them; --paper DIR2 overlays DIR2/wedge.csv.
//                        A figure that cannot be drawn is a warning, not a failure.
// The table of the wedges on stdout (--quiet: one line).
// Exit codes (exit_codes.h): 0 the series was analysed (snapshots without a wedge are listed
// as warnings and in summary.json), 2 a missing folder, a bad snapshot file (the message names
// the file and line) or a bad command line, 1 an output that cannot be written.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace demcal::cli {

struct AnalyzeArguments {
  std::string snapshot_dir;
  std::string out;               ///< empty = out/analyze_<name of snapshot_dir>
  std::string format = "auto";   ///< auto, paper_km or csv (snapshot_series.h)
  std::vector<double> origin;    ///< [m] x,y subtracted from every centre; empty = 0,0
  std::string paper;             ///< a folder with a wedge.csv to overlay on wedge.png
  bool no_figures = false;
  bool quiet = false;
};

/// Registers `analyze` on the app; the arguments land in `args`.
CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& args);
/// Reads and analyses the snapshots, writes the outputs and the figures, prints to `out` and
/// errors to `err`. Returns the exit code.
int run_analyze_command(const AnalyzeArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
