// Calibration targets (calibration/targets.h): the shipped mission targets, observables of a
// suite result, residuals, and strict reading of target files.
#include <cmath>

#include <catch2/catch.hpp>

#include "calibration/targets.h"
#include "experiments/scene/config_error.h"

using demcal::calibration::BiaxialSuiteResult;
using demcal::calibration::is_observable;
using demcal::calibration::parse_targets;
using demcal::calibration::read_targets_file;
using demcal::calibration::suite_observable;
using demcal::calibration::SuiteTest;
using demcal::calibration::target_residuals;
using demcal::calibration::MohrCoulombStatus;

namespace {

// A suite result built by hand: envelopes, spreads and two seeds at 10 and 40 MPa.
BiaxialSuiteResult hand_result() {
  BiaxialSuiteResult r;
  r.pooled.peak.status = MohrCoulombStatus::kSuccess;
  r.pooled.peak.cohesion = 10.7e6;
  r.pooled.peak.friction_angle_deg = 18.3;
  r.pooled.residual.status = MohrCoulombStatus::kTooFewPoints;  // failed fit
  r.youngs_modulus.mean = 0.8e9;
  r.poisson_ratio.mean = 0.41;
  for (uint64_t seed : {1, 2})
    for (double p : {10e6, 40e6}) {
      SuiteTest t;
      t.seed = seed;
      t.confining_pressure = p;
      t.result.summary.termination = demcal::biaxial::BiaxialSummary::kConverged;
      t.result.peak_deviator = p * 3.0 + (seed == 1 ? 1e6 : 3e6);
      r.tests.push_back(t);
    }
  return r;
}

}  // namespace

TEST_CASE("data/targets/li2022.toml holds the mission's targets", "[calibration]") {
  const auto t = read_targets_file(DEMCAL_SOURCE_DIR "/data/targets/li2022.toml");
  CHECK(t.name == "li2022");
  REQUIRE(t.targets.size() == 2);
  CHECK(t.targets[0].observable == "cohesion");
  CHECK(t.targets[0].value == 10.5e6);
  CHECK(t.targets[0].tolerance == 0.1e6);
  CHECK(t.targets[1].observable == "friction_angle_deg");
  CHECK(t.targets[1].value == 18.6);
  CHECK(t.targets[1].tolerance == 0.1);
  CHECK(t.targets[1].weight == 1.0);
}

TEST_CASE("observables of a suite result and the residuals of targets", "[calibration]") {
  const BiaxialSuiteResult r = hand_result();
  CHECK(suite_observable(r, "cohesion") == 10.7e6);
  CHECK(suite_observable(r, "friction_angle_deg") == 18.3);
  CHECK(std::isnan(suite_observable(r, "residual_cohesion")));  // the fit failed
  CHECK(suite_observable(r, "youngs_modulus") == 0.8e9);
  CHECK(suite_observable(r, "poisson_ratio") == 0.41);
  CHECK(suite_observable(r, "peak_deviator_10MPa") == Approx(32e6).epsilon(1e-15));
  CHECK(suite_observable(r, "peak_deviator_40MPa") == Approx(122e6).epsilon(1e-15));
  CHECK(std::isnan(suite_observable(r, "peak_deviator_20MPa")));  // not in the suite
  std::string unit;
  CHECK(is_observable("peak_deviator_2.5MPa", &unit));
  CHECK(unit == "Pa");
  CHECK(is_observable("friction_angle_deg", &unit));
  CHECK(unit == "deg");
  CHECK_FALSE(is_observable("peak_deviator_MPa"));
  CHECK_FALSE(is_observable("peak_deviator_-5MPa"));
  CHECK_FALSE(is_observable("cohesion_MPa"));

  const auto targets = read_targets_file(DEMCAL_SOURCE_DIR "/data/targets/li2022.toml");
  const auto res = target_residuals(targets, r);
  REQUIRE(res.size() == 2);
  CHECK(res[0] == Approx(2.0).epsilon(1e-12));   // (10.7 - 10.5) / 0.1
  CHECK(res[1] == Approx(-3.0).epsilon(1e-12));  // (18.3 - 18.6) / 0.1
}

TEST_CASE("target files are read strictly: file, key and problem in the message", "[calibration]") {
  using demcal::scene::ConfigError;
  const std::string ok = "[[target]]\nobservable = \"cohesion\"\nvalue = 1e7\ntolerance = 1e5\n";
  CHECK(parse_targets(ok, "t.toml").targets.size() == 1);
  CHECK_THROWS_WITH(parse_targets(ok + "weigth = 2.0\n", "t.toml"),
                    Catch::Contains("t.toml") && Catch::Contains("weigth"));
  CHECK_THROWS_WITH(parse_targets("[[target]]\nobservable = \"cohesion_MPa\"\nvalue = 1\ntolerance = 1\n", "t.toml"),
                    Catch::Contains("target[0].observable") && Catch::Contains("not an observable"));
  CHECK_THROWS_WITH(parse_targets("[[target]]\nobservable = \"cohesion\"\nvalue = 1\ntolerance = 0\n", "t.toml"),
                    Catch::Contains("target[0].tolerance") && Catch::Contains("> 0"));
  CHECK_THROWS_WITH(parse_targets("[[target]]\nobservable = \"cohesion\"\ntolerance = 1\n", "t.toml"),
                    Catch::Contains("target[0].value"));
  CHECK_THROWS_WITH(parse_targets("name = \"x\"\n", "t.toml"), Catch::Contains("at least one [[target]]"));
  CHECK_THROWS_WITH(parse_targets(ok + "[[target]]\nobservable = \"cohesion\"\nvalue = 1\ntolerance = 1\n", "t.toml"),
                    Catch::Contains("listed twice"));
  CHECK_THROWS_AS(read_targets_file("/nonexistent/targets.toml"), ConfigError);
}
