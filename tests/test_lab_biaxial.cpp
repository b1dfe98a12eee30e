// The biaxial test as a member of the lab test family (calibration/biaxial_lab_test.h): its
// numbers are the biaxial suite's per-seed numbers bit for bit, the summary over seeds is the
// spread of those, the terminations map onto the family's statuses, invalid options run
// nothing, and the outputs read back.
//
// Specimens: the suite tests' tiny ones (tests/test_biaxial_suite.cpp): 1 km x 2 km (about 100
// discs of data/materials/li2022.toml), loaded at 1e-4 /s to 6 % axial strain at 10 and 40 MPa:
// seconds, not a measurement of the material.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "lab_support.h"
#include "biaxial_support.h"
#include "calibration/biaxial_lab_test.h"
#include "calibration/biaxial_suite.h"
#include "calibration/suite_report.h"
#include "experiments/lab/lab_test.h"
#include "test_scene_support.h"

using demcal::calibration::biaxial_lab_options_valid;
using demcal::calibration::biaxial_lab_result;
using demcal::calibration::biaxial_lab_test;
using demcal::calibration::biaxial_pressure_label;
using demcal::calibration::BiaxialSuiteOptions;
using demcal::calibration::BiaxialSuiteResult;
using demcal::calibration::run_biaxial_lab_test;
using demcal::calibration::run_biaxial_suite;
using demcal::calibration::StrengthTestResult;
using demcal::calibration::SuiteTest;
using demcal::lab::LabResult;
using demcal::lab::LabSeedsResult;
using demcal::lab::run_lab_seeds;
using demcal::testing::paper_material;
using Termination = demcal::biaxial::BiaxialSummary::Termination;

namespace {

// As tiny_suite() of tests/test_biaxial_suite.cpp.
BiaxialSuiteOptions tiny_options() { return demcal::testing::tiny_suite_options(); }

const BiaxialSuiteResult& tiny_suite_result() {
  static const BiaxialSuiteResult r = run_biaxial_suite(paper_material(), tiny_options());
  return r;
}

const LabSeedsResult& tiny_lab_result() {
  static const LabSeedsResult r =
      run_lab_seeds("biaxial", biaxial_lab_test(tiny_options()), paper_material(), {1, 2}, 1, 2);
  return r;
}

// Every number of an ok result is finite; every result that is not ok says why.
void check_sane(const LabResult& r) {
  CHECK(r.test == "biaxial");
  demcal::testing::check_lab_result_sane(r);
}

// A suite result of one seed (7) made by hand: tests at 10, 20 and 40 MPa on the envelope
// c = 10 MPa, phi = 30 deg (sigma_1 = 3 sigma_3 + 2 c sqrt(3)), residuals on c = 2 MPa,
// phi = 30 deg, each ending with its termination; the envelopes fitted as the suite does.
// The seed's envelopes fitted again to its tests' (changed) peaks and residuals.
void refit_envelopes(BiaxialSuiteResult& s) {
  std::vector<StrengthTestResult> states;
  for (const SuiteTest& t : s.tests)
    states.push_back({t.confining_pressure, t.confining_pressure + t.result.peak_deviator,
                      t.confining_pressure + t.result.residual_deviator});
  s.seeds[0].envelopes = demcal::calibration::fit_peak_and_residual(states);
}

BiaxialSuiteResult synthetic_suite(const std::vector<Termination>& terminations) {
  const std::vector<double> pressures = {10e6, 20e6, 40e6};
  BiaxialSuiteResult s;
  s.status = BiaxialSuiteResult::kOk;
  s.seeds.resize(1);
  s.seeds[0].seed = 7;
  s.seeds[0].specimen.status = demcal::biaxial::Specimen::kOk;
  s.seeds[0].specimen.seed = 7;
  s.seeds[0].specimen.packing = 0.85;
  std::vector<StrengthTestResult> states;
  std::vector<double> e, nu;
  for (std::size_t k = 0; k < pressures.size(); ++k) {
    SuiteTest t;
    t.seed = 7;
    t.confining_pressure = pressures[k];
    auto& x = t.result;
    auto& sum = x.summary;
    sum.termination = terminations[k];
    sum.message = terminations[k] == Termination::kConverged ? "" : "synthetic failure";
    sum.particles = 100;
    sum.confinement_steps = 1000;
    sum.loading_steps = 5000;
    sum.confinement_time_s = 0.5;
    sum.loading_time_s = 1.5;
    sum.total_time_s = 2.0;
    sum.dt_s = 0.05;
    sum.bonds_created = 250;
    x.thickness = 90.0;
    x.peak_deviator = 2.0 * pressures[k] + 2.0 * 10e6 * std::sqrt(3.0);
    x.peak_sigma1 = pressures[k] + x.peak_deviator;
    x.residual_deviator = 2.0 * pressures[k] + 2.0 * 2e6 * std::sqrt(3.0);
    x.axial_strain_at_peak = 0.01 * (k + 1);
    x.youngs_modulus = 5e9 + 1e9 * k;
    x.poisson_ratio = 0.2;
    x.worst_servo_deviation = 0.002;
    demcal::biaxial::BiaxialRow row;
    row.step = 100;
    row.sigma1 = x.peak_sigma1;
    x.rows = {row, row};
    if (t.result.ok()) {
      states.push_back({t.confining_pressure, t.confining_pressure + x.peak_deviator,
                        t.confining_pressure + x.residual_deviator});
      e.push_back(x.youngs_modulus);
      nu.push_back(x.poisson_ratio);
    }
    s.tests.push_back(t);
  }
  s.seeds[0].envelopes = demcal::calibration::fit_peak_and_residual(states);
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / v.size();
  };
  s.seeds[0].mean_youngs_modulus = mean(e);
  s.seeds[0].mean_poisson_ratio = mean(nu);
  return s;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("biaxial lab test: pressure labels as the suite's curve names", "[lab]") {
  CHECK(biaxial_pressure_label(10e6) == "10MPa");
  CHECK(biaxial_pressure_label(0.05e6) == "0.05MPa");
  CHECK(biaxial_pressure_label(12.5e6) == "12.5MPa");
  for (double p : {10e6, 0.05e6, 12.5e6, 80e6}) {
    SuiteTest t;
    t.seed = 3;
    t.confining_pressure = p;
    CHECK(demcal::calibration::suite_curve_path(t) == "curves/seed3_" + biaxial_pressure_label(p) + ".csv");
  }
}

TEST_CASE("biaxial lab test: describe gives every option with its unit", "[lab]") {
  const auto d = demcal::calibration::describe(tiny_options());
  for (const auto& [name, p] : d) {
    INFO(name);
    CHECK_FALSE(p.unit.empty());
    CHECK_FALSE(p.description.empty());
  }
  REQUIRE(d.count("confining_pressures.10MPa"));
  CHECK(d.at("confining_pressures.10MPa").value == 10e6);
  CHECK(d.at("confining_pressures.10MPa").unit == "Pa");
  CHECK(d.at("confining_pressures.40MPa").value == 40e6);
  CHECK(d.at("specimen.width").value == 1000.0);
  CHECK(d.at("specimen.width").unit == "m");
  CHECK(d.at("test.strain_rate").value == 1e-4);
  CHECK(d.at("test.strain_rate").unit == "1/s");
  CHECK(d.at("test.dt").unit == "s");
  CHECK(d.at("test.boundary").value == 0.0);
  CHECK_FALSE(d.count("test.membrane.radius_factor"));
  BiaxialSuiteOptions m = tiny_options();
  m.test.boundary = demcal::biaxial::BiaxialOptions::Boundary::kMembrane;
  const auto dm = demcal::calibration::describe(m);
  CHECK(dm.at("test.boundary").value == 1.0);
  CHECK(dm.count("test.membrane.radius_factor"));
}

TEST_CASE("biaxial lab test: invalid options give kInvalidInput and run nothing", "[lab]") {
  struct Case {
    const char* what;
    BiaxialSuiteOptions options;
    const char* in_message;
  };
  std::vector<Case> cases;
  BiaxialSuiteOptions o = tiny_options();
  o.confining_pressures = {};
  cases.push_back({"no pressure", o, "confining_pressures"});
  o = tiny_options();
  o.test.strain_rate = -1e-4;
  cases.push_back({"negative strain rate", o, "strain_rate"});
  o = tiny_options();
  o.confining_pressures = {10e6};
  cases.push_back({"one pressure", o, "at least two pressures"});
  o = tiny_options();
  o.confining_pressures = {10e6, 40e6, 10e6};
  cases.push_back({"a pressure twice", o, "10MPa"});
  o = tiny_options();
  o.confining_pressures = {10e6, -5e6};
  cases.push_back({"negative pressure", o, "confining_pressures"});
  o = tiny_options();
  o.specimen.width = 0.0;
  cases.push_back({"no specimen", o, "specimen"});
  for (const Case& c : cases) {
    INFO(c.what);
    std::string why;
    CHECK_FALSE(biaxial_lab_options_valid(c.options, &why));
    CHECK(contains(why, c.in_message));
    const LabResult r = run_biaxial_lab_test(paper_material(), c.options, 1, 1);
    INFO(r.message);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(contains(r.message, c.in_message));
    CHECK(r.seed == 1);
    CHECK(r.steps == 0);
    CHECK(r.particles == 0);
    CHECK(r.properties.empty());
    CHECK(r.curve.rows.empty());
    CHECK(r.tables.empty());
    check_sane(r);
  }
  // The seeds and jobs of the suite options are not read.
  o = tiny_options();
  o.seeds = {1, 1};
  o.jobs = -3;
  std::string why;
  CHECK(biaxial_lab_options_valid(o, &why));
  // Through the family's runner: every seed invalid, nothing summarised.
  const LabSeedsResult s = run_lab_seeds("biaxial", biaxial_lab_test(cases[1].options), paper_material(), {1, 2}, 1, 2);
  CHECK(s.status == LabResult::kInvalidInput);
  CHECK(contains(s.message, "strain_rate"));
  CHECK(s.summary.empty());
  // Threads and material.
  CHECK(run_biaxial_lab_test(paper_material(), tiny_options(), 1, -1).status == LabResult::kInvalidInput);
  demcal::biaxial::DemMaterial bad = paper_material();
  bad.density = -1.0;
  const LabResult rb = run_biaxial_lab_test(bad, tiny_options(), 1, 1);
  CHECK(rb.status == LabResult::kInvalidInput);
  CHECK(contains(rb.message, "material"));
}

TEST_CASE("biaxial lab test: the terminations map onto the family's statuses", "[lab]") {
  using T = Termination;
  SECTION("every test converged: kOk with the envelope and the per-pressure values") {
    const LabResult r = biaxial_lab_result(synthetic_suite({T::kConverged, T::kConverged, T::kConverged}), 0);
    check_sane(r);
    REQUIRE(r.ok());
    CHECK(r.seed == 7);
    CHECK(r.properties.at("cohesion").value == Approx(10e6).epsilon(1e-9));
    CHECK(r.properties.at("cohesion").unit == "Pa");
    CHECK(r.properties.at("friction_angle_deg").value == Approx(30.0).epsilon(1e-9));
    CHECK(r.properties.at("friction_angle_deg").unit == "deg");
    CHECK(r.properties.at("envelope_r_squared").value == Approx(1.0).epsilon(1e-12));
    CHECK(r.properties.at("residual_cohesion").value == Approx(2e6).epsilon(1e-9));
    CHECK(r.properties.at("residual_friction_angle_deg").value == Approx(30.0).epsilon(1e-9));
    CHECK(r.properties.at("youngs_modulus").value == 6e9);
    CHECK(r.properties.at("poisson_ratio").value == Approx(0.2).epsilon(1e-15));
    CHECK(r.properties.at("peak_deviator_20MPa").value == 2.0 * 20e6 + 2.0 * 10e6 * std::sqrt(3.0));
    CHECK(r.properties.at("youngs_modulus_40MPa").value == 7e9);
    CHECK(r.properties.at("poisson_ratio_10MPa").unit == "-");
    CHECK(r.properties.count("residual_deviator_10MPa"));
    REQUIRE(r.curve.rows.size() == 3);
    CHECK(r.curve.column("sigma3[Pa]") == 0);
    CHECK(r.curve.column("peak_deviator[Pa]") == 1);
    CHECK(r.curve.column("axial_strain_at_peak[-]") == 2);
    CHECK(r.curve.column("peak_sigma1[Pa]") == 3);
    CHECK(r.curve.rows[2][0] == 40e6);
    CHECK(r.curve.rows[2][2] == 0.01 * 3);
    REQUIRE(r.tables.count("10MPa"));
    CHECK(r.tables.at("10MPa").rows.size() == 2);
    CHECK(r.tables.at("10MPa").columns.size() == 16);
    CHECK(r.tables.at("10MPa").column("sigma1[Pa]") == 5);
    CHECK(r.run.at("worst_servo_deviation_40MPa").value == 0.002);
    CHECK(r.run.at("dt_10MPa").value == 0.05);
    CHECK(r.run.at("bonds_created_20MPa").value == 250.0);
    CHECK(r.run.at("loading_steps_20MPa").value == 5000.0);
    CHECK(r.run.at("thickness").value == 90.0);
    CHECK(r.steps == 3 * 6000);
    CHECK(r.particles == 100);
    CHECK(r.particle_steps_per_second == Approx(100.0 * 18000 / 6.0));
  }
  SECTION("servo failed, step limit: kNotFinished, naming the pressure and the biaxial message") {
    for (T t : {T::kServoFailed, T::kMaxSteps}) {
      const LabResult r = biaxial_lab_result(synthetic_suite({T::kConverged, t, T::kConverged}), 0);
      check_sane(r);
      CHECK(r.status == LabResult::kNotFinished);
      CHECK(contains(r.message, "1 of 3 pressures"));
      CHECK(contains(r.message, "sigma_3 = 20 MPa"));
      CHECK(contains(r.message, demcal::biaxial::to_string(t)));
      CHECK(contains(r.message, "synthetic failure"));
      CHECK_FALSE(r.properties.count("peak_deviator_20MPa"));
      CHECK(r.properties.count("peak_deviator_10MPa"));
      CHECK(r.curve.rows.size() == 2);
      CHECK(r.tables.size() == 3);
    }
  }
  SECTION("the worst termination decides") {
    const LabResult r = biaxial_lab_result(synthetic_suite({T::kServoFailed, T::kConverged, T::kUnstable}), 0);
    CHECK(r.status == LabResult::kUnstable);
    CHECK(contains(r.message, "2 of 3 pressures"));
    CHECK(contains(r.message, "40 MPa"));
    const LabResult i = biaxial_lab_result(synthetic_suite({T::kUnstable, T::kInvalidInput, T::kConverged}), 0);
    CHECK(i.status == LabResult::kInvalidInput);
    CHECK(contains(i.message, "20 MPa"));
  }
  SECTION("a specimen that failed or had invalid options") {
    BiaxialSuiteResult s = synthetic_suite({T::kConverged, T::kConverged, T::kConverged});
    s.seeds[0].specimen.status = demcal::biaxial::Specimen::kNotSettled;
    s.seeds[0].specimen.message = "compaction not settled";
    LabResult r = biaxial_lab_result(s, 0);
    CHECK(r.status == LabResult::kSpecimenFailed);
    CHECK(contains(r.message, "compaction not settled"));
    CHECK(r.properties.empty());
    s.seeds[0].specimen.status = demcal::biaxial::Specimen::kInvalidInput;
    CHECK(biaxial_lab_result(s, 0).status == LabResult::kInvalidInput);
    CHECK(biaxial_lab_result(s, 1).status == LabResult::kInvalidInput);
  }
  SECTION("no envelope, or a property not measured: kNotFinished") {
    BiaxialSuiteResult s = synthetic_suite({T::kConverged, T::kConverged, T::kConverged});
    // Peaks falling with the pressure: no friction angle.
    for (SuiteTest& t : s.tests) t.result.peak_deviator = 100e6 - t.confining_pressure * 2.0;
    refit_envelopes(s);
    LabResult r = biaxial_lab_result(s, 0);
    check_sane(r);
    CHECK(r.status == LabResult::kNotFinished);
    CHECK(contains(r.message, "peak envelope"));
    CHECK_FALSE(r.properties.count("cohesion"));

    s = synthetic_suite({T::kConverged, T::kConverged, T::kConverged});
    s.tests[0].result.youngs_modulus = std::numeric_limits<double>::quiet_NaN();
    r = biaxial_lab_result(s, 0);
    CHECK(r.status == LabResult::kNotFinished);
    CHECK(contains(r.message, "youngs_modulus_10MPa could not be measured"));
  }
  SECTION("a residual envelope that cannot be fitted only drops the residual properties") {
    BiaxialSuiteResult s = synthetic_suite({T::kConverged, T::kConverged, T::kConverged});
    for (SuiteTest& t : s.tests) t.result.residual_deviator = 100e6 - t.confining_pressure * 2.0;
    refit_envelopes(s);
    const LabResult r = biaxial_lab_result(s, 0);
    check_sane(r);
    CHECK(r.ok());
    CHECK(r.properties.count("cohesion"));
    CHECK_FALSE(r.properties.count("residual_cohesion"));
    CHECK(contains(r.message, "residual envelope"));
  }
}

TEST_CASE("biaxial lab test: per seed the suite's numbers, bit for bit; the summary over seeds",
          "[lab]") {
  const BiaxialSuiteResult& suite = tiny_suite_result();
  const LabSeedsResult& lab = tiny_lab_result();
  INFO(suite.message);
  INFO(lab.message);
  REQUIRE(suite.ok());
  REQUIRE(lab.ok());
  CHECK(lab.test == "biaxial");
  REQUIRE(lab.seeds.size() == 2);
  const std::vector<double>& pressures = tiny_options().confining_pressures;
  for (std::size_t s = 0; s < 2; ++s) {
    const LabResult& r = lab.seeds[s];
    const auto& seed = suite.seeds[s];
    INFO("seed " << r.seed);
    check_sane(r);
    REQUIRE(r.ok());
    CHECK(r.seed == seed.seed);
    CHECK(r.properties.at("cohesion").value == seed.envelopes.peak.cohesion);
    CHECK(r.properties.at("friction_angle_deg").value == seed.envelopes.peak.friction_angle_deg);
    CHECK(r.properties.at("envelope_r_squared").value == seed.envelopes.peak.r_squared);
    if (seed.envelopes.residual.ok()) {
      CHECK(r.properties.at("residual_cohesion").value == seed.envelopes.residual.cohesion);
      CHECK(r.properties.at("residual_friction_angle_deg").value == seed.envelopes.residual.friction_angle_deg);
    }
    CHECK(r.properties.at("youngs_modulus").value == seed.mean_youngs_modulus);
    CHECK(r.properties.at("poisson_ratio").value == seed.mean_poisson_ratio);
    REQUIRE(r.curve.rows.size() == pressures.size());
    int64_t steps = 0;
    for (std::size_t p = 0; p < pressures.size(); ++p) {
      const auto& t = suite.tests[s * pressures.size() + p];
      REQUIRE(t.seed == r.seed);
      const std::string label = biaxial_pressure_label(pressures[p]);
      INFO(label);
      CHECK(r.properties.at("peak_deviator_" + label).value == t.result.peak_deviator);
      CHECK(r.properties.at("youngs_modulus_" + label).value == t.result.youngs_modulus);
      CHECK(r.properties.at("poisson_ratio_" + label).value == t.result.poisson_ratio);
      CHECK(r.curve.rows[p] == std::vector<double>{t.confining_pressure, t.result.peak_deviator,
                                                   t.result.axial_strain_at_peak, t.result.peak_sigma1});
      const demcal::lab::Curve& table = r.tables.at(label);
      REQUIRE(table.rows.size() == t.result.rows.size());
      CHECK(table.rows.back()[table.column("sigma1[Pa]")] == t.result.rows.back().sigma1);
      CHECK(table.rows.back()[table.column("deviator[Pa]")] == t.result.rows.back().deviator);
      CHECK(r.run.at("worst_servo_deviation_" + label).value == t.result.worst_servo_deviation);
      CHECK(r.run.at("loading_steps_" + label).value == t.result.summary.loading_steps);
      steps += t.result.summary.confinement_steps + t.result.summary.loading_steps;
    }
    CHECK(r.steps == steps);
    CHECK(r.particles == suite.tests[s * pressures.size()].result.summary.particles);
    CHECK(r.particle_steps_per_second > 0.0);
  }
  // The summary: the spread of the per-seed values.
  for (const char* name : {"cohesion", "friction_angle_deg", "peak_deviator_40MPa"}) {
    INFO(name);
    const double a = lab.seeds[0].properties.at(name).value, b = lab.seeds[1].properties.at(name).value;
    const demcal::lab::PropertySpread& sp = lab.summary.at(name);
    CHECK(sp.count == 2);
    CHECK(sp.mean == Approx((a + b) / 2).epsilon(1e-14));
    CHECK(sp.std == Approx(std::abs(a - b) / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(sp.min == std::min(a, b));
    CHECK(sp.max == std::max(a, b));
  }
  CHECK(lab.summary.at("cohesion").mean == Approx(suite.cohesion.mean).epsilon(1e-14));
  CHECK(lab.summary.at("cohesion").std == Approx(suite.cohesion.std_dev).epsilon(1e-12));
  CHECK(lab.summary.at("friction_angle_deg").mean == Approx(suite.friction_angle_deg.mean).epsilon(1e-14));
  CHECK(lab.summary.at("cohesion").unit == "Pa");
  CHECK(lab.summary.at("friction_angle_deg").unit == "deg");

  // The outputs: summary.json reads back; the peaks and every pressure's curve are written.
  LabSeedsResult described = lab;
  described.options = demcal::calibration::describe(tiny_options());
  const auto dir = demcal::testing::scene_tmp_dir("lab_biaxial");
  demcal::lab::write_lab_outputs(described, "data/materials/li2022.toml", dir);
  const demcal::lab::LabSummaryFile back = demcal::lab::read_lab_summary(dir / "summary.json");
  CHECK(back.test == "biaxial");
  CHECK(back.status == "ok");
  CHECK(back.summary.at("cohesion").mean == lab.summary.at("cohesion").mean);
  CHECK(back.summary.at("friction_angle_deg").unit == "deg");
  for (const char* f : {"curves/biaxial_seed1.csv", "curves/biaxial_seed2_10MPa.csv", "curves/biaxial_seed2_40MPa.csv"})
    CHECK(std::filesystem::exists(dir / f));
  CHECK(contains(demcal::testing::read_text(dir / "curves/biaxial_seed1.csv"),
                 "sigma3[Pa],peak_deviator[Pa],axial_strain_at_peak[-],peak_sigma1[Pa]"));
}

TEST_CASE("biaxial lab test: a test that cannot finish says so; its outputs read back", "[lab]") {
  BiaxialSuiteOptions o = tiny_options();
  o.test.max_steps = 1;  // every test stops at its first step
  LabSeedsResult s = run_lab_seeds("biaxial", biaxial_lab_test(o), paper_material(), {1}, 1, 1);
  REQUIRE(s.seeds.size() == 1);
  const LabResult& r = s.seeds[0];
  check_sane(r);
  INFO(r.message);
  CHECK(r.status == LabResult::kNotFinished);
  CHECK(contains(r.message, "2 of 2 pressures did not finish"));
  CHECK(contains(r.message, "sigma_3 = 10 MPa"));
  CHECK(contains(r.message, "max_steps"));
  CHECK_FALSE(r.properties.count("cohesion"));
  CHECK(r.curve.rows.empty());
  CHECK(r.steps <= 2);
  CHECK(r.particles > 0);
  CHECK(s.status == LabResult::kNotFinished);
  CHECK(s.summary.empty());

  s.options = demcal::calibration::describe(o);
  const auto dir = demcal::testing::scene_tmp_dir("lab_biaxial_not_finished");
  demcal::lab::write_lab_outputs(s, "data/materials/li2022.toml", dir);
  const demcal::lab::LabSummaryFile back = demcal::lab::read_lab_summary(dir / "summary.json");
  CHECK(back.test == "biaxial");
  CHECK(back.status == "not_finished");
  CHECK(back.summary.empty());

  // A time step far too large for the bonded specimen: the tests stop at the start of the
  // loading.
  o = tiny_options();
  o.test.dt = 0.4;
  const LabResult u = run_biaxial_lab_test(paper_material(), o, 1, 1);
  check_sane(u);
  INFO(u.message);
  CHECK(u.status == LabResult::kUnstable);
  CHECK(contains(u.message, "sigma_3 = "));
  CHECK(contains(u.message, "unstable"));
  CHECK(u.run.at("dt_10MPa").value == 0.4);
  CHECK_FALSE(u.properties.count("cohesion"));
}
