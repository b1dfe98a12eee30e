// The hard cases of the biaxial test (issue 3): very low (0.1 MPa) and very high (200 MPa)
// confinement, bonds of zero, vanishing and practically infinite strength, particle friction
// 0, a 1:4 radius ratio, and settings that cannot succeed (too few steps, too large a time
// step, an absurd strain rate or confinement, tolerances no run meets, a loading shorter than
// one averaging window). Each run must end, either converged with a physically sensible curve
// or with a documented termination and a message; none may hang, throw or produce a
// non-finite number (check_sane below).
//
// Fast tier: a 1.2 km x 2.4 km specimen (150 discs of the paper's 60/80 m mix; 221 discs of
// a 20/80 m mix), built once, loaded at 1e-4 /s (5 x the prototype's rate) to 10 % axial
// strain (20,000 steps at dt = 0.05 s); about 0.2 s per test. [slow]: 0.1 and 200 MPa on a
// 2 km x 4 km specimen (418 discs) at the prototype's 2e-5 /s to 20 % (about 10 s on one
// thread).
//
// What the library does, as these tests pin it down:
//   - a zero bond strength is allowed and means unbonded: every bond breaks at its first step
//     (T = 0: in tension, the check that comes first); a vanishing strength (1 Pa) does the
//     same in shear in the first steps of the confinement (the preparation has friction 0,
//     so the contacts start without shear force and the first shear increment exceeds C A),
//     before the loading starts. A negative, infinite or NaN strength is invalid input
//     (BondParameters::IsValid): kInvalidInput naming the field, nothing runs;
//   - 1e30 Pa is a valid strength that is never reached: no bond breaks;
//   - at 0.1 MPa the small specimen cannot hold the servo within 1 %: one bond failure
//     releases up to T A = 1.1e11 N, five times the whole lateral wall force sigma_3 H t
//     (2.2e10 N). The fast run ends kServoFailed with a complete curve (worst window 2.1 %);
//     at 2e-5 /s the same specimen is stopped at the 10 % abort limit. The 2 km x 4 km
//     specimen converges ([slow]);
//   - at 200 MPa the contacts stiffen during the loading until dt = 0.05 s exceeds
//     max_dt_ratio x the critical step: without reruns (dt_retries = 0) the test stops
//     (kUnstable, "time step too large"); by default it is rerun at 0.7 x dt and converges
//     ([slow]);
//   - at 200 MPa the Hertz overlaps are large: the confinement shortens the box by 12.5 %,
//     as a Hertz chain predicts (mean overlap about 0.26 radius; the disc area exceeds the
//     box area). The run converges and does not flag it: the summary has no overlap field;
//   - the 1:4 mix is unstable at the paper's dt = 0.05 s (the 20 m discs need dt < 0.02 s),
//     and both the specimen builder and the test say so and name the time step; with dt
//     derived from the critical step (dt = 0, dt_safety) both succeed.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "experiments/biaxial/biaxial_test.h"
#include "biaxial_support.h"
#include "experiments/material/material_file.h"
#include "solver/hertz_mindlin.h"

using demcal::biaxial::BiaxialOptions;
using demcal::biaxial::BiaxialResult;
using demcal::biaxial::BiaxialRow;
using demcal::biaxial::BiaxialSummary;
using demcal::biaxial::build_specimen;
using demcal::biaxial::DemMaterial;
using demcal::biaxial::run_biaxial_test;
using demcal::biaxial::Specimen;
using demcal::biaxial::SpecimenOptions;

using demcal::testing::paper_material;

namespace {

// The paper's material with bonds that break at the first shear increment (see the file
// comment; a zero strength does the same at the first step, in tension).
DemMaterial unbonded(DemMaterial m) {
  m.name += "-unbonded";
  m.bond.tensile_strength = 1.0;
  m.bond.shear_strength = 1.0;
  return m;
}

DemMaterial wide_mix_material() {
  DemMaterial m = paper_material();
  m.name = "li2022-wide-mix";
  m.sizes = {{20.0, 0.5}, {80.0, 0.5}};
  return m;
}

SpecimenOptions reduced_specimen_options() {
  SpecimenOptions o;
  o.width = 1200.0;
  o.height = 2400.0;
  o.seed = 1;
  o.threads = 1;
  return o;
}

const Specimen& paper_specimen() {
  static const Specimen s = build_specimen(paper_material(), reduced_specimen_options());
  return s;
}

// The 1:4 mix with dt from the critical time step (the paper's dt is unstable for it).
const Specimen& wide_mix_specimen() {
  static const Specimen s = [] {
    SpecimenOptions o = reduced_specimen_options();
    o.dt = 0.0;
    o.dt_safety = 0.2;
    return build_specimen(wide_mix_material(), o);
  }();
  return s;
}

BiaxialOptions fast_options(double confining_pressure) {
  BiaxialOptions o;
  o.confining_pressure = confining_pressure;
  o.strain_rate = 1e-4;
  o.max_axial_strain = 0.1;
  o.threads = 1;
  return o;
}

// Results several test cases compare with (each computed once, on first use).
const BiaxialResult& bonded_at_10mpa() {
  static const BiaxialResult r = run_biaxial_test(paper_material(), paper_specimen(), fast_options(10e6));
  return r;
}
const BiaxialResult& unbonded_at_10mpa() {
  static const BiaxialResult r =
      run_biaxial_test(unbonded(paper_material()), paper_specimen(), fast_options(10e6));
  return r;
}
const BiaxialResult& bonded_at_200mpa() {
  static const BiaxialResult r = run_biaxial_test(paper_material(), paper_specimen(), fast_options(200e6));
  return r;
}

bool finite(double v) { return std::isfinite(v); }

bool row_finite(const BiaxialRow& w) {
  return finite(w.time) && finite(w.axial_strain) && finite(w.lateral_strain) &&
         finite(w.volumetric_strain) && finite(w.sigma1) && finite(w.sigma3) && finite(w.deviator) &&
         finite(w.width) && finite(w.height) && finite(w.inertial_number) &&
         finite(w.kinetic_energy_ratio) && finite(w.unbalanced_force_ratio);
}

// The checks every run shares: it ended with a message, every row and every number the
// result defines is finite, the bond counters add up, a step limit was respected, and a
// converged run reached the end with the servo within its tolerance and a positive peak.
void check_sane(const BiaxialResult& r, const BiaxialOptions& o) {
  INFO(r.summary.BriefReport());
  const BiaxialSummary& s = r.summary;
  CHECK_FALSE(s.message.empty());
  for (double v : {s.dt_s, s.dt_critical_s, s.thickness_m, s.setup_time_s, s.confinement_time_s,
                   s.loading_time_s, s.total_time_s, s.particle_steps_per_second})
    CHECK(finite(v));
  CHECK(s.bonds_broken_tension >= 0);
  CHECK(s.bonds_broken_shear >= 0);
  CHECK(s.bonds_broken_tension + s.bonds_broken_shear <= s.bonds_created);
  if (o.max_steps > 0) CHECK(s.confinement_steps + s.loading_steps <= o.max_steps);
  CHECK(s.confinement_steps <= o.max_confinement_steps);
  for (double v : {r.peak_deviator, r.axial_strain_at_peak, r.peak_sigma1, r.peak_sigma3,
                   r.worst_servo_deviation, r.axial_strain_at_worst_servo,
                   r.worst_servo_deviation_instantaneous, r.final_axial_strain, r.thickness})
    CHECK(finite(v));
  int bad_rows = 0;
  for (const BiaxialRow& w : r.rows)
    if (!row_finite(w) || w.bonds_intact < 0 ||
        w.bonds_intact + w.bonds_broken_tension + w.bonds_broken_shear != s.bonds_created)
      ++bad_rows;
  CHECK(bad_rows == 0);
  // Documented NaNs: E and nu when the deviator never reached half its peak; a converged
  // run must have them.
  CHECK(finite(r.residual_deviator));
  if (s.termination == BiaxialSummary::kConverged) {
    CHECK(r.worst_servo_deviation <= o.servo_tolerance);
    CHECK(r.final_axial_strain >= o.max_axial_strain);
    CHECK(r.peak_deviator > 0.0);
    CHECK(r.peak_sigma1 - r.peak_sigma3 == Approx(r.peak_deviator));
    CHECK(finite(r.youngs_modulus));
    CHECK(r.youngs_modulus > 0.0);
    CHECK(finite(r.poisson_ratio));
  }
}

// Converged, or stopped in one of the documented non-converged states with a message.
bool converged_or_documented(const BiaxialResult& r) {
  const auto t = r.summary.termination;
  return t == BiaxialSummary::kConverged ||
         ((t == BiaxialSummary::kServoFailed || t == BiaxialSummary::kUnstable ||
           t == BiaxialSummary::kMaxSteps) &&
          !r.summary.message.empty());
}

bool contains(const std::string& text, const char* part) { return text.find(part) != std::string::npos; }

// Friction angle [deg] of a cohesionless material from its peak: sin(phi) = q / (q + 2 sigma_3).
double friction_angle_deg(double q, double sigma3) {
  return std::asin(q / (q + 2.0 * sigma3)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("hard cases: the reduced specimens build", "[biaxial][hard]") {
  INFO(paper_specimen().BriefReport());
  REQUIRE(paper_specimen().ok());
  CHECK(paper_specimen().size() > 100);
  CHECK(paper_specimen().size() < 250);
  INFO(wide_mix_specimen().BriefReport());
  REQUIRE(wide_mix_specimen().ok());
  CHECK(wide_mix_specimen().size() > paper_specimen().size());  // more, smaller discs
}

TEST_CASE("hard cases: bonded reference at 10 MPa", "[biaxial][hard]") {
  const BiaxialResult& r = bonded_at_10mpa();
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, fast_options(10e6));
  CHECK(r.peak_deviator > 10e6);
  CHECK(r.peak_deviator < 200e6);
  CHECK(r.summary.bonds_broken_tension + r.summary.bonds_broken_shear > 0);
}

TEST_CASE("hard cases: very low confinement (0.1 MPa) ends converged or with the servo failure "
          "documented",
          "[biaxial][hard]") {
  const BiaxialOptions o = fast_options(0.1e6);
  const BiaxialResult r = run_biaxial_test(paper_material(), paper_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(converged_or_documented(r));
  check_sane(r, o);
  if (r.summary.termination == BiaxialSummary::kServoFailed) {
    // Either the curve is complete and the message names the worst deviation, or the run was
    // stopped beyond the abort limit; never the confinement (it settles at 0.1 MPa).
    CHECK(r.summary.loading_steps > 0);
    CHECK((contains(r.summary.message, "but sigma_3 deviated") || contains(r.summary.message, "was stopped")));
    if (r.final_axial_strain >= o.max_axial_strain) CHECK(r.worst_servo_deviation <= o.servo_abort_deviation);
  }
  // Cohesion carries the specimen: the peak is hundreds of times sigma_3, yet below the peak
  // at 10 MPa (pressure-sensitive strength).
  CHECK(r.peak_deviator > 50.0 * o.confining_pressure);
  CHECK(r.peak_deviator < bonded_at_10mpa().peak_deviator);
  CHECK(r.axial_strain_at_peak > 0.005);
}

TEST_CASE("hard cases: very high confinement (200 MPa) converges; the box shrinks as Hertz "
          "contacts predict",
          "[biaxial][hard]") {
  const BiaxialOptions o = fast_options(200e6);
  const BiaxialResult& r = bonded_at_200mpa();
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, o);
  CHECK(r.peak_deviator > bonded_at_10mpa().peak_deviator);
  // The test runs at dt = 0.05 s; the World's critical estimate stays of that order.
  CHECK(r.summary.dt_critical_s > 0.5 * r.summary.dt_s);

  // Overlaps. A chain of discs of radius r loaded by F = sigma t 2 r per contact (square
  // packing) overlaps by U = (F / (C_n sqrt(R~)))^(2/3) per contact, R~ = r (solver/
  // hertz_mindlin.h), so confining from the compaction stress to sigma_3 shortens it by
  // (U(sigma_3) - U(sigma_c)) / 2 r. The box must shrink by about that (elastic contact
  // compression, not a collapse of the packing), and the mean overlap it implies must stay
  // below half a radius.
  const Specimen& s = paper_specimen();
  const DemMaterial m = paper_material();
  const double r_mean = 70.0, t = r.thickness;
  const double c_n = demcal::hertz::normal_constant(m.shear_modulus, m.poisson_ratio);
  auto overlap = [&](double sigma) {
    return std::pow(sigma * t * 2.0 * r_mean / (c_n * std::sqrt(r_mean)), 2.0 / 3.0);
  };
  const double predicted = (overlap(o.confining_pressure) - overlap(s.compaction_stress)) / (2.0 * r_mean);
  const double measured = 1.0 - std::sqrt(r.start_box.area() / s.box.area());
  const double mean_overlap_ratio = (measured * 2.0 * r_mean + overlap(s.compaction_stress)) / r_mean;
  INFO("box contraction " << measured << ", Hertz chain " << predicted << ", mean overlap / r "
                          << mean_overlap_ratio);
  CHECK(measured > 0.6 * predicted);
  CHECK(measured < 1.5 * predicted);
  CHECK(mean_overlap_ratio < 0.5);
}

TEST_CASE("hard cases: zero bond strength: every bond breaks at its first step, the test runs "
          "unbonded",
          "[biaxial][hard]") {
  DemMaterial m = paper_material();
  m.bond.tensile_strength = 0.0;
  m.bond.shear_strength = 0.0;
  const BiaxialResult r = run_biaxial_test(m, paper_specimen(), fast_options(10e6));
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, fast_options(10e6));
  REQUIRE(r.summary.bonds_created > 100);
  REQUIRE_FALSE(r.rows.empty());
  CHECK(r.rows.front().bonds_intact == 0);
  // T = 0: tension >= T A holds at once for every bond (the tension check comes first).
  CHECK(r.summary.bonds_broken_tension == r.summary.bonds_created);
  CHECK(r.peak_deviator < 0.7 * bonded_at_10mpa().peak_deviator);
  // The same frictional assembly as the vanishing-strength case below, within the noise of
  // which step each bond let go.
  CHECK(r.peak_deviator == Approx(unbonded_at_10mpa().peak_deviator).epsilon(0.15));
}

TEST_CASE("hard cases: negative and infinite bond strengths are invalid input, nothing runs",
          "[biaxial][hard]") {
  const BiaxialOptions o = fast_options(10e6);
  struct Case {
    double tensile, shear;
    const char* field;
  };
  for (const Case& c : {Case{-1.0, 2e7, "tensile_strength"}, Case{1e7, -1.0, "shear_strength"},
                        Case{INFINITY, 2e7, "tensile_strength"}, Case{1e7, INFINITY, "shear_strength"},
                        Case{NAN, 2e7, "tensile_strength"}}) {
    DemMaterial m = paper_material();
    m.bond.tensile_strength = c.tensile;
    m.bond.shear_strength = c.shear;
    BiaxialResult r;
    REQUIRE_NOTHROW(r = run_biaxial_test(m, paper_specimen(), o));
    INFO(r.summary.BriefReport());
    CHECK(r.summary.termination == BiaxialSummary::kInvalidInput);
    CHECK(contains(r.summary.message, c.field));
    CHECK(r.rows.empty());
    CHECK(r.summary.confinement_steps + r.summary.loading_steps == 0);
    CHECK(r.summary.bonds_created == 0);
    CHECK_FALSE(r.summary.BriefReport().empty());
    // The specimen builder rejects the same material the same way.
    const Specimen s = build_specimen(m, reduced_specimen_options());
    CHECK(s.status == Specimen::kInvalidInput);
    CHECK(contains(s.message, c.field));
  }
}

TEST_CASE("hard cases: vanishing bond strength: all bonds fail before the loading, weaker than "
          "bonded",
          "[biaxial][hard]") {
  const BiaxialResult& r = unbonded_at_10mpa();
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, fast_options(10e6));
  REQUIRE(r.summary.bonds_created > 100);
  REQUIRE_FALSE(r.rows.empty());
  CHECK(r.rows.front().bonds_intact == 0);  // all gone in the confinement
  CHECK(r.summary.bonds_broken_shear == r.summary.bonds_created);  // under compression: shear only
  CHECK(r.summary.bonds_broken_tension == 0);
  CHECK(r.peak_deviator < 0.7 * bonded_at_10mpa().peak_deviator);
  // Cohesionless with mu = 0.3: Morgan (2015) reports about 20 deg; a small specimen a few
  // degrees more.
  const double phi = friction_angle_deg(r.peak_deviator, 10e6);
  INFO("friction angle " << phi << " deg");
  CHECK(phi > 12.0);
  CHECK(phi < 35.0);
}

TEST_CASE("hard cases: practically infinite bond strength (1e30 Pa): no bond breaks, no "
          "softening",
          "[biaxial][hard]") {
  DemMaterial m = paper_material();
  m.bond.tensile_strength = 1e30;
  m.bond.shear_strength = 1e30;
  const BiaxialOptions o = fast_options(10e6);
  const BiaxialResult r = run_biaxial_test(m, paper_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, o);
  CHECK(r.summary.bonds_created > 100);
  CHECK(r.summary.bonds_broken_tension == 0);
  CHECK(r.summary.bonds_broken_shear == 0);
  int rows_with_breaks = 0;
  for (const BiaxialRow& w : r.rows)
    if (w.bonds_intact != r.summary.bonds_created) ++rows_with_breaks;
  CHECK(rows_with_breaks == 0);
  // Nothing fails, so the deviator still rises at the end and exceeds the breakable peak.
  CHECK(r.axial_strain_at_peak > 0.9 * r.final_axial_strain);
  CHECK(r.peak_deviator > bonded_at_10mpa().peak_deviator);
  CHECK(r.residual_deviator > bonded_at_10mpa().residual_deviator);
}

TEST_CASE("hard cases: particle friction 0, unbonded: a small friction angle", "[biaxial][hard]") {
  DemMaterial m = unbonded(paper_material());
  m.friction = 0.0;
  const BiaxialOptions o = fast_options(10e6);
  const BiaxialResult r = run_biaxial_test(m, paper_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, o);
  // Only the geometry of the packing resists (Morgan 2015: about 6 deg for mu = 0).
  const double phi = friction_angle_deg(r.peak_deviator, o.confining_pressure);
  INFO("friction angle " << phi << " deg");
  CHECK(r.peak_deviator < 0.6 * o.confining_pressure);  // phi < 14 deg
  CHECK(r.peak_deviator < 0.5 * unbonded_at_10mpa().peak_deviator);
  CHECK(phi > 1.0);
}

TEST_CASE("hard cases: radius ratio 1:4 (20 m and 80 m)", "[biaxial][hard]") {
  // At the paper's dt = 0.05 s both the preparation and the test report the instability and
  // name the time step.
  const Specimen at_paper_dt = build_specimen(wide_mix_material(), reduced_specimen_options());
  CHECK(at_paper_dt.status == Specimen::kUnstable);
  CHECK(contains(at_paper_dt.message, "time step"));
  const BiaxialResult not_usable = run_biaxial_test(wide_mix_material(), at_paper_dt, fast_options(10e6));
  CHECK(not_usable.summary.termination == BiaxialSummary::kInvalidInput);
  CHECK(contains(not_usable.summary.message, "unstable"));

  const Specimen& s = wide_mix_specimen();
  REQUIRE(s.ok());
  BiaxialOptions o = fast_options(10e6);
  const BiaxialResult unstable = run_biaxial_test(wide_mix_material(), s, o);
  CHECK(unstable.summary.termination == BiaxialSummary::kUnstable);
  CHECK(contains(unstable.summary.message, "time step"));
  check_sane(unstable, o);

  // dt from the critical time step: the test converges, with dt below the critical estimate.
  o.dt = 0.0;
  o.dt_safety = 0.5;
  o.max_axial_strain = 0.05;
  const BiaxialResult r = run_biaxial_test(wide_mix_material(), s, o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  check_sane(r, o);
  CHECK(r.summary.dt_s < r.summary.dt_critical_s);
  CHECK(r.summary.dt_s < 0.05);
  CHECK(r.peak_deviator > 10e6);
  CHECK(r.peak_deviator < 200e6);
}

TEST_CASE("hard cases: settings that cannot succeed end with a summary", "[biaxial][hard]") {
  BiaxialOptions o = fast_options(10e6);
  BiaxialResult r;

  SECTION("a step limit inside the confinement") {
    o.max_steps = 50;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kMaxSteps);
    CHECK(contains(r.summary.message, "during the confinement"));
    CHECK(r.summary.confinement_steps == 50);
    CHECK(r.rows.empty());
  }
  SECTION("a time step 100 times too large") {
    o.dt = 5.0;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kUnstable);
    CHECK(contains(r.summary.message, "confinement"));
    CHECK(contains(r.summary.message, "time step"));
  }
  SECTION("a strain rate of 0.5 /s (platens move a fifth of a radius per step)") {
    o.strain_rate = 0.5;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kUnstable);
    CHECK(contains(r.summary.message, "loading"));
  }
  SECTION("a servo tolerance no servo meets: complete curve, reported as servo failure") {
    o.servo_tolerance = 1e-7;
    o.servo_abort_deviation = 0.1;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kServoFailed);
    CHECK(contains(r.summary.message, "but sigma_3 deviated"));
    CHECK(r.final_axial_strain >= o.max_axial_strain);
    CHECK(r.peak_deviator == bonded_at_10mpa().peak_deviator);  // the same run, judged stricter
  }
  SECTION("a confinement that cannot become quasi-static") {
    o.quasi_static_ratio = 1e-12;
    o.max_confinement_steps = 3000;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kServoFailed);
    CHECK(contains(r.summary.message, "did not settle"));
    CHECK(r.summary.confinement_steps == 3000);
    CHECK(r.summary.loading_steps == 0);
  }
  SECTION("a confinement of 100 GPa (35 x the shear modulus)") {
    o.confining_pressure = 1e11;
    o.max_confinement_steps = 5000;
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK((r.summary.termination == BiaxialSummary::kUnstable ||
           r.summary.termination == BiaxialSummary::kServoFailed));
    CHECK(r.summary.loading_steps == 0);
  }
  SECTION("a loading shorter than one averaging window still has a peak and a servo check") {
    o.max_axial_strain = 1e-4;  // 20 steps, averaging_steps = 100
    r = run_biaxial_test(paper_material(), paper_specimen(), o);
    CHECK(r.summary.termination == BiaxialSummary::kConverged);
    CHECK(r.summary.loading_steps < o.averaging_steps);
    CHECK(r.peak_deviator > 0.0);
    CHECK(r.peak_deviator < 0.05 * bonded_at_10mpa().peak_deviator);
    CHECK(r.worst_servo_deviation > 0.0);
    CHECK(r.youngs_modulus > 1e8);
  }
  INFO(r.summary.BriefReport());
  CHECK(converged_or_documented(r));
  check_sane(r, o);
  CHECK_FALSE(r.summary.BriefReport().empty());
}

TEST_CASE("hard cases: 0.1 and 200 MPa on a 2 km x 4 km specimen at the prototype's rate",
          "[biaxial][hard][slow]") {
  const DemMaterial m = paper_material();
  SpecimenOptions so = reduced_specimen_options();
  so.width = 2000.0;
  so.height = 4000.0;
  const Specimen s = build_specimen(m, so);
  INFO(s.BriefReport());
  REQUIRE(s.ok());
  BiaxialOptions o = fast_options(0.1e6);
  o.strain_rate = 2e-5;
  o.max_axial_strain = 0.2;
  const BiaxialResult low = run_biaxial_test(m, s, o);
  INFO(low.summary.BriefReport());
  REQUIRE(low.summary.termination == BiaxialSummary::kConverged);
  check_sane(low, o);
  o.confining_pressure = 200e6;
  // At the paper's dt = 0.05 s the contacts at 200 MPa stiffen past max_dt_ratio during the
  // loading (peaks 4 % off against dt = 0.025 s on the default specimen): without reruns the
  // test must stop and say so; by default it is rerun from the start at 0.7 x dt and
  // converges, and the summary says so.
  BiaxialOptions no_rerun = o;
  no_rerun.dt_retries = 0;
  const BiaxialResult too_coarse = run_biaxial_test(m, s, no_rerun);
  INFO(too_coarse.summary.BriefReport());
  CHECK(too_coarse.summary.termination == BiaxialSummary::kUnstable);
  CHECK(too_coarse.summary.dt_guard);
  CHECK(too_coarse.summary.dt_reruns == 0);
  CHECK(contains(too_coarse.summary.message, "time step too large"));
  CHECK(too_coarse.summary.max_dt_ratio > o.max_dt_ratio);
  check_sane(too_coarse, o);
  const BiaxialResult high = run_biaxial_test(m, s, o);
  INFO(high.summary.BriefReport());
  REQUIRE(high.summary.termination == BiaxialSummary::kConverged);
  CHECK(high.summary.dt_reruns >= 1);
  CHECK(high.summary.dt_requested_s == 0.05);
  CHECK(high.summary.dt_s == Approx(0.05 * std::pow(0.7, high.summary.dt_reruns)));
  CHECK(contains(high.summary.message, "rerun"));
  CHECK(contains(high.summary.message, "time step too large"));
  CHECK(high.summary.max_dt_ratio <= o.max_dt_ratio);
  CHECK(high.summary.total_time_s > too_coarse.summary.total_time_s);  // includes the stopped run
  check_sane(high, o);
  // Brittle at 0.1 MPa (a peak, then softening), ductile at 200 MPa (a later, higher peak).
  CHECK(low.peak_deviator > 10e6);
  CHECK(low.residual_deviator < 0.8 * low.peak_deviator);
  CHECK(high.peak_deviator > 3.0 * low.peak_deviator);
  CHECK(high.axial_strain_at_peak > 2.0 * low.axial_strain_at_peak);
  WARN("hard cases at 2e-5 /s, " << s.size() << " particles: 0.1 MPa peak " << low.peak_deviator * 1e-6
                                 << " MPa at " << low.axial_strain_at_peak << " (" << low.summary.total_time_s
                                 << " s); 200 MPa peak " << high.peak_deviator * 1e-6 << " MPa at "
                                 << high.axial_strain_at_peak << " (" << high.summary.total_time_s << " s)");
}
