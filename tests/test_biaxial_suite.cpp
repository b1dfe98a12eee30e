// The biaxial suite (calibration/biaxial_suite.h) and its outputs (suite_report.h): the pooled
// and per-seed envelopes are the fits of the tests' own peaks, the result does not depend on
// how many tests run at once, failures are counted and reported, and `demcal biaxial` writes
// the keys other tools read and exits as documented.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "calibration/biaxial_suite.h"
#include "calibration/suite_report.h"
#include "biaxial_support.h"
#include "experiments/material/material_file.h"
#include "test_scene_support.h"

using demcal::biaxial::DemMaterial;
using demcal::calibration::BiaxialSuiteOptions;
using demcal::calibration::BiaxialSuiteResult;
using demcal::calibration::FailureState;
using demcal::calibration::fit_mohr_coulomb;
using demcal::calibration::run_biaxial_suite;
using demcal::calibration::seed_spread;
using demcal::calibration::SuiteTest;

using demcal::testing::paper_material;

namespace {

BiaxialSuiteOptions tiny_suite() { return demcal::testing::tiny_suite_options(); }

const BiaxialSuiteResult& tiny_result() {
  static const BiaxialSuiteResult r = run_biaxial_suite(paper_material(), tiny_suite());
  return r;
}

}  // namespace

TEST_CASE("seed_spread: mean, sample standard deviation, extremes; NaN ignored", "[suite]") {
  const auto s = seed_spread({1.0, 2.0, 4.0, std::nan("")});
  CHECK(s.count == 3);
  CHECK(s.mean == Approx(7.0 / 3.0).epsilon(1e-15));
  CHECK(s.std_dev == Approx(std::sqrt(((1 - 7.0 / 3) * (1 - 7.0 / 3) + (2 - 7.0 / 3) * (2 - 7.0 / 3) +
                                       (4 - 7.0 / 3) * (4 - 7.0 / 3)) / 2.0)).epsilon(1e-15));
  CHECK(s.std_error == Approx(s.std_dev / std::sqrt(3.0)).epsilon(1e-15));
  CHECK(s.min == 1.0);
  CHECK(s.max == 4.0);
  CHECK(seed_spread({5.0}).std_dev == 0.0);
  CHECK(seed_spread({}).count == 0);
  CHECK(std::isnan(seed_spread({}).mean));
}

TEST_CASE("a suite fits its envelopes on its own peaks, per seed and pooled", "[suite]") {
  const BiaxialSuiteResult& r = tiny_result();
  INFO(r.message);
  REQUIRE(r.ok());
  REQUIRE(r.tests.size() == 4);
  CHECK(r.tests_run == 4);
  CHECK(r.tests_converged == 4);
  CHECK(r.thickness == 90.0);
  CHECK(r.worst_servo_deviation < 0.01);
  // Seed-major order.
  CHECK(r.tests[0].seed == 1);
  CHECK(r.tests[1].confining_pressure == 40e6);
  CHECK(r.tests[2].seed == 2);

  std::vector<FailureState> all;
  for (int s = 0; s < 2; ++s) {
    std::vector<FailureState> own;
    for (int p = 0; p < 2; ++p) {
      const SuiteTest& t = r.tests[2 * s + p];
      REQUIRE(t.result.ok());
      own.push_back({t.confining_pressure, t.confining_pressure + t.result.peak_deviator});
    }
    const auto e = fit_mohr_coulomb(own);
    REQUIRE(r.seeds[s].envelopes.peak.ok());
    CHECK(r.seeds[s].envelopes.peak.cohesion == e.cohesion);
    CHECK(r.seeds[s].envelopes.peak.friction_angle_deg == e.friction_angle_deg);
    all.insert(all.end(), own.begin(), own.end());
  }
  const auto pooled = fit_mohr_coulomb(all);
  CHECK(r.envelope().cohesion == pooled.cohesion);
  CHECK(r.envelope().friction_angle_deg == pooled.friction_angle_deg);
  CHECK(r.envelope().points == 4);
  // With the same pressures for every seed, the pooled fit is the fit of the mean peaks, so
  // its slope and intercept are the means of the per-seed ones.
  const auto& a = r.seeds[0].envelopes.peak;
  const auto& b = r.seeds[1].envelopes.peak;
  CHECK(r.envelope().slope == Approx((a.slope + b.slope) / 2).epsilon(1e-12));
  CHECK(r.envelope().intercept == Approx((a.intercept + b.intercept) / 2).epsilon(1e-12));
  CHECK(r.cohesion.count == 2);
  CHECK(r.cohesion.mean == Approx((a.cohesion + b.cohesion) / 2).epsilon(1e-15));
  CHECK(r.cohesion.min == std::min(a.cohesion, b.cohesion));
  // Particles are dropped after the tests; the specimen summary stays.
  CHECK(r.seeds[0].specimen.particles.empty());
  CHECK(r.seeds[0].specimen.ok());
  CHECK(r.seeds[0].specimen.seed == 1);
  // Residual envelope from the residual deviators, when they give one.
  CHECK(r.pooled.residual.points == 4);
}

TEST_CASE("a suite gives the same numbers whatever the number of jobs", "[suite]") {
  BiaxialSuiteOptions o = tiny_suite();
  o.seeds = {2};
  o.jobs = 1;
  const BiaxialSuiteResult serial = run_biaxial_suite(paper_material(), o);
  REQUIRE(serial.ok());
  const BiaxialSuiteResult& parallel = tiny_result();
  for (int p = 0; p < 2; ++p) {
    CHECK(serial.tests[p].result.peak_deviator == parallel.tests[2 + p].result.peak_deviator);
    CHECK(serial.tests[p].result.rows.size() == parallel.tests[2 + p].result.rows.size());
    CHECK(serial.tests[p].result.rows.back().sigma1 == parallel.tests[2 + p].result.rows.back().sigma1);
  }
  CHECK(serial.envelope().cohesion == parallel.seeds[1].envelopes.peak.cohesion);
}

TEST_CASE("a suite reports invalid options and failed tests", "[suite]") {
  BiaxialSuiteOptions o = tiny_suite();
  o.seeds = {1, 1};
  BiaxialSuiteResult r = run_biaxial_suite(paper_material(), o);
  CHECK(r.status == BiaxialSuiteResult::kInvalidInput);
  CHECK(r.message.find("seeds") != std::string::npos);
  o = tiny_suite();
  o.confining_pressures = {10e6, -1.0};
  r = run_biaxial_suite(paper_material(), o);
  CHECK(r.status == BiaxialSuiteResult::kInvalidInput);
  CHECK(r.message.find("confining_pressures") != std::string::npos);
  CHECK(r.tests.empty());

  // A step limit of one step: every test stops at once, nothing converges, no envelope.
  o = tiny_suite();
  o.confining_pressures = {10e6, 20e6, 40e6};
  o.seeds = {1};
  o.test.max_steps = 1;
  r = run_biaxial_suite(paper_material(), o);
  CHECK(r.status == BiaxialSuiteResult::kTestsFailed);
  CHECK(r.tests_converged == 0);
  CHECK(r.message.find("3 of 3 tests did not converge") != std::string::npos);
  CHECK(r.message.find("max_steps") != std::string::npos);
  CHECK_FALSE(r.envelope().ok());
}

TEST_CASE("demcal biaxial writes summary.json with the keys other tools read", "[suite][cli]") {
  using demcal::testing::run_demcal;
  using demcal::testing::scene_tmp_dir;
  const auto dir = scene_tmp_dir("biaxial_cli");
  const std::string out = (dir / "suite").string();
  const int rc = run_demcal("biaxial '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --pressures 10,40 "
                            "--width 1000 --height 2000 --strain-rate 1e-4 --max-strain 0.06 --seed 1 "
                            "--seeds 2 --jobs 2 --paper '" DEMCAL_SOURCE_DIR "/data/biaxial/li2022_peaks.csv' --out '" + out + "' > '" +
                            (dir / "stdout.txt").string() + "'");
  CHECK(rc == 0);
  std::ifstream in(dir / "suite" / "summary.json");
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  const BiaxialSuiteResult& r = tiny_result();  // the same suite through the library
  CHECK(j.at("envelope").at("cohesion").get<double>() == r.envelope().cohesion);
  CHECK(j.at("envelope").at("friction_angle_deg").get<double>() == r.envelope().friction_angle_deg);
  CHECK(j.at("envelope").at("r_squared").get<double>() == r.envelope().r_squared);
  REQUIRE(j.at("tests").size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& t = j.at("tests")[k];
    CHECK(t.at("confining_pressure").get<double>() == r.tests[k].confining_pressure);
    CHECK(t.at("peak_deviator").get<double>() == r.tests[k].result.peak_deviator);
    CHECK(t.at("axial_strain_at_peak").get<double>() == r.tests[k].result.axial_strain_at_peak);
    CHECK(t.at("termination").get<std::string>() == "converged");
    CHECK(std::filesystem::exists(dir / "suite" / t.at("curve").get<std::string>()));
  }
  CHECK(j.at("all_finished").get<bool>());
  CHECK(j.at("thickness_m").get<double>() == 90.0);
  CHECK(j.at("seed_spread").at("cohesion").at("count").get<int>() == 2);
  // The figures (reports/biaxial/plot_biaxial.py, Debian's python3-matplotlib).
  for (const char* f : {"tests.csv", "peaks.csv", "residuals.csv", "material.toml", "stress_strain.png",
                        "mohr.png", "bonds.png"})
    CHECK(std::filesystem::exists(dir / "suite" / f));
  // peaks.csv is the input of demcal mohr-coulomb, which finds the same envelope.
  CHECK(run_demcal("mohr-coulomb '" + out + "/peaks.csv' --json > '" + (dir / "mc.json").string() + "'") == 0);
  std::ifstream mc(dir / "mc.json");
  const nlohmann::json e = nlohmann::json::parse(mc);
  CHECK(e.at("cohesion").get<double>() == Approx(r.envelope().cohesion).epsilon(1e-12));
  const std::string table = demcal::testing::read_text(dir / "stdout.txt");
  for (const char* word : {"peak envelope", "residual envelope", "over 2 seeds", "[MPa]", "thickness t = 90 m"})
    CHECK(table.find(word) != std::string::npos);

  // A test that cannot finish: exit 3, the summary says which and why.
  CHECK(run_demcal("biaxial '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --pressures 10 --width 1000 "
                   "--height 2000 --strain-rate 1e-4 --max-strain 0.06 --no-figures --quiet --out '" +
                   out + "_x' --dt 0.4 > /dev/null") == 3);
  std::ifstream bad(dir / "suite_x" / "summary.json");
  REQUIRE(bad);
  const nlohmann::json b = nlohmann::json::parse(bad);
  CHECK_FALSE(b.at("all_finished").get<bool>());
  CHECK(b.at("tests")[0].at("termination").get<std::string>() != "converged");
  CHECK_FALSE(b.at("tests")[0].at("message").get<std::string>().empty());
  // Bad command lines: exit 2.
  CHECK(run_demcal("biaxial '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --pressures 10,-5 "
                   "--no-figures 2> /dev/null") == 2);
  CHECK(run_demcal("biaxial '" + (dir / "missing.toml").string() + "' 2> /dev/null") == 2);
}

TEST_CASE("suite profiles: paper and fast settings as documented", "[suite]") {
  using demcal::calibration::suite_profile;
  using demcal::calibration::SuiteProfile;
  const BiaxialSuiteOptions paper = suite_profile(SuiteProfile::kPaper);
  CHECK(paper.test.strain_rate == 2e-5);
  CHECK(paper.test.max_axial_strain == 0.2);
  CHECK(paper.test.post_peak_stop_fraction == 0.0);
  CHECK(paper.confining_pressures == std::vector<double>{10e6, 20e6, 40e6, 60e6, 80e6});
  CHECK(paper.specimen.width == 4000.0);
  CHECK(paper.specimen.height == 8000.0);
  const BiaxialSuiteOptions fast = suite_profile(SuiteProfile::kFast);
  CHECK(fast.test.strain_rate == 8e-5);
  CHECK(fast.test.post_peak_stop_fraction == 0.7);
  CHECK(fast.specimen.width == 5600.0);
  CHECK(fast.specimen.height == 11200.0);
  std::string why;
  CHECK(fast.IsValid(&why));
}
