// The biaxial test as a member of the laboratory-test family (experiments/lab/lab_test.h),
// "biaxial": one specimen seed of a biaxial suite (biaxial_suite.h), i.e. the biaxial test
// (experiments/biaxial/biaxial_test.h) at every confining pressure of the options on one
// specimen, and the Mohr-Coulomb envelopes of its peaks and residuals (mohr_coulomb.h).
// It lives in calibration/ because the envelope fit does (experiments/ must not depend on
// calibration/).
//
// Procedure: run_biaxial_suite() with the options, the seed run as its only seed, one test at
// a time (jobs = 1; run_lab_seeds() runs the seeds side by side) and the given OpenMP threads
// for the specimen and the tests. The numbers are therefore those of the suite's per-seed
// results for the same options and seed, bit for bit. options.seeds and options.jobs are not
// read. The material's [laboratory] defaults are not applied here: call
// apply_laboratory_defaults() on the options first if wanted.
//
// Properties (LabResult::properties, SI; <p> is the pressure label of biaxial_pressure_label,
// e.g. "10MPa", "0.05MPa", as in the suite's curve names):
//   cohesion [Pa], friction_angle_deg [deg], envelope_r_squared [-]
//                                 the peak envelope of the seed (the suite's
//                                 SuiteSeed::envelopes.peak: fit of (sigma_3, sigma_3 + q_peak),
//                                 sigma_3 the target pressure; options.fit);
//   residual_cohesion [Pa], residual_friction_angle_deg [deg], residual_envelope_r_squared [-]
//                                 the residual envelope (SuiteSeed::envelopes.residual), only
//                                 when that fit succeeded;
//   youngs_modulus [Pa], poisson_ratio [-]
//                                 the means over the pressures (SuiteSeed::mean_youngs_modulus,
//                                 mean_poisson_ratio);
//   per pressure of a converged test: peak_deviator_<p> [Pa], residual_deviator_<p> [Pa],
//   youngs_modulus_<p> [Pa], poisson_ratio_<p> [-] (BiaxialResult's fields).
// Curve: the peaks of the converged tests, columns sigma3[Pa] (target), peak_deviator[Pa],
// axial_strain_at_peak[-], peak_sigma1[Pa] (the measured sigma_1 at the peak; the fit uses
// sigma3 + peak_deviator).
// Run figures per pressure (every test that ran): worst_servo_deviation_<p> [-], dt_<p> [s],
// max_dt_ratio_<p> [-], bonds_created_<p> [-], confinement_steps_<p> [steps],
// loading_steps_<p> [steps]; and thickness [m], packing [-], specimen_steps [steps],
// specimen_seconds [s], envelope_points [-].
// Tables: one per pressure that produced rows, named <p> (e.g. "10MPa", written as
// curves/biaxial_seed<N>_10MPa.csv), with the columns of write_biaxial_csv (BiaxialRow).
// steps: confinement + loading steps summed over the pressures (not the specimen's);
// particles: of the specimen.
//
// Status:
//   kOk             every test converged, the peak envelope fit succeeded and every property
//                   is finite (a failed residual fit only drops the residual properties; the
//                   message says so);
//   kInvalidInput   invalid options (biaxial_lab_options_valid) or material, or a specimen
//                   with invalid options: nothing run;
//   kSpecimenFailed the specimen could not be built (placement, unstable, not settled);
//   kUnstable       a test ended kUnstable (World unstable, particle lost, dt too large);
//   kNotFinished    a test ended kMaxSteps or kServoFailed, or the peak envelope could not be
//                   fitted, or a property is not finite.
// With several failed tests the worst (lab::severity) decides; the message gives how many
// failed and names the worst one's pressure, termination and message.
// Never throws for bad input or a failed run (std::bad_alloc aside) and never exits.
//
// Usage:
//   calibration::BiaxialSuiteOptions o = calibration::suite_profile(SuiteProfile::kFast);
//   lab::LabSeedsResult r = lab::run_lab_seeds(
//       "biaxial", calibration::biaxial_lab_test(o), material, {1, 2, 3}, 1, 0);
//   r.options = calibration::describe(o);
//   lab::write_lab_outputs(r, "data/materials/li2022.toml", "out/biaxial_li2022");
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "calibration/biaxial_suite.h"
#include "calibration/suite_report.h"  // biaxial_pressure_label
#include "experiments/lab/lab_test.h"

namespace demcal::calibration {

/// The options as the lab test reads them: BiaxialSuiteOptions::IsValid (options.seeds and
/// options.jobs not read), and at least two confining pressures that the envelope fit does
/// not count as equal (MohrCoulombOptions::equal_pressure_tolerance) and whose labels
/// (biaxial_pressure_label) all differ, since they name the properties.
bool biaxial_lab_options_valid(const BiaxialSuiteOptions& options, std::string* error);

/// The options as name -> (value, unit, meaning), for LabSeedsResult::options (summary.json):
/// the pressures as confining_pressures.<p>, the specimen (specimen.*), the test (test.*) and
/// the fit (fit.*). Enumerations and switches as numbers (the meaning says which is which).
std::map<std::string, lab::Property> describe(const BiaxialSuiteOptions& options);

/// The lab result of seed `seed_index` (the index in suite.seeds) of a suite that has run, as
/// described above (bookkeeping only; seconds = the specimen's build time + the tests' own
/// times). An index out of range gives kInvalidInput.
lab::LabResult biaxial_lab_result(const BiaxialSuiteResult& suite, std::size_t seed_index);

/// Runs the test for one seed on `threads` OpenMP threads (0 = the OpenMP default) and
/// returns its result; seconds is the wall-clock time of the call.
lab::LabResult run_biaxial_lab_test(const biaxial::DemMaterial& material, const BiaxialSuiteOptions& options,
                                    uint64_t seed, int threads);

/// The test as a LabTestFunction (options bound; the seed and threads given per call).
lab::LabTestFunction biaxial_lab_test(const BiaxialSuiteOptions& options);

}  // namespace demcal::calibration
