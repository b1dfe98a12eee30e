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

#include "biaxial_options.h"

namespace demcal::cli {

/// Registers `biaxial` on the app; the arguments land in `args`.
CLI::App* add_biaxial_command(CLI::App& app, BiaxialArguments& args);
/// Runs the tests, writes the outputs, prints to `out` and errors to `err`. Returns the
/// exit code.
int run_biaxial_command(const BiaxialArguments& args, std::ostream& out, std::ostream& err);

}  // namespace demcal::cli
