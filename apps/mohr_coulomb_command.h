// `demcal mohr-coulomb PEAKS.csv [--json] [--method sigma1_on_sigma3|t_on_s]`: the
// Mohr-Coulomb envelope of a series of failure states (calibration/mohr_coulomb.h), read from
// a PEAKS.csv file (calibration/peaks_csv.h for the format).
//
// Output: a table (c in MPa and Pa, phi, R^2, standard errors, the (s, t) fit, the states) on
// stdout; with --json only the `envelope` JSON object {"envelope": {...}} in SI units, whose
// keys cohesion [Pa], friction_angle_deg and r_squared other tools read.
// Exit codes (exit_codes.h): 0 an envelope, 2 a bad file or command line (the message names
// the file, line and column), 1 data that give no valid envelope (too few states, equal
// confining pressures, no friction angle in (0, 90) deg).
#pragma once

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

namespace demcal::cli {

struct MohrCoulombArguments {
  std::string peaks_csv;
  bool json = false;
  std::string method = "sigma1_on_sigma3";  ///< the primary fit: sigma1_on_sigma3 or t_on_s
};

/// Registers `mohr-coulomb` on the app; the arguments land in `args`.
CLI::App* add_mohr_coulomb_command(CLI::App& app, MohrCoulombArguments& args);
/// Reads the file, fits, prints to `out` (table or JSON) and errors to `err`. Returns the
/// exit code.
int run_mohr_coulomb(const MohrCoulombArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
