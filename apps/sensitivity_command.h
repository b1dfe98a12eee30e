// `demcal sensitivity CONFIG.toml [--quick] [--at MATERIAL.toml] [--resume] [--out DIR]`: how
// the macro observables of a campaign's suite depend on its micro-parameters
// (calibration/sensitivity.h): one-at-a-time sweeps over each parameter's range and Morris
// elementary effects, run as two batches (in parallel, and over MPI ranks under mpirun), and
// which micro-parameters the targets constrain (identifiability from the Jacobian of the
// target residuals at the centre).
//
// The campaign file is the calibration's (calibration/campaign_config.h): its parameters and
// bounds, its suite, its targets plus the [sensitivity] observables; method.levels and
// method.trajectories set the designs, method.seed the Morris draws. The centre of the sweeps
// and of the Jacobian is the start point, or the material of --at (e.g. a calibrated one).
//
// Output folder (default out/sensitivity_<name>[_quick]): evaluations.csv (every simulation,
// resumable), oat.csv, morris.csv, morris_runs.csv, identifiability.csv, singular_values.csv,
// summary.json, report.md, and tornado.png, morris.png, oat.png, identifiability.png
// (reports/calibration/plot_sensitivity.py).
//
// Exit codes: 0 done (some failed runs are reported, not fatal), 3 no usable result, 2 bad
// input, 1 an output that cannot be written.
#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "calibration/mpi_runner.h"

namespace demcal::cli {

struct SensitivityArguments {
  std::string config;
  std::string out;   ///< empty = out/sensitivity_<name>[_quick]
  std::string at;    ///< material file for the centre; empty = the start point
  bool quick = false;
  bool resume = false;
  bool no_figures = false;
  bool quiet = false;
};

CLI::App* add_sensitivity_command(CLI::App& app, SensitivityArguments& args);
int run_sensitivity_command(const SensitivityArguments& args, const calibration::MpiSession& mpi, std::ostream& out,
                            std::ostream& err);

}  // namespace demcal::cli
