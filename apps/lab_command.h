// `demcal ucs MATERIAL.toml`, `demcal brazilian MATERIAL.toml` and `demcal repose
// MATERIAL.toml`: the laboratory tests of a material file (experiments/lab/lab_test.h,
// ucs_test.h, brazilian_test.h, repose_test.h; docs/lab-tests.md) on K specimens (seeds N,
// N+1, ..., N+K-1), run --jobs at a time.
//
// Output folder (default out/<test>_<material name>):
//   material.toml        the material as used (written back by the material writer)
//   summary.json         per seed: status, message, properties {value, unit}, run figures;
//                        summary {name: unit, count, mean, std, min, max}; options; timing
//   curves/<test>_seed<N>.csv, curves/<test>_seed<N>_breaks.csv, ..._particles.csv
//                        (repose: the surface profile, ..._particles.csv, ..._history.csv)
//   ucs: stress_strain.png, fracture.png; brazilian: force_displacement.png, fracture.png;
//   repose: heap.png     drawn by reports/lab/plot_lab.py (python3 with matplotlib;
//                        apps/figure_script.h); --no-figures skips them. A figure that cannot
//                        be drawn is a warning, not a failure.
// `demcal brazilian --ucs DIR/summary.json` adds ucs_to_tensile_ratio (the mean UCS of that
// summary over the mean tensile strength) to the summary and prints it; the UCS summary must
// be of the same material (its material.toml, when beside it, equal to this one; else the
// same name).
// `demcal repose` takes the family's seed, output and --dt options and its own (--friction,
// --base-friction, --width, --height, --base-length, --gravity, --compaction-stress,
// --max-time); the platen options of ucs and brazilian are not its.
// Exit codes (exit_codes.h): 0 every seed finished, 2 a bad material file, --ucs file or
// command line, or a test's invalid input (e.g. a specimen too small), 3 a test did not finish
// (unstable, no peak or not at rest, specimen failed), 1 an output that cannot be written.
#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "lab_options.h"

namespace demcal::cli {

CLI::App* add_ucs_command(CLI::App& app, UcsArguments& args);
CLI::App* add_brazilian_command(CLI::App& app, BrazilianArguments& args);
CLI::App* add_repose_command(CLI::App& app, ReposeArguments& args);
/// Run the tests, write the outputs, print to `out` and errors to `err`; return the exit code.
int run_ucs_command(const UcsArguments& args, std::ostream& out, std::ostream& err);
int run_brazilian_command(const BrazilianArguments& args, std::ostream& out, std::ostream& err);
int run_repose_command(const ReposeArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
