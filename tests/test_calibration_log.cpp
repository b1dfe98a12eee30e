// The evaluation log of a campaign (calibration/evaluation_log.h): rows read back bit for bit,
// repeated points found, a half-written last line dropped, a foreign log refused.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "calibration/evaluation_log.h"
#include "test_scene_support.h"

using demcal::calibration::EvaluationLog;
using demcal::calibration::EvaluationRecord;
using demcal::calibration::LogColumn;

namespace {

const std::vector<LogColumn> kParameters = {{"bonds.tensile_strength", "Pa"}, {"contact.friction", "-"}};
const std::vector<LogColumn> kObservables = {{"cohesion", "Pa"}, {"friction_angle_deg", "deg"}};

EvaluationRecord record(double t, double mu, double c, double phi) {
  EvaluationRecord r;
  r.status = "ok";
  r.parameters = {t, mu};
  r.observables = {c, phi};
  r.residuals = {(c - 10.5e6) / 0.1e6, (phi - 18.6) / 0.1};
  r.objective = r.residuals[0] * r.residuals[0] + r.residuals[1] * r.residuals[1];
  r.wall_time_s = 12.25;
  r.message = "reached axial strain 0.2, all converged";
  return r;
}

}  // namespace

TEST_CASE("an evaluation log reads back bit for bit and finds repeated points", "[calibration]") {
  const auto dir = demcal::testing::scene_tmp_dir("eval_log");
  const auto file = dir / "evaluations.csv";
  {
    EvaluationLog log(file, kParameters, kObservables, false, "test campaign");
    log.append(record(1e7 / 3.0, 0.1 + 0.2, 10.27e6, 13.35));
    EvaluationRecord failed = record(2e7, 0.45, std::nan(""), std::nan(""));
    failed.status = "tests_failed";
    failed.objective = std::nan("");
    failed.message = "1 of 5 tests did not converge, first: unstable";
    log.append(failed);
    CHECK(log.records().size() == 2);
    CHECK(log.records()[1].index == 1);
  }
  // A campaign never overwrites another's log.
  CHECK_THROWS_WITH(EvaluationLog(file, kParameters, kObservables, false), Catch::Contains("exists already"));
  EvaluationLog back(file, kParameters, kObservables, true);
  REQUIRE(back.records().size() == 2);
  const EvaluationRecord& a = back.records()[0];
  CHECK(a.parameters[0] == 1e7 / 3.0);  // exact
  CHECK(a.parameters[1] == 0.1 + 0.2);
  CHECK(a.observables[1] == 13.35);
  CHECK(a.objective == record(1e7 / 3.0, 0.1 + 0.2, 10.27e6, 13.35).objective);
  CHECK(a.message == "reached axial strain 0.2; all converged");  // commas replaced
  const EvaluationRecord& b = back.records()[1];
  CHECK(b.status == "tests_failed");
  CHECK(std::isnan(b.observables[0]));
  CHECK(std::isnan(b.objective));
  REQUIRE(back.find({1e7 / 3.0, 0.1 + 0.2}));
  CHECK(back.find({1e7 / 3.0, 0.1 + 0.2})->index == 0);
  CHECK_FALSE(back.find({1e7 / 3.0, 0.3}));  // 0.3 != 0.1 + 0.2 in binary
  // Appending after a resume continues the numbering.
  CHECK(back.append(record(3e7, 0.5, 11e6, 17.0)).index == 2);
}

TEST_CASE("a half-written last line is dropped; a foreign or broken log is refused", "[calibration]") {
  const auto dir = demcal::testing::scene_tmp_dir("eval_log_bad");
  const auto file = dir / "evaluations.csv";
  {
    EvaluationLog log(file, kParameters, kObservables, false);
    log.append(record(1e7, 0.3, 10e6, 14.0));
  }
  {
    std::ofstream out(file, std::ios::app);
    out << "1,ok,2e7,0.4,11e6";  // killed mid-line
  }
  {
    EvaluationLog back(file, kParameters, kObservables, true);
    CHECK(back.records().size() == 1);
  }
  CHECK_THROWS_WITH(EvaluationLog(file, {{"bonds.shear_strength", "Pa"}}, kObservables, true),
                    Catch::Contains("header is not this campaign's"));
  {
    std::ofstream out(file, std::ios::app);
    out << "\n2,ok,1,2\n";
  }
  CHECK_THROWS_WITH(EvaluationLog(file, kParameters, kObservables, true),
                    Catch::Contains("evaluations.csv:") && Catch::Contains("values, the header has"));
}

TEST_CASE("the dt reruns of an evaluation survive the log", "[calibration]") {
  using demcal::calibration::dt_reruns_in_message;
  CHECK(dt_reruns_in_message("") == 0);
  CHECK(dt_reruns_in_message("reached axial strain 0.2") == 0);
  CHECK(dt_reruns_in_message("dt reruns: 3") == 3);
  CHECK(dt_reruns_in_message("1 of 5 tests did not converge; dt reruns: 12") == 12);
  CHECK(dt_reruns_in_message("dt reruns: x") == 0);
  const auto dir = demcal::testing::scene_tmp_dir("eval_log_dt");
  const auto file = dir / "evaluations.csv";
  {
    EvaluationLog log(file, kParameters, kObservables, false);
    EvaluationRecord r = record(1e7, 0.3, 10.4e6, 18.5);
    r.message = "dt reruns: 2";
    r.dt_reruns = 2;
    log.append(r);
  }
  EvaluationLog back(file, kParameters, kObservables, true);
  REQUIRE(back.records().size() == 1);
  CHECK(back.records()[0].dt_reruns == 2);
}
