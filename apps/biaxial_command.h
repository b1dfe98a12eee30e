// `demcal biaxial MATERIAL.toml [--pressure MPa ...] [--out DIR] [options]`: biaxial
// compression tests of a material file (experiments/biaxial/material_file.h) at several
// confining pressures on one specimen (experiments/biaxial/specimen.h), and the Mohr-Coulomb
// envelope of their peaks (calibration/mohr_coulomb.h).
//
// Output folder (default out/biaxial_<material name>):
//   material.toml        the material as used (written back by the material writer)
//   biaxial_<P>MPa.csv   the curve of each test (units in the header, thickness in a comment)
//   peaks.csv            sigma3[MPa],deviator[MPa] of the converged tests (demcal mohr-coulomb)
//   summary.json         specimen, options, every test's results and summary, the envelope
// One line per test and the envelope on stdout.
// Exit codes (exit_codes.h): 0 every test converged, 2 a bad material file or command line,
// 3 the specimen or a test failed (unstable, servo failed, step limit), 1 an output that
// cannot be written.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace demcal::cli {

struct BiaxialArguments {
  std::string material;
  std::string out;                    ///< empty = out/biaxial_<material name>
  std::vector<double> pressures_mpa = {10.0, 20.0, 40.0, 60.0, 80.0};  ///< the paper's
  double width = 4000.0;              ///< specimen width [m]
  double height = 8000.0;             ///< specimen height [m]
  uint64_t seed = 1;
  double compaction_mpa = 2.0;        ///< specimen compaction stress [MPa]
  double strain_rate = 2.0e-5;        ///< [1/s]
  double max_strain = 0.2;            ///< [-]
  double post_peak_stop = 0.0;        ///< fraction of the peak [-]; 0 = off
  double wall_friction = 0.0;         ///< [-]
  bool bond_after_confinement = false;
  int threads = 1;                    ///< per test
  int jobs = 1;                       ///< tests run at the same time
  bool quiet = false;
};

/// Registers `biaxial` on the app; the arguments land in `args`.
CLI::App* add_biaxial_command(CLI::App& app, BiaxialArguments& args);
/// Runs the tests, writes the outputs, prints to `out` and errors to `err`. Returns the
/// exit code.
int run_biaxial_command(const BiaxialArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
