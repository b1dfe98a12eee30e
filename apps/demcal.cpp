// demcal: command-line entry point. Each subcommand lives in its own file (run_command.cpp,
// mohr_coulomb_command.cpp);
// this file only parses the command line and returns the subcommand's exit code
// (exit_codes.h).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "demcal_version.h"
#include "exit_codes.h"
#include "analyze_command.h"
#include "basal_friction_command.h"
#include "critical_taper_command.h"
#include "biaxial_command.h"
#include "calibrate_command.h"
#include "lab_command.h"
#include "sensitivity_command.h"
#include "shortening_command.h"
#include "mohr_coulomb_command.h"
#include "run_command.h"
#include "wait_policy.h"

int main(int argc, char** argv) {
  demcal::cli::prefer_passive_wait(argv);  // may re-execute the program (wait_policy.h)
  // Under an MPI launcher (calibration/mpi_runner.h); a plain run never touches MPI.
  std::unique_ptr<demcal::calibration::MpiSession> mpi;
  try {
    mpi = std::make_unique<demcal::calibration::MpiSession>(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return demcal::cli::kExitInvalidInput;
  }
  CLI::App app{"demcal: calibrate 2D DEM rock models and run the tectonic models they serve"};
  app.set_version_flag("--version", std::string("demcal ") + DEMCAL_VERSION);
  app.require_subcommand(1);
  app.footer("Run `demcal <subcommand> --help` for its options. Scene format: "
             "docs/scene-format.md");

  demcal::cli::RunArguments run_args;
  CLI::App* run = demcal::cli::add_run_command(app, run_args);
  std::string check_scene;
  CLI::App* check = demcal::cli::add_check_command(app, check_scene);
  demcal::cli::MohrCoulombArguments mohr_coulomb_args;
  CLI::App* mohr_coulomb = demcal::cli::add_mohr_coulomb_command(app, mohr_coulomb_args);
  demcal::cli::BiaxialArguments biaxial_args;
  CLI::App* biaxial = demcal::cli::add_biaxial_command(app, biaxial_args);
  demcal::cli::UcsArguments ucs_args;
  CLI::App* ucs = demcal::cli::add_ucs_command(app, ucs_args);
  demcal::cli::BrazilianArguments brazilian_args;
  CLI::App* brazilian = demcal::cli::add_brazilian_command(app, brazilian_args);
  demcal::cli::ReposeArguments repose_args;
  CLI::App* repose = demcal::cli::add_repose_command(app, repose_args);

  demcal::cli::AnalyzeArguments analyze_args;
  CLI::App* analyze = demcal::cli::add_analyze_command(app, analyze_args);
  demcal::cli::BasalFrictionArguments basal_args;
  CLI::App* basal = demcal::cli::add_basal_friction_command(app, basal_args);
  demcal::cli::CriticalTaperArguments taper_args;
  CLI::App* taper = demcal::cli::add_critical_taper_command(app, taper_args);
  demcal::cli::CalibrateArguments calibrate_args, pipeline_args;
  CLI::App* calibrate = demcal::cli::add_calibrate_command(app, calibrate_args);
  CLI::App* pipeline = demcal::cli::add_pipeline_command(app, pipeline_args);
  demcal::cli::SensitivityArguments sensitivity_args;
  CLI::App* sensitivity = demcal::cli::add_sensitivity_command(app, sensitivity_args);
  demcal::cli::ShorteningArguments shortening_args;
  const demcal::cli::ShorteningCommands shortening =
      demcal::cli::add_shortening_command(app, shortening_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with code 0; a bad command line is invalid input.
    const int code = app.exit(e);
    return code == 0 ? demcal::cli::kExitOk : demcal::cli::kExitInvalidInput;
  }
  if (calibrate->parsed()) return demcal::cli::run_calibrate_command(calibrate_args, *mpi, std::cout, std::cerr);
  if (pipeline->parsed()) return demcal::cli::run_pipeline_command(pipeline_args, *mpi, std::cout, std::cerr);
  if (sensitivity->parsed())
    return demcal::cli::run_sensitivity_command(sensitivity_args, *mpi, std::cout, std::cerr);
  if (shortening.run->parsed() && !shortening.compare->parsed())
    return demcal::cli::run_shortening_command(shortening_args, *mpi, std::cout, std::cerr);
  // The other commands are not distributed: rank 0 runs them alone.
  if (mpi->rank() > 0) return demcal::cli::kExitOk;
  if (analyze->parsed()) return demcal::cli::run_analyze_command(analyze_args, std::cout, std::cerr);
  if (basal->parsed()) return demcal::cli::run_basal_friction_command(basal_args, std::cout, std::cerr);
  if (taper->parsed()) return demcal::cli::run_critical_taper_command(taper_args, std::cout, std::cerr);
  if (shortening.compare->parsed())
    return demcal::cli::run_shortening_compare_command(shortening_args, std::cout, std::cerr);

  if (run->parsed()) return demcal::cli::execute_run_command(run_args);
  if (check->parsed()) return demcal::cli::execute_check_command(check_scene);
  if (mohr_coulomb->parsed())
    return demcal::cli::run_mohr_coulomb(mohr_coulomb_args, std::cout, std::cerr);
  if (biaxial->parsed()) return demcal::cli::run_biaxial_command(biaxial_args, std::cout, std::cerr);
  if (ucs->parsed()) return demcal::cli::run_ucs_command(ucs_args, std::cout, std::cerr);
  if (brazilian->parsed()) return demcal::cli::run_brazilian_command(brazilian_args, std::cout, std::cerr);
  if (repose->parsed()) return demcal::cli::run_repose_command(repose_args, std::cout, std::cerr);
  return demcal::cli::kExitInvalidInput;
}
