// The calibration objective (calibration/objective.h): parameters -> material -> suite ->
// residuals, logged; repeated points from the log; failures recorded, not thrown.
#include <cmath>

#include <catch2/catch.hpp>

#include "biaxial_support.h"
#include "calibration/objective.h"
#include "test_scene_support.h"

using namespace demcal::calibration;

namespace {

// Two tiny specimens' worth of suite: seconds.
BiaxialSuiteOptions tiny_suite() {
  BiaxialSuiteOptions o;
  o.confining_pressures = {10e6, 40e6};
  o.seeds = {1};
  o.specimen.width = 1000.0;
  o.specimen.height = 2000.0;
  o.test.strain_rate = 1e-4;
  o.test.max_axial_strain = 0.06;
  o.jobs = 2;
  return o;
}

ParameterSpace space() {
  ParameterSpace s;
  s.parameters = {{"bonds.tensile_strength", 1e6, 1e8, Scaling::kLog},
                  {"contact.poisson_ratio", 0.1, 0.7, Scaling::kLinear}};
  return s;
}

}  // namespace

TEST_CASE("the objective runs the suite of the parameters' material and logs it", "[calibration]") {
  const auto dir = demcal::testing::scene_tmp_dir("objective");
  const auto targets = read_targets_file(DEMCAL_SOURCE_DIR "/data/targets/li2022.toml");
  const auto base = demcal::testing::paper_material();
  SuiteObjective probe(base, space(), targets, tiny_suite(), nullptr);
  EvaluationLog log(dir / "evaluations.csv", probe.parameter_columns(), probe.observable_columns(), false);
  SuiteObjective f(base, space(), targets, tiny_suite(), &log);

  const std::vector<double> x = {2e7, 0.2};
  const Evaluation e = f.evaluate(x);
  INFO(e.record.message);
  REQUIRE(e.ok());
  CHECK_FALSE(e.from_log);
  CHECK(f.simulations_run() == 1);
  // The same numbers as the suite of that material run directly.
  const BiaxialSuiteResult direct = run_biaxial_suite(f.material(x), tiny_suite());
  const auto r = target_residuals(targets, direct);
  CHECK(e.record.residuals == r);
  CHECK(e.record.observables[0] == direct.envelope().cohesion);
  CHECK(e.record.objective == r[0] * r[0] + r[1] * r[1]);
  CHECK(f.material(x).bond.tensile_strength == 2e7);

  // The same point again: from the log, not simulated.
  const Evaluation again = f.evaluate(x);
  CHECK(again.from_log);
  CHECK(f.simulations_run() == 1);
  CHECK(again.record.objective == e.record.objective);

  // A material the parameters make invalid (nu >= 0.5): recorded as failed, nothing run.
  const Evaluation bad = f.evaluate({2e7, 0.6});
  CHECK_FALSE(bad.ok());
  CHECK(bad.record.status == "invalid_material");
  CHECK(bad.record.message.find("poisson") != std::string::npos);
  CHECK(std::isnan(bad.record.objective));
  CHECK(f.simulations_run() == 1);
  CHECK(log.records().size() == 2);

  // A resumed campaign sees both.
  EvaluationLog resumed(dir / "evaluations.csv", probe.parameter_columns(), probe.observable_columns(), true);
  CHECK(resumed.records().size() == 2);
  CHECK(resumed.records()[0].objective == e.record.objective);
}
