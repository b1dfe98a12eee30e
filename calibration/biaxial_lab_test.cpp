#include "calibration/biaxial_lab_test.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <set>
#include <stdexcept>
#include <vector>

#include "experiments/scene/wall_clock.h"

namespace demcal::calibration {

namespace {

using lab::LabResult;
using lab::Property;

constexpr const char* kTestName = "biaxial";

// The columns of a pressure's table: write_biaxial_csv's header (biaxial_test.h).
const char* const kRowColumns[] = {
    "step[-]",           "time[s]",          "axial_strain[-]",         "lateral_strain[-]",
    "volumetric_strain[-]", "sigma1[Pa]",    "sigma3[Pa]",              "deviator[Pa]",
    "width[m]",          "height[m]",        "bonds_intact[-]",         "bonds_broken_tension[-]",
    "bonds_broken_shear[-]", "inertial_number[-]", "kinetic_energy_ratio[-]", "unbalanced_force_ratio[-]"};

const char* const kPeakColumns[] = {"sigma3[Pa]", "peak_deviator[Pa]", "axial_strain_at_peak[-]",
                                    "peak_sigma1[Pa]"};

std::string mpa(double pa) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g MPa", pa * 1e-6);
  return buf;
}

LabResult::Status lab_status(biaxial::BiaxialSummary::Termination t) {
  switch (t) {
    case biaxial::BiaxialSummary::kConverged: return LabResult::kOk;
    case biaxial::BiaxialSummary::kUnstable: return LabResult::kUnstable;
    case biaxial::BiaxialSummary::kServoFailed:
    case biaxial::BiaxialSummary::kMaxSteps: return LabResult::kNotFinished;
    case biaxial::BiaxialSummary::kInvalidInput: return LabResult::kInvalidInput;
  }
  return LabResult::kInvalidInput;
}

lab::Curve rows_table(const biaxial::BiaxialResult& result) {
  lab::Curve c;
  c.columns.assign(std::begin(kRowColumns), std::end(kRowColumns));
  c.rows.reserve(result.rows.size());
  for (const biaxial::BiaxialRow& row : result.rows)
    c.rows.push_back({static_cast<double>(row.step), row.time, row.axial_strain, row.lateral_strain,
                      row.volumetric_strain, row.sigma1, row.sigma3, row.deviator, row.width, row.height,
                      static_cast<double>(row.bonds_intact), static_cast<double>(row.bonds_broken_tension),
                      static_cast<double>(row.bonds_broken_shear), row.inertial_number, row.kinetic_energy_ratio,
                      row.unbalanced_force_ratio});
  return c;
}

LabResult invalid(uint64_t seed, const std::string& message) {
  LabResult r;
  r.test = kTestName;
  r.seed = seed;
  r.status = LabResult::kInvalidInput;
  r.message = message;
  return r;
}

}  // namespace

bool biaxial_lab_options_valid(const BiaxialSuiteOptions& options, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  BiaxialSuiteOptions o = options;
  o.seeds = {1};  // not read: the seed is the one run
  o.jobs = 1;
  std::string why;
  if (!o.IsValid(&why)) return fail(why);
  const std::vector<double>& p = options.confining_pressures;
  if (p.size() < 2) return fail("confining_pressures: the envelope needs at least two pressures");
  const auto [lo, hi] = std::minmax_element(p.begin(), p.end());
  if (*hi - *lo <= options.fit.equal_pressure_tolerance * *hi)
    return fail("confining_pressures: the envelope needs at least two different pressures");
  std::set<std::string> labels;
  for (double x : p)
    if (!labels.insert(biaxial_pressure_label(x)).second)
      return fail("confining_pressures: two pressures share the label " + biaxial_pressure_label(x) +
                  " (a pressure given twice?); every pressure names its own properties");
  return true;
}

std::map<std::string, Property> describe(const BiaxialSuiteOptions& o) {
  auto count = [](int64_t v) { return static_cast<double>(v); };
  auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  const biaxial::SpecimenOptions& s = o.specimen;
  const biaxial::BiaxialOptions& t = o.test;
  std::map<std::string, Property> d = {
      {"specimen.width", {s.width, "m", "specimen box width before compaction"}},
      {"specimen.height", {s.height, "m", "specimen box height before compaction"}},
      {"specimen.compaction_stress", {s.compaction_stress, "Pa", "isotropic compaction stress"}},
      {"specimen.target_packing", {s.target_packing, "-", "disc-area fraction that sets the count"}},
      {"specimen.dt", {s.dt, "s", "time step of the preparation (0 = dt_safety x critical step)"}},
      {"specimen.dt_safety", {s.dt_safety, "-", "preparation dt / critical step when specimen.dt = 0"}},
      {"specimen.damping_coefficient", {s.damping_coefficient, "-", "local damping of the preparation"}},
      {"specimen.max_steps", {count(s.max_steps), "steps", "compaction step limit"}},
      {"test.strain_rate", {t.strain_rate, "1/s", "axial strain rate of the platens"}},
      {"test.max_axial_strain", {t.max_axial_strain, "-", "end of the loading"}},
      {"test.post_peak_stop_fraction",
       {t.post_peak_stop_fraction, "-", "stop when the deviator falls below this x peak (0 = off)"}},
      {"test.post_peak_min_strain",
       {t.post_peak_min_strain, "-", "axial strain beyond the peak before the post-peak stop"}},
      {"test.output_every", {count(t.output_every), "steps", "steps between two rows of the curve"}},
      {"test.averaging_steps", {count(t.averaging_steps), "steps", "window of the wall-stress means"}},
      {"test.dt", {t.dt, "s", "time step of the test (0 = dt_safety x critical step)"}},
      {"test.dt_safety", {t.dt_safety, "-", "test dt / critical step when test.dt = 0"}},
      {"test.max_dt_ratio", {t.max_dt_ratio, "-", "largest dt / critical time step of the loading"}},
      {"test.max_steps", {count(t.max_steps), "steps", "confinement + loading step limit per test (0 = none)"}},
      {"test.max_confinement_steps", {count(t.max_confinement_steps), "steps", "confinement step limit"}},
      {"test.confinement_tolerance", {t.confinement_tolerance, "-", "every wall within this of sigma_3"}},
      {"test.quasi_static_ratio", {t.quasi_static_ratio, "-", "unbalanced force ratio that ends the confinement"}},
      {"test.servo_tolerance", {t.servo_tolerance, "-", "worst allowed |sigma_3 / target - 1| of a converged test"}},
      {"test.servo_abort_deviation", {t.servo_abort_deviation, "-", "the test stops beyond this servo deviation"}},
      {"test.wall_friction", {t.wall_friction, "-", "friction of platens and lateral walls"}},
      {"test.bond_after_confinement",
       {flag(t.bond_after_confinement), "-", "1: bonds made at sigma_3, 0: at the specimen's stress"}},
      {"test.boundary",
       {t.boundary == biaxial::BiaxialOptions::Boundary::kMembrane ? 1.0 : 0.0, "-",
        "lateral boundary: 0 rigid walls, 1 membrane"}},
      {"test.energy_growth_factor", {t.energy_growth_factor, "-", "kinetic energy growth that counts as unstable"}},
      {"fit.primary_method",
       {o.fit.primary_method == MohrCoulombFitMethod::kTOnS ? 1.0 : 0.0, "-",
        "envelope fit: 0 sigma1_on_sigma3, 1 t_on_s"}},
      {"fit.equal_pressure_tolerance",
       {o.fit.equal_pressure_tolerance, "-", "pressures within this fraction count as equal"}},
      {"fit.reject_negative_cohesion",
       {flag(o.fit.reject_negative_cohesion), "-", "1: a negative cohesion fails the fit"}},
  };
  for (double p : o.confining_pressures)
    d["confining_pressures." + biaxial_pressure_label(p)] = {p, "Pa", "confining pressure sigma_3 of a test"};
  if (t.boundary == biaxial::BiaxialOptions::Boundary::kMembrane) {
    d["test.membrane.radius_factor"] = {t.membrane.radius_factor, "-", "membrane disc radius / largest radius"};
    d["test.membrane.spacing_factor"] = {t.membrane.spacing_factor, "-", "membrane disc spacing / its radius"};
    d["test.membrane.stiffness_factor"] = {t.membrane.stiffness_factor, "-", "chain spring k_c / (p t)"};
    d["test.membrane.clamp_ends"] = {t.membrane.clamp_ends ? 1.0 : 0.0, "-",
                                     "1: end discs clamped to the platens during the loading, 0: free in x"};
    d["test.membrane.anchor_ends"] = {t.membrane.anchor_ends ? 1.0 : 0.0, "-",
                                      "1: each end pair's mean x held by a spring during the loading"};
  }
  return d;
}

LabResult biaxial_lab_result(const BiaxialSuiteResult& suite, std::size_t seed_index) {
  if (seed_index >= suite.seeds.size())
    return invalid(0, "the suite has no seed of index " + std::to_string(seed_index) +
                          (suite.message.empty() ? "" : " (" + suite.message + ")"));
  const SuiteSeed& seed = suite.seeds[seed_index];
  LabResult r;
  r.test = kTestName;
  r.seed = seed.seed;
  const biaxial::Specimen& specimen = seed.specimen;
  r.run["packing"] = {specimen.packing, "-", "disc-area fraction of the compacted specimen"};
  r.run["specimen_steps"] = {static_cast<double>(specimen.steps), "steps", "preparation steps"};
  r.run["specimen_seconds"] = {specimen.build_time_s, "s", "preparation wall-clock time"};
  r.seconds = specimen.build_time_s;
  if (!specimen.ok()) {
    r.status = specimen.status == biaxial::Specimen::kInvalidInput ? LabResult::kInvalidInput
                                                                    : LabResult::kSpecimenFailed;
    r.message = std::string("specimen: ") + biaxial::to_string(specimen.status) +
                (specimen.message.empty() ? "" : ": " + specimen.message);
    return r;
  }

  std::vector<const SuiteTest*> tests;
  for (const SuiteTest& t : suite.tests)
    if (t.seed == seed.seed) tests.push_back(&t);
  if (tests.empty()) {
    r.status = LabResult::kInvalidInput;
    r.message = "the suite ran no test of seed " + std::to_string(seed.seed);
    return r;
  }

  r.curve.columns.assign(std::begin(kPeakColumns), std::end(kPeakColumns));
  double stepping_time = 0.0;
  int failed = 0;
  const SuiteTest* worst = nullptr;
  LabResult::Status worst_status = LabResult::kOk;
  for (const SuiteTest* t : tests) {
    const biaxial::BiaxialResult& x = t->result;
    const biaxial::BiaxialSummary& s = x.summary;
    const std::string p = biaxial_pressure_label(t->confining_pressure);
    const std::string at = " at sigma_3 = " + mpa(t->confining_pressure);
    r.particles = std::max(r.particles, s.particles);
    r.steps += s.confinement_steps + s.loading_steps;
    r.seconds += s.total_time_s;
    stepping_time += s.confinement_time_s + s.loading_time_s;
    if (r.run.count("thickness") == 0 && x.thickness > 0.0)
      r.run["thickness"] = {x.thickness, "m", "stress thickness t"};
    if (s.termination != biaxial::BiaxialSummary::kInvalidInput) {
      r.run["worst_servo_deviation_" + p] = {x.worst_servo_deviation, "-",
                                             "max |sigma_3 / target - 1| of the window means" + at};
      r.run["dt_" + p] = {s.dt_s, "s", "time step" + at};
      r.run["max_dt_ratio_" + p] = {s.max_dt_ratio, "-", "largest dt / critical step of the loading" + at};
      r.run["bonds_created_" + p] = {static_cast<double>(s.bonds_created), "-", "bonds created" + at};
      r.run["confinement_steps_" + p] = {static_cast<double>(s.confinement_steps), "steps",
                                         "confinement steps" + at};
      r.run["loading_steps_" + p] = {static_cast<double>(s.loading_steps), "steps", "loading steps" + at};
    }
    if (!x.rows.empty()) r.tables[p] = rows_table(x);
    const LabResult::Status status = lab_status(s.termination);
    if (status != LabResult::kOk) {
      ++failed;
      if (!worst || lab::severity(status) > lab::severity(worst_status)) {
        worst = t;
        worst_status = status;
      }
      continue;
    }
    r.properties["peak_deviator_" + p] = {x.peak_deviator, "Pa", "peak deviator q_peak (largest window mean)" + at};
    r.properties["residual_deviator_" + p] = {x.residual_deviator, "Pa",
                                              "mean deviator of the last 10 % of the axial strain" + at};
    r.properties["youngs_modulus_" + p] = {x.youngs_modulus, "Pa", "secant Young's modulus at q_peak / 2" + at};
    r.properties["poisson_ratio_" + p] = {x.poisson_ratio, "-", "-eps_lateral / eps_axial at q_peak / 2" + at};
    r.curve.rows.push_back({t->confining_pressure, x.peak_deviator, x.axial_strain_at_peak, x.peak_sigma1});
  }
  if (stepping_time > 0.0)
    r.particle_steps_per_second = static_cast<double>(r.particles) * static_cast<double>(r.steps) / stepping_time;

  const MohrCoulombEnvelope& peak = seed.envelopes.peak;
  const MohrCoulombEnvelope& residual = seed.envelopes.residual;
  r.run["envelope_points"] = {static_cast<double>(peak.points), "-", "failure states of the peak envelope"};
  if (peak.ok()) {
    r.properties["cohesion"] = {peak.cohesion, "Pa", "cohesion of the peak Mohr-Coulomb envelope"};
    r.properties["friction_angle_deg"] = {peak.friction_angle_deg, "deg",
                                          "friction angle of the peak Mohr-Coulomb envelope"};
    r.properties["envelope_r_squared"] = {peak.r_squared, "-", "R^2 of the peak envelope's regression"};
  }
  if (residual.ok()) {
    r.properties["residual_cohesion"] = {residual.cohesion, "Pa", "cohesion of the residual envelope"};
    r.properties["residual_friction_angle_deg"] = {residual.friction_angle_deg, "deg",
                                                   "friction angle of the residual envelope"};
    r.properties["residual_envelope_r_squared"] = {residual.r_squared, "-",
                                                   "R^2 of the residual envelope's regression"};
  }
  if (std::isfinite(seed.mean_youngs_modulus))
    r.properties["youngs_modulus"] = {seed.mean_youngs_modulus, "Pa", "mean secant modulus over the pressures"};
  if (std::isfinite(seed.mean_poisson_ratio))
    r.properties["poisson_ratio"] = {seed.mean_poisson_ratio, "-", "mean Poisson's ratio over the pressures"};

  if (worst) {
    const biaxial::BiaxialSummary& s = worst->result.summary;
    r.status = worst_status;
    r.message = std::to_string(failed) + " of " + std::to_string(tests.size()) +
                " pressures did not finish; worst: sigma_3 = " + mpa(worst->confining_pressure) + ": " +
                biaxial::to_string(s.termination) + ": " + s.message;
    return r;
  }
  if (!peak.ok()) {
    r.status = LabResult::kNotFinished;
    r.message = "every pressure converged, but the peak envelope could not be fitted: " + peak.message;
    return r;
  }
  for (const auto& [name, prop] : r.properties)
    if (!std::isfinite(prop.value)) {
      r.status = LabResult::kNotFinished;
      r.message = "every pressure converged, but " + name + " could not be measured";
      return r;
    }
  r.status = LabResult::kOk;
  std::string notes;
  if (!peak.warning.empty()) notes = "peak envelope: " + peak.warning;
  if (!residual.ok())
    notes += (notes.empty() ? "" : "; ") + std::string("residual envelope not fitted: ") + residual.message;
  r.message = notes;
  return r;
}

LabResult run_biaxial_lab_test(const biaxial::DemMaterial& material, const BiaxialSuiteOptions& options,
                               uint64_t seed, int threads) {
  const auto start = scene::WallClock::now();
  std::string why;
  if (!biaxial_lab_options_valid(options, &why)) return invalid(seed, "options: " + why);
  if (threads < 0) return invalid(seed, "threads must be >= 0 (0 = the OpenMP default)");
  if (!material.IsValid(&why)) return invalid(seed, "material: " + why);
  try {
    BiaxialSuiteOptions o = options;
    o.seeds = {seed};
    o.jobs = 1;
    o.specimen.threads = threads;
    o.test.threads = threads;
    const BiaxialSuiteResult suite = run_biaxial_suite(material, o);
    LabResult r = suite.status == BiaxialSuiteResult::kInvalidInput && suite.seeds.empty()
                      ? invalid(seed, suite.message)
                      : biaxial_lab_result(suite, 0);
    r.seed = seed;
    r.seconds = scene::seconds_since(start);
    return r;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    LabResult r = invalid(seed, std::string("the test could not be set up: ") + e.what());
    r.seconds = scene::seconds_since(start);
    return r;
  }
}

lab::LabTestFunction biaxial_lab_test(const BiaxialSuiteOptions& options) {
  return [options](const biaxial::DemMaterial& material, uint64_t seed, int threads) {
    return run_biaxial_lab_test(material, options, seed, threads);
  };
}

}  // namespace demcal::calibration
