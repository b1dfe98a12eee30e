// demcal: command-line entry point. Each subcommand lives in its own file (run_command.cpp,
// mohr_coulomb_command.cpp);
// this file only parses the command line and returns the subcommand's exit code
// (exit_codes.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "demcal_version.h"
#include "exit_codes.h"
#include "biaxial_command.h"
#include "mohr_coulomb_command.h"
#include "run_command.h"

int main(int argc, char** argv) {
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with code 0; a bad command line is invalid input.
    const int code = app.exit(e);
    return code == 0 ? demcal::cli::kExitOk : demcal::cli::kExitInvalidInput;
  }
  if (run->parsed()) return demcal::cli::execute_run_command(run_args);
  if (check->parsed()) return demcal::cli::execute_check_command(check_scene);
  if (mohr_coulomb->parsed())
    return demcal::cli::run_mohr_coulomb(mohr_coulomb_args, std::cout, std::cerr);
  if (biaxial->parsed()) return demcal::cli::run_biaxial_command(biaxial_args, std::cout, std::cerr);
  return demcal::cli::kExitInvalidInput;
}
