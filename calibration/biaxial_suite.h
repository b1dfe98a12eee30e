// A biaxial suite: the biaxial test (experiments/biaxial/biaxial_test.h) of one material at a
// list of confining pressures, on one or several specimen seeds, and the Mohr-Coulomb
// envelopes of its peaks and residuals (mohr_coulomb.h). This is the unit the calibration
// evaluates: a material in, observables (c, phi, residual c and phi, E, nu, peaks) out.
//
// Procedure:
//   1. One specimen per seed (build_specimen with options.specimen and that seed), built in
//      parallel across seeds.
//   2. Every (seed, pressure) test, `jobs` at a time, each on options.test.threads OpenMP
//      threads. Every test is deterministic, so the result does not depend on `jobs`.
//   3. Per seed: the peak envelope from (sigma_3, sigma_3 + q_peak) and the residual envelope
//      from (sigma_3, sigma_3 + q_residual) of its converged tests. sigma_3 is the target
//      confining pressure (the servo holds it within 1 %; the measured value at the peak is in
//      the test's result).
//   4. Over all seeds ("pooled"): the same fits on the converged tests of every seed. With the
//      same pressures for every seed this is the fit of the per-pressure mean peaks. The
//      spread over seeds is reported as the mean, sample standard deviation, minimum and
//      maximum of the per-seed c and phi (and of E, nu), and the standard error of the mean
//      (std / sqrt(K)): one random specimen is one sample of the material.
//
// Status: kOk when every specimen and test converged and the pooled peak envelope is valid;
// kTestsFailed when a specimen or a test did not converge (the envelopes are still fitted on
// the tests that did, if at least two per fit); kNoEnvelope when every test converged but
// the fit failed (e.g. phi <= 0); kInvalidInput when the options are invalid (nothing run).
// run_biaxial_suite() never throws for bad input or a failed run (std::bad_alloc aside).
//
// Units: SI (Pa, m, s), compression positive, angles in degrees only in *_deg fields.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "calibration/mohr_coulomb.h"
#include "experiments/biaxial/biaxial_test.h"
#include "experiments/material/dem_material.h"
#include "experiments/biaxial/specimen.h"

namespace demcal::calibration {

struct BiaxialSuiteOptions {
  /// Confining pressures sigma_3 [Pa], each > 0. Default: the paper's 10, 20, 40, 60, 80 MPa.
  std::vector<double> confining_pressures = {10e6, 20e6, 40e6, 60e6, 80e6};
  /// Specimen seeds, one specimen each (at least one, no repeats). Default {1}.
  std::vector<uint64_t> seeds = {1};
  /// Specimen preparation; its `seed` is replaced by each of `seeds`.
  biaxial::SpecimenOptions specimen;
  /// The test; its confining_pressure is replaced by each of `confining_pressures`.
  biaxial::BiaxialOptions test;
  /// Tests (and specimens) run at the same time; 0 = hardware threads / test.threads (at
  /// least 1). Default 0.
  int jobs = 0;
  MohrCoulombOptions fit;

  bool IsValid(std::string* error) const;
};

/// Named settings of the suite (reports/biaxial/README.md, "Speed against error", for the
/// measurements behind them). Both: dt = 0.05 s, the paper's pressures, one seed.
///   kPaper: the paper's protocol as far as known: 4 km x 8 km specimen (1670 particles of the
///           paper's mix), 2e-5 /s to 20 % axial strain, full curves (peak and residual).
///           One test: about 17 s on one core.
///   kFast:  for calibration: 5.6 km x 11.2 km (about 3300 particles), 8e-5 /s, stopped once
///           the deviator has fallen below 70 % of the peak. Numerics (rate, stop) within
///           0.22 MPa and 0.1 deg of the slowest settings on the same specimens, and the
///           smallest seed spread measured (c 0.17 MPa, phi 0.32 deg, four seeds); about 25 s
///           of one core for the five pressures. The residual is that of the stopped curve,
///           not the one at 20 % strain.
enum class SuiteProfile { kPaper, kFast };
/// "paper" or "fast".
const char* to_string(SuiteProfile profile);
/// The options of a profile (seeds {1}, jobs automatic).
BiaxialSuiteOptions suite_profile(SuiteProfile profile);
/// The material's laboratory defaults (DemMaterial::laboratory, the `[laboratory]` table)
/// over a profile's options: specimen width and height, compaction stress, strain rate, the
/// averaging window, and
/// the time step of preparation and tests (time_step: dt fixed; time_step_safety: dt = safety
/// x the critical step, re-evaluated). Unset fields leave the options as they are; a material
/// without the table changes nothing.
void apply_laboratory_defaults(const biaxial::DemMaterial& material, BiaxialSuiteOptions& options);

/// Mean, sample standard deviation (0 for one value), extremes and count of a quantity over
/// the seeds; NaN fields when there are no values.
struct SeedSpread {
  int count = 0;
  double mean = kUndefined;
  double std_dev = kUndefined;
  double std_error = kUndefined;  ///< std_dev / sqrt(count)
  double min = kUndefined;
  double max = kUndefined;
};
/// Spread of the finite values of `values`.
SeedSpread seed_spread(const std::vector<double>& values);

/// One test of the suite.
struct SuiteTest {
  uint64_t seed = 0;
  double confining_pressure = 0.0;  ///< target sigma_3 [Pa]
  biaxial::BiaxialResult result;
};

/// One specimen and its envelopes.
struct SuiteSeed {
  uint64_t seed = 0;
  biaxial::Specimen specimen;  ///< particles dropped after the tests (keeps the summary)
  PeakAndResidualEnvelopes envelopes;  ///< of this seed's converged tests
  double mean_youngs_modulus = kUndefined;  ///< [Pa] mean over its converged tests
  double mean_poisson_ratio = kUndefined;   ///< [-]
  bool all_converged = false;               ///< specimen ok and every test converged
};

struct BiaxialSuiteResult {
  enum Status { kOk, kTestsFailed, kNoEnvelope, kInvalidInput };
  Status status = kInvalidInput;
  std::string message;

  std::string material;
  double thickness = 0.0;            ///< stress thickness t [m] (the same for all tests)
  std::vector<SuiteSeed> seeds;      ///< in the order of options.seeds
  std::vector<SuiteTest> tests;      ///< seed-major, pressures in the order given
  PeakAndResidualEnvelopes pooled;   ///< over every converged test of every seed

  // Spread over the seeds of the per-seed values (only seeds whose fit succeeded).
  SeedSpread cohesion;               ///< [Pa]
  SeedSpread friction_angle_deg;     ///< [deg]
  SeedSpread residual_cohesion;      ///< [Pa]
  SeedSpread residual_friction_angle_deg;  ///< [deg]
  SeedSpread youngs_modulus;         ///< [Pa] per-seed mean over pressures
  SeedSpread poisson_ratio;          ///< [-]

  int tests_run = 0;
  int tests_converged = 0;
  int tests_rerun_dt = 0;  ///< tests rerun at a smaller dt after the time-step guard
  double worst_servo_deviation = 0.0;  ///< max over the converged tests [-]
  double wall_time_s = 0.0;            ///< whole suite [s]
  double test_time_s = 0.0;            ///< sum of the tests' own times [s] (cost in core time)
  int jobs = 0;                        ///< used

  bool ok() const { return status == kOk; }
  /// The envelope other tools read: the pooled peak envelope.
  const MohrCoulombEnvelope& envelope() const { return pooled.peak; }
};
const char* to_string(BiaxialSuiteResult::Status status);

/// Called (from a worker thread, one call at a time) as each test finishes: the test, and the
/// numbers of finished and total tests.
using SuiteProgress = std::function<void(const SuiteTest& test, int done, int total)>;

/// Runs the suite as described above. Never throws for bad input or failed runs.
BiaxialSuiteResult run_biaxial_suite(const biaxial::DemMaterial& material,
                                     const BiaxialSuiteOptions& options,
                                     const SuiteProgress& progress = {});

}  // namespace demcal::calibration
