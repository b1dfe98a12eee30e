// `demcal biaxial MATERIAL.toml [--pressures 10,20,40,60,80] [--seed N] [--seeds K]
// [--out DIR] [options]`: the biaxial suite (calibration/biaxial_suite.h) of a material file
// (experiments/material/material_file.h): tests at every confining pressure on K specimens
// (seeds N, N+1, ..., N+K-1), the Mohr-Coulomb envelopes of their peaks and residuals, and the
// figures.
//
// Output folder (default out/biaxial_<material name>):
//   material.toml        the material as used (written back by the material writer)
//   summary.json, tests.csv, peaks.csv, residuals.csv, curves/   see calibration/suite_report.h
//   stress_strain.png, mohr.png, bonds.png   drawn by reports/biaxial/plot_biaxial.py (python3
//                        with matplotlib; the interpreter is $DEMCAL_PYTHON, else
//                        /usr/bin/python3, else python3 on the PATH); --no-figures skips them.
//                        A figure that cannot be drawn is a warning, not a failure.
// A progress line per finished test, then the table and the envelopes on stdout.
// Exit codes (exit_codes.h): 0 every test converged (whether an envelope could be fitted
// or not: summary.json's envelope.status says), 2 a bad material file or command line,
// 3 the specimen or a test failed (unstable, servo failed, step limit), 1 an output that
// cannot be written.
#pragma once

#include <cmath>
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
  double width = std::nan("");       ///< specimen width [m]; NaN: the profile's
  double height = std::nan("");      ///< specimen height [m]; NaN: the profile's
  uint64_t seed = 1;                  ///< first specimen seed
  int seeds = 1;                      ///< number of specimen seeds (seed, seed + 1, ...)
  double compaction_mpa = std::nan("");  ///< specimen compaction stress [MPa]; NaN: the
                                         ///< material's [laboratory] value, else 2 MPa
  std::string profile = "paper";      ///< calibration/biaxial_suite.h SuiteProfile
  // NaN: the profile's value.
  double strain_rate = std::nan("");  ///< [1/s]
  double max_strain = std::nan("");   ///< [-]
  double post_peak_stop = std::nan("");  ///< fraction of the peak [-]; 0 = off
  double wall_friction = 0.0;         ///< [-]
  double gravity = 0.0;               ///< along -y [m/s^2]
  double preparation_friction = 0.0;  ///< particle friction of the specimen preparation [-]
  int dt_retries = 2;                 ///< BiaxialOptions::dt_retries
  bool bond_after_confinement = false;
  int threads = 1;                    ///< per test
  double dt = std::nan("");           ///< time step [s] of the tests; NaN: the material's
                                      ///< [laboratory] time step, else 0.05 s (the specimen keeps its own)
  int averaging_steps = 0;            ///< window of the peak and servo means [steps]; 0: 100
  std::string boundary = "rigid";
  double membrane_stiffness = std::nan("");  ///< chain springs k_c / (sigma_3 t) [-]; NaN: 20
  std::string membrane_ends = "free";        ///< "free" (in x) or "clamped" (to the platens during the loading)
  int jobs = 0;                       ///< tests run at the same time; 0 = cores / threads
  bool quiet = false;
  bool no_figures = false;
  std::string paper_peaks;            ///< PEAKS.csv overlaid on the Mohr figure (optional)
};

/// Registers `biaxial` on the app; the arguments land in `args`.
CLI::App* add_biaxial_command(CLI::App& app, BiaxialArguments& args);
/// Runs the tests, writes the outputs, prints to `out` and errors to `err`. Returns the
/// exit code.
int run_biaxial_command(const BiaxialArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
