// `demcal analyze SNAPSHOT_DIR [--out DIR] [--no-figures] [--format auto|paper_km|csv]
// [--origin X,Y] [--paper DIR2] [--quiet]`: the wedge geometry (crest, toe, height, width,
// slope angle; Li et al. 2022 section 9) of every snapshot of a shortening run, in file-name
// order (experiments/analysis/analysis_report.h).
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
// Strain fields and faults (experiments/analysis/strain_analysis.h), on by default when the
// series has two snapshots or more; --no-fields skips them:
//   strain/strain_<stem>.csv, faults.csv, fault_onsets.csv, fault_activity.csv,
//   strain_summary.json     see strain_analysis.h (cumulative and incremental volumetric and
//                        distortional strain per 200 m cell, the tracked faults and their onsets)
//   strain_maps.png, distortional_maps.png   drawn by reports/shortening/plot_strain.py
//                        (Figs. 10 and 11 of the paper), unless --no-figures.
//   --strain-cell M [m] grid cell (200), --fit-radius M [m] neighbourhood radius (250),
//   --fault-threshold X [-] incremental |distortional strain| of an active fault cell (0.2 per
//   step), --drawn-threshold X [-] cumulative |distortional strain| of a drawn fault cell (0.4)
//   (fault_detection.h: the units, and why not the paper's "4").
// The table of the wedges on stdout (--quiet: one line), then the table of the faults.
// Exit codes (exit_codes.h): 0 the series was analysed (snapshots without a wedge are listed
// as warnings and in summary.json), 2 a missing folder, a bad snapshot file (the message names
// the file and line) or a bad command line, 1 an output that cannot be written.
#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "analyze_options.h"

namespace demcal::cli {

/// Registers `analyze` on the app; the arguments land in `args`.
CLI::App* add_analyze_command(CLI::App& app, AnalyzeArguments& args);
/// Reads and analyses the snapshots, writes the outputs and the figures, prints to `out` and
/// errors to `err`. Returns the exit code.
int run_analyze_command(const AnalyzeArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
