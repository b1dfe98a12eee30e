// `demcal calibrate CONFIG.toml [--method NAME] [--quick] [--resume] [--out DIR]`: a
// calibration campaign (calibration/campaign.h) from a campaign file
// (calibration/campaign_config.h; the mission case is data/calibrations/li2022.toml).
// `demcal pipeline CONFIG.toml [...] [--sandbox FILE] [--from FILE] [--total-shortening M]`:
// the same, then, when every target was hit, the model the material is for: the shortening
// experiment (apps/shortening_command.h) of the sandbox file (default
// data/shortening/li2022.toml) with the calibrated material, into OUT/shortening.
//
// Output folder (default out/calibrate_<campaign name>[_quick]): calibrated_material.toml,
// evaluations.csv, history.csv, summary.json, config.json, report.md and the figures
// (calibration/campaign_report.h). A folder that already holds an evaluations.csv is refused
// unless --resume is given: a campaign never overwrites another's log.
//
// Under mpirun (calibration/mpi_runner.h) every rank runs this command; rank 0 searches and
// writes, the others simulate what it sends.
//
// Exit codes (exit_codes.h): 0 every target hit, 3 the targets were not all reached (the
// closest point is still written, with the diagnosis) or no evaluation succeeded, 2 a bad
// configuration, material, target file or command line, 1 an output that cannot be written.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "calibrate_options.h"
#include "calibration/mpi_runner.h"

namespace demcal::cli {

CLI::App* add_calibrate_command(CLI::App& app, CalibrateArguments& args);
CLI::App* add_pipeline_command(CLI::App& app, CalibrateArguments& args);
int run_calibrate_command(const CalibrateArguments& args, const calibration::MpiSession& mpi, std::ostream& out,
                          std::ostream& err);
int run_pipeline_command(const CalibrateArguments& args, const calibration::MpiSession& mpi, std::ostream& out,
                         std::ostream& err);

}  // namespace demcal::cli
