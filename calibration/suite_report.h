// The outputs of a biaxial suite (biaxial_suite.h): the JSON summary other tools read, the
// tables, the curves, and the terminal table.
//
// Output folder (write_suite_outputs):
//   summary.json          see suite_summary_json below (the keys other tools rely on)
//   tests.csv             one row per test: seed, sigma_3, termination, peak, strain at peak,
//                         residual, E, nu, servo deviation, bonds broken, wall time (units in
//                         the header)
//   peaks.csv             sigma3[MPa],sigma1_peak... the converged peaks, readable by
//                         `demcal mohr-coulomb` (header sigma3[MPa],deviator[MPa])
//   residuals.csv         the same for the residual deviators
//   curves/seed<S>_<P>MPa.csv   the curve of each test (biaxial_test.h, write_biaxial_csv)
// Every file is written whole to a temporary name and renamed, so an interrupted run never
// leaves a half-written file behind.
//
// summary.json (SI units; the "units" object repeats them):
//   version, material, material_file, status, message, all_finished (bool),
//   thickness_m, seeds [..], confining_pressures [Pa],
//   envelope           pooled peak envelope (mohr_coulomb.h to_json: cohesion [Pa],
//                      friction_angle_deg, r_squared, standard errors, both fits)
//   residual_envelope  pooled residual envelope (same keys)
//   seed_spread        {cohesion, friction_angle_deg, residual_cohesion,
//                      residual_friction_angle_deg, youngs_modulus, poisson_ratio}: each
//                      {count, mean, std_dev, std_error, min, max}
//   by_seed            [{seed, specimen {...}, envelope, residual_envelope,
//                      mean_youngs_modulus, mean_poisson_ratio, all_converged}]
//   tests              [{seed, confining_pressure [Pa], termination, message, peak_deviator
//                      [Pa], axial_strain_at_peak [-], peak_sigma1, peak_sigma3,
//                      residual_deviator, youngs_modulus [Pa], poisson_ratio,
//                      worst_servo_deviation, ..., wall_time_s, curve (relative path)}]
//   options            {specimen {...}, test {...}, jobs}
//   timing             {wall_time_s, test_time_s, tests_run, tests_converged, jobs}
// Undefined numbers (a failed fit, a test that did not reach half its peak) are null.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "calibration/biaxial_suite.h"

namespace demcal::calibration {

/// The relative path of a test's curve in the output folder: curves/seed<S>_<P>MPa.csv.
std::string suite_curve_path(const SuiteTest& test);

/// The label of a confining pressure [Pa] in names: its value in MPa as printf "%g" followed
/// by "MPa" (10e6 -> "10MPa", 5e4 -> "0.05MPa"): the curve files above and the property
/// names of the biaxial lab test (biaxial_lab_test.h).
std::string biaxial_pressure_label(double pressure);

/// The suite's options as summary.json's "options" object.
nlohmann::ordered_json suite_options_json(const BiaxialSuiteOptions& options);
nlohmann::ordered_json suite_summary_json(const BiaxialSuiteResult& result,
                                          const BiaxialSuiteOptions& options,
                                          const std::string& material_file);

/// Writes every file listed above into `dir` (created if needed). Throws std::runtime_error
/// naming the file that cannot be written.
void write_suite_outputs(const BiaxialSuiteResult& result, const BiaxialSuiteOptions& options,
                         const std::string& material_file, const std::filesystem::path& dir);

/// The terminal table: one line per test (pressure, peak, strain at peak, residual, E, nu,
/// servo deviation, time), the envelopes, and the seed spread when there are several seeds.
std::string suite_table(const BiaxialSuiteResult& result);

}  // namespace demcal::calibration
