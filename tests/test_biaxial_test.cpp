// The biaxial test protocol: a small specimen runs to the end with the servo within 1 %, sane
// peak, moduli and counters, a deterministic curve, a CSV with units; the post-peak stop and
// the step limit end the run as documented; bad input is reported, never thrown. [slow]: the
// default 4 km x 8 km specimen of the paper's material at 10 MPa.
#include <cmath>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "experiments/biaxial/biaxial_test.h"
#include "biaxial_support.h"
#include "experiments/material/material_file.h"
#include "solver/mass_model.h"

using demcal::biaxial::BiaxialOptions;
using demcal::biaxial::BiaxialResult;
using demcal::biaxial::BiaxialSummary;
using demcal::biaxial::build_specimen;
using demcal::biaxial::DemMaterial;
using demcal::biaxial::run_biaxial_test;
using demcal::biaxial::Specimen;
using demcal::biaxial::SpecimenOptions;

using demcal::testing::paper_material;

namespace {

// 1 km x 2 km, 104 particles, built once.
const Specimen& small_specimen() {
  static const Specimen s = [] {
    SpecimenOptions o;
    o.width = 1000.0;
    o.height = 2000.0;
    o.seed = 1;
    o.threads = 1;
    return build_specimen(paper_material(), o);
  }();
  return s;
}

BiaxialOptions quick_options() {
  BiaxialOptions o;
  o.confining_pressure = 10e6;
  o.max_axial_strain = 0.1;
  o.threads = 1;
  return o;
}

bool is_finite_number(double v) { return std::isfinite(v); }

}  // namespace

TEST_CASE("a small biaxial test converges with the servo within 1 %", "[biaxial]") {
  const Specimen& s = small_specimen();
  REQUIRE(s.ok());
  const BiaxialResult r = run_biaxial_test(paper_material(), s, quick_options());
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  CHECK(r.ok());
  CHECK(r.summary.message.find("reached axial strain") != std::string::npos);
  CHECK(r.final_axial_strain >= 0.1);
  CHECK(r.final_axial_strain < 0.1 + 1e-5);
  CHECK(r.thickness == 90.0);
  CHECK(r.confining_pressure == 10e6);
  // Sanity bounds independent of sigma_3: bonded rock, stronger than the bonds' tension
  // alone and weaker than ten times the shear strength.
  CHECK(r.peak_deviator > 10e6);
  CHECK(r.peak_deviator < 200e6);
  CHECK(r.axial_strain_at_peak > 0.005);
  CHECK(r.axial_strain_at_peak < 0.1);
  CHECK(r.peak_sigma1 - r.peak_sigma3 == Approx(r.peak_deviator));
  CHECK(r.worst_servo_deviation < 0.01);
  CHECK(is_finite_number(r.residual_deviator));
  CHECK(r.residual_deviator < r.peak_deviator);
  CHECK(is_finite_number(r.youngs_modulus));
  CHECK(r.youngs_modulus > 1e8);
  CHECK(r.youngs_modulus < 1e11);
  CHECK(is_finite_number(r.poisson_ratio));
  CHECK(r.poisson_ratio > 0.0);
  CHECK(r.poisson_ratio < 1.5);
  CHECK(r.summary.bonds_created > 100);
  CHECK(r.summary.bonds_broken_tension + r.summary.bonds_broken_shear > 0);
  CHECK(r.summary.confinement_steps > 0);
  CHECK(r.summary.loading_steps == Approx(0.1 / (2e-5 * 0.05)).epsilon(0.01));
  CHECK(r.summary.particle_steps_per_second > 0.0);
  CHECK(r.summary.dt_s == 0.05);
  CHECK(r.summary.dt_critical_s > 0.0);

  REQUIRE(r.rows.size() > 100);
  CHECK(r.rows.front().axial_strain == 0.0);
  CHECK(std::abs(r.rows.front().deviator) < 0.01 * 10e6);
  for (std::size_t k = 1; k < r.rows.size(); ++k) {
    const auto& row = r.rows[k];
    CHECK(row.axial_strain > r.rows[k - 1].axial_strain);
    CHECK(row.sigma3 == Approx(10e6).epsilon(0.01));
    CHECK(row.deviator == Approx(row.sigma1 - row.sigma3));
    CHECK(row.bonds_intact + row.bonds_broken_tension + row.bonds_broken_shear == r.summary.bonds_created);
    CHECK(is_finite_number(row.inertial_number));
    CHECK(row.inertial_number < 1e-3);  // quasi-static loading
    CHECK(is_finite_number(row.kinetic_energy_ratio));
    CHECK(is_finite_number(row.volumetric_strain));
  }

  std::ostringstream csv;
  write_biaxial_csv(r, csv);
  const std::string text = csv.str();
  CHECK(text.find("# thickness[m] = 90\n") != std::string::npos);
  CHECK(text.find("# material = li2022\n") != std::string::npos);
  CHECK(text.find("step[-],time[s],axial_strain[-],lateral_strain[-],volumetric_strain[-],sigma1[Pa],"
                  "sigma3[Pa],deviator[Pa],width[m],height[m],bonds_intact[-],bonds_broken_tension[-],"
                  "bonds_broken_shear[-],inertial_number[-],kinetic_energy_ratio[-],"
                  "unbalanced_force_ratio[-]\n") != std::string::npos);
}

TEST_CASE("the biaxial test is deterministic across runs and thread counts", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.max_axial_strain = 0.02;
  const BiaxialResult a = run_biaxial_test(paper_material(), small_specimen(), o);
  o.threads = 2;
  const BiaxialResult b = run_biaxial_test(paper_material(), small_specimen(), o);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    CHECK(a.rows[k].sigma1 == b.rows[k].sigma1);
    CHECK(a.rows[k].sigma3 == b.rows[k].sigma3);
    CHECK(a.rows[k].axial_strain == b.rows[k].axial_strain);
  }
  CHECK(a.peak_deviator == b.peak_deviator);
}

TEST_CASE("the post-peak stop and the step limit end a biaxial test as documented", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.max_axial_strain = 0.2;
  o.post_peak_stop_fraction = 0.8;
  const BiaxialResult r = run_biaxial_test(paper_material(), small_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  CHECK(r.summary.message.find("post-peak stop") != std::string::npos);
  CHECK(r.final_axial_strain < 0.2);
  CHECK(r.final_axial_strain > r.axial_strain_at_peak);

  o = quick_options();
  o.max_steps = 2000;
  const BiaxialResult m = run_biaxial_test(paper_material(), small_specimen(), o);
  CHECK(m.summary.termination == BiaxialSummary::kMaxSteps);
  CHECK(m.summary.confinement_steps + m.summary.loading_steps == 2000);
  CHECK_FALSE(m.rows.empty());
}

TEST_CASE("bonding at the confining pressure and wall friction are options of the test", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.max_axial_strain = 0.02;
  const BiaxialResult plain = run_biaxial_test(paper_material(), small_specimen(), o);
  o.bond_after_confinement = true;
  o.wall_friction = 0.3;
  const BiaxialResult r = run_biaxial_test(paper_material(), small_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.ok());
  REQUIRE(plain.ok());
  CHECK(r.summary.bonds_created > 100);
  CHECK(r.summary.bonds_created != plain.summary.bonds_created);  // more contacts at 10 MPa
  CHECK(r.worst_servo_deviation < 0.01);
}

// With gravity the bottom platen carries the top platen's load plus the specimen's weight:
// sigma_bottom - sigma_top = sum m_i g / (W t) in the quasi-static loading (the lateral walls
// are frictionless). g = 0.5 m/s^2 gives the paper's 1 km x 2 km specimen a weight stress of
// about 2.3 MPa at sigma_3 = 10 MPa.
TEST_CASE("with gravity the platens differ by the specimen's weight", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.max_axial_strain = 0.01;
  o.gravity = 0.5;
  const DemMaterial m = paper_material();
  const BiaxialResult r = run_biaxial_test(m, small_specimen(), o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.ok());
  REQUIRE(r.rows.size() > 5);
  double weight = 0.0;  // [N]
  for (const auto& p : small_specimen().particles)
    weight += demcal::particle_mass(m.mass_model, p.radius, m.density, r.thickness) * o.gravity;
  double measured = 0.0, expected = 0.0;
  for (const auto& row : r.rows) {
    measured += row.sigma_bottom - row.sigma_top;
    expected += weight / (row.width * r.thickness);
    CHECK(row.sigma1 == Approx(0.5 * (row.sigma_bottom + row.sigma_top)));
  }
  INFO("weight stress " << expected / r.rows.size() << " Pa, measured " << measured / r.rows.size());
  CHECK(expected / r.rows.size() > 1e6);
  CHECK(measured == Approx(expected).epsilon(0.01));  // measured: 0.06 %
  o.gravity = -1.0;
  const BiaxialResult bad = run_biaxial_test(paper_material(), small_specimen(), o);
  CHECK(bad.summary.termination == BiaxialSummary::kInvalidInput);
  CHECK(bad.summary.message.find("gravity") != std::string::npos);
}

// The time-step guard and its reruns: the limit is set to 0.85 x the worst dt / critical
// ratio of a reference run, so that dt = 0.05 s trips it and 0.7 x dt passes.
TEST_CASE("a test stopped by the time-step guard is rerun at a smaller dt", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.max_axial_strain = 0.01;
  const BiaxialResult reference = run_biaxial_test(paper_material(), small_specimen(), o);
  REQUIRE(reference.ok());
  CHECK(reference.summary.dt_reruns == 0);
  CHECK_FALSE(reference.summary.dt_guard);
  o.max_dt_ratio = 0.85 * reference.summary.max_dt_ratio;

  BiaxialOptions off = o;
  off.dt_retries = 0;
  const BiaxialResult stopped = run_biaxial_test(paper_material(), small_specimen(), off);
  INFO(stopped.summary.BriefReport());
  CHECK(stopped.summary.termination == BiaxialSummary::kUnstable);
  CHECK(stopped.summary.dt_guard);
  CHECK(stopped.summary.dt_reruns == 0);
  CHECK(stopped.summary.message.find("time step too large") != std::string::npos);

  const BiaxialResult rerun = run_biaxial_test(paper_material(), small_specimen(), o);
  INFO(rerun.summary.BriefReport());
  REQUIRE(rerun.ok());
  CHECK(rerun.summary.dt_reruns == 1);
  CHECK(rerun.summary.dt_requested_s == 0.05);
  CHECK(rerun.summary.dt_s == Approx(0.035));
  CHECK_FALSE(rerun.summary.dt_guard);
  CHECK(rerun.summary.message.find("rerun 1 time") != std::string::npos);
  CHECK(rerun.summary.max_dt_ratio <= o.max_dt_ratio);
  // The rerun is the run at dt = 0.035 s, bitwise.
  BiaxialOptions direct = off;
  direct.dt = 0.05 * 0.7;  // as the rerun computes it (0.034999999999999996 s)
  const BiaxialResult at_035 = run_biaxial_test(paper_material(), small_specimen(), direct);
  REQUIRE(at_035.rows.size() == rerun.rows.size());
  CHECK(at_035.peak_deviator == rerun.peak_deviator);

  o.dt_retry_factor = 1.0;
  CHECK(run_biaxial_test(paper_material(), small_specimen(), o).summary.termination ==
        BiaxialSummary::kInvalidInput);
}

TEST_CASE("bad biaxial input is reported in the summary, never thrown", "[biaxial]") {
  BiaxialOptions o = quick_options();
  o.confining_pressure = -1.0;
  BiaxialResult r;
  REQUIRE_NOTHROW(r = run_biaxial_test(paper_material(), small_specimen(), o));
  CHECK(r.summary.termination == BiaxialSummary::kInvalidInput);
  CHECK(r.summary.message.find("confining_pressure") != std::string::npos);
  CHECK_FALSE(r.summary.BriefReport().empty());

  Specimen failed;
  failed.status = Specimen::kNotSettled;
  failed.message = "test";
  r = run_biaxial_test(paper_material(), failed, quick_options());
  CHECK(r.summary.termination == BiaxialSummary::kInvalidInput);
  CHECK(r.summary.message.find("not_settled") != std::string::npos);

  DemMaterial bad = paper_material();
  bad.bond.shear_strength = -1.0;  // 0 is allowed (unbonded), negative is not
  CHECK(run_biaxial_test(bad, small_specimen(), quick_options()).summary.termination ==
        BiaxialSummary::kInvalidInput);

  o = quick_options();
  o.max_confinement_steps = 3;
  o.confining_pressure = 50e6;
  r = run_biaxial_test(paper_material(), small_specimen(), o);
  CHECK(r.summary.termination == BiaxialSummary::kServoFailed);
  CHECK(r.summary.message.find("confinement") != std::string::npos);
}

TEST_CASE("default specimen of the paper's material at 10 MPa", "[biaxial][slow]") {
  const DemMaterial m = paper_material();
  SpecimenOptions so;  // 4 km x 8 km, seed 1
  so.threads = 1;
  const Specimen s = build_specimen(m, so);
  INFO(s.BriefReport());
  REQUIRE(s.ok());
  CHECK(s.size() > 1500);
  CHECK(s.size() < 1900);
  BiaxialOptions o;
  o.threads = 1;
  const BiaxialResult r = run_biaxial_test(m, s, o);
  INFO(r.summary.BriefReport());
  REQUIRE(r.summary.termination == BiaxialSummary::kConverged);
  CHECK(r.final_axial_strain >= 0.2);
  CHECK(r.worst_servo_deviation < 0.01);
  // The paper: 38.2 MPa at 5 % strain, residual about 13.5 MPa; the prototype of the brief:
  // 34.8 and 36.6 MPa for two specimens. Specimens differ by about 5 %.
  CHECK(r.peak_deviator > 25e6);
  CHECK(r.peak_deviator < 45e6);
  CHECK(r.axial_strain_at_peak > 0.03);
  CHECK(r.axial_strain_at_peak < 0.08);
  CHECK(r.residual_deviator > 5e6);
  CHECK(r.residual_deviator < 25e6);
  WARN("default specimen at 10 MPa: " << s.size() << " particles built in " << s.build_time_s
                                      << " s; peak " << r.peak_deviator * 1e-6 << " MPa at "
                                      << r.axial_strain_at_peak << "; test " << r.summary.total_time_s
                                      << " s on 1 thread");
}
