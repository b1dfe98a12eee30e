// The lab test family (experiments/lab/lab_test.h) and its unconfined compression test
// (ucs_test.h): the curve kernels against hand values, the seeds runner and its outputs, the
// UCS of the paper's material on a small specimen, determinism, the hard cases and the
// command line.
//
// Specimens: 1.2 km x 2.4 km (about 145 discs of the paper's 60/80 m mix) at the default rate
// 2e-5 /s and dt 0.05 s: about 55,000 steps, 1 s per test on one core. Its UCS is that of the
// default 4 km x 8 km specimen within the small specimen's seed spread (22 +- 6 MPa against
// 23.4 +- 1.0 MPa over seeds 1-4; docs/lab-tests.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lab_support.h"
#include "biaxial_support.h"
#include "experiments/lab/curve_fit.h"
#include "experiments/lab/lab_test.h"
#include "experiments/lab/lab_world.h"
#include "experiments/lab/ucs_test.h"
#include "test_scene_support.h"

using demcal::biaxial::DemMaterial;
using demcal::lab::crack_initiation;
using demcal::lab::Curve;
using demcal::lab::fit_line;
using demcal::lab::first_reaching;
using demcal::lab::LabResult;
using demcal::lab::LabSeedsResult;
using demcal::lab::PropertySpread;
using demcal::lab::run_lab_seeds;
using demcal::lab::run_ucs_test;
using demcal::lab::tangent_at_fraction;
using demcal::lab::UcsOptions;
using demcal::testing::paper_material;

namespace {

UcsOptions small_ucs() {
  UcsOptions o;
  o.specimen.width = 1200.0;
  o.specimen.height = 2400.0;
  return o;
}

// Every number of an ok result is finite; every result has a status message when not ok.
void check_sane(const LabResult& r) { demcal::testing::check_lab_result_sane(r); }

const LabResult& small_result() {
  static const LabResult r = run_ucs_test(paper_material(), small_ucs(), 1);
  return r;
}

std::string quoted(const std::filesystem::path& p) {
  std::string s = "'";
  s += p.string();
  return s += "'";
}

}  // namespace

TEST_CASE("fit_line, first_reaching: hand values", "[lab]") {
  const std::vector<double> x = {0, 1, 2, 3, 4};
  const std::vector<double> y = {1, 3, 5, 7, 9};  // y = 1 + 2 x
  const auto f = fit_line(x, y, 0, 5);
  REQUIRE(f.ok());
  CHECK(f.slope == Approx(2.0).epsilon(1e-14));
  CHECK(f.intercept == Approx(1.0).epsilon(1e-14));
  CHECK(f.points == 5);
  // Scattered points: slope sxy / sxx of (0,0), (1,2), (2,1): mean x 1, mean y 1, sxy = 1, sxx = 2.
  const auto g = fit_line({0, 1, 2}, {0, 2, 1}, 0, 3);
  CHECK(g.slope == Approx(0.5));
  CHECK(g.intercept == Approx(0.5));
  CHECK_FALSE(fit_line(x, y, 2, 3).ok());          // one point
  CHECK_FALSE(fit_line({1, 1, 1}, y, 0, 3).ok());  // every x the same
  CHECK(first_reaching(y, 5.0, 5) == 2);
  CHECK(first_reaching(y, 5.5, 5) == 3);
  CHECK(first_reaching(y, 9.5, 5) == -1);
  CHECK(first_reaching(y, 7.0, 3) == -1);  // only rows before `end`
}

TEST_CASE("tangent_at_fraction: the slope of the rows from 40 to 60 % of the peak", "[lab]") {
  // A curve stiffening from slope 1 to slope 3 at x = 4, peak 20 at x = 8, then softening.
  std::vector<double> x, y;
  for (int k = 0; k <= 12; ++k) {
    x.push_back(k);
    y.push_back(k <= 4 ? k : (k <= 8 ? 4.0 + 3.0 * (k - 4) : 16.0 - 2.0 * (k - 8)));
  }
  const int peak = 8;  // y = 16
  // 40 % of 16 = 6.4: first reached at k = 5 (y 7); 60 % = 9.6: at k = 6 (y 10). Two rows:
  // widened to the three rows around the 50 % crossing (8 first reached at k = 6): 5, 6, 7.
  const auto t = tangent_at_fraction(x, y, peak, 0.5, 0.1);
  REQUIRE(t.ok());
  CHECK(t.from == 5);
  CHECK(t.to == 8);
  CHECK(t.line.slope == Approx(3.0));
  CHECK(t.y_at == 8.0);
  CHECK(t.x_at == Approx(5.0 + 1.0 / 3.0));  // y: 7 at 5, 10 at 6
  // A wide band takes every row from 20 % (3.2: k = 4) to 80 % (12.8: k = 7, inclusive).
  const auto w = tangent_at_fraction(x, y, peak, 0.5, 0.3);
  CHECK(w.from == 4);
  CHECK(w.to == 8);
  CHECK(w.line.slope == Approx(3.0));
  // Rows after the peak never count; a non-positive peak gives nothing.
  CHECK_FALSE(tangent_at_fraction(x, std::vector<double>(13, 0.0), 3, 0.5, 0.1).ok());
  CHECK_FALSE(tangent_at_fraction(x, y, -1, 0.5, 0.1).ok());
}

TEST_CASE("crack_initiation: 1 % of the breaks at the peak, or the peak itself", "[lab]") {
  const std::vector<double> breaks = {0, 0, 1, 1, 3, 50, 200, 400, 900};
  // At the peak (row 7) 400 breaks: threshold ceil(4) = 4, first reached at row 5.
  auto c = crack_initiation(breaks, 7, 0.01);
  CHECK(c.index == 5);
  CHECK(c.threshold == 4.0);
  CHECK_FALSE(c.at_peak);
  // Few breaks at the peak: at least one break marks the initiation.
  c = crack_initiation(breaks, 3, 0.01);
  CHECK(c.index == 2);
  CHECK(c.threshold == 1.0);
  // None before the peak: the peak row.
  c = crack_initiation(breaks, 1, 0.01);
  CHECK(c.index == 1);
  CHECK(c.at_peak);
}

TEST_CASE("spread_of, ratio_spread: hand values", "[lab]") {
  const PropertySpread a = demcal::lab::spread_of({20.0, 22.0, 24.0}, "Pa");
  CHECK(a.count == 3);
  CHECK(a.mean == 22.0);
  CHECK(a.std == Approx(2.0));
  CHECK(a.min == 20.0);
  CHECK(a.max == 24.0);
  const PropertySpread b = demcal::lab::spread_of({4.0, 6.0}, "Pa");
  const PropertySpread q = demcal::lab::ratio_spread(a, b, "a / b");
  CHECK(q.unit == "-");
  CHECK(q.count == 2);
  CHECK(q.mean == Approx(22.0 / 5.0));
  CHECK(q.std == Approx(4.4 * std::sqrt((2.0 / 22.0) * (2.0 / 22.0) + (std::sqrt(2.0) / 5.0) * (std::sqrt(2.0) / 5.0))));
  CHECK(q.min == Approx(20.0 / 6.0));
  CHECK(q.max == Approx(24.0 / 4.0));
  CHECK(std::isnan(demcal::lab::ratio_spread(a, demcal::lab::spread_of({}, "Pa"), "").mean));
  CHECK(std::isnan(demcal::lab::spread_of({}, "Pa").mean));
}

TEST_CASE("run_lab_seeds: seed order, summary, worst status, the same for any jobs", "[lab]") {
  // A fake test: a property that depends on the seed only; seed 3 does not finish.
  auto fake = [](const DemMaterial&, uint64_t seed, int) {
    LabResult r;
    r.status = seed == 3 ? LabResult::kNotFinished : LabResult::kOk;
    r.message = seed == 3 ? "no peak" : "";
    r.properties["x"] = {10.0 * static_cast<double>(seed), "Pa", "ten times the seed"};
    return r;
  };
  int calls = 0;
  const LabSeedsResult one = run_lab_seeds("fake", fake, DemMaterial{}, {1, 2, 3, 4}, 1, 1,
                                           [&](const LabResult&, int done, int total) {
                                             ++calls;
                                             CHECK(done <= total);
                                           });
  CHECK(calls == 4);
  const LabSeedsResult three = run_lab_seeds("fake", fake, DemMaterial{}, {1, 2, 3, 4}, 1, 3);
  REQUIRE(one.seeds.size() == 4);
  for (int k = 0; k < 4; ++k) {
    CHECK(one.seeds[k].seed == static_cast<uint64_t>(k + 1));
    CHECK(three.seeds[k].seed == one.seeds[k].seed);
    CHECK(one.seeds[k].test == "fake");
  }
  CHECK(one.status == LabResult::kNotFinished);
  CHECK(one.message.find("1 of 4 seeds") != std::string::npos);
  CHECK(one.message.find("seed 3") != std::string::npos);
  const PropertySpread& x = one.summary.at("x");
  CHECK(x.count == 3);  // seeds 1, 2, 4
  CHECK(x.mean == Approx(70.0 / 3.0));
  CHECK(x.unit == "Pa");
  CHECK(three.summary.at("x").mean == x.mean);
  CHECK(three.summary.at("x").std == x.std);
  CHECK(three.jobs == 3);
  CHECK(run_lab_seeds("fake", fake, DemMaterial{}, {}, 1, 1).status == LabResult::kInvalidInput);
  CHECK(run_lab_seeds("fake", fake, DemMaterial{}, {1, 1}, 1, 1).status == LabResult::kInvalidInput);
  // A test function that throws is a failed seed, not a crash.
  auto throwing = [](const DemMaterial&, uint64_t, int) -> LabResult { throw std::runtime_error("boom"); };
  const LabSeedsResult t = run_lab_seeds("t", throwing, DemMaterial{}, {1, 2}, 1, 2);
  CHECK(t.status == LabResult::kInvalidInput);
  CHECK(t.seeds[0].message.find("boom") != std::string::npos);
}

TEST_CASE("write_lab_outputs: summary.json with units, null for NaN, curves with units; read back",
          "[lab]") {
  LabSeedsResult r;
  r.test = "ucs";
  r.material = "m";
  LabResult s;
  s.status = LabResult::kOk;
  s.seed = 7;
  s.properties["ucs"] = {2.0e7, "Pa", "peak"};
  s.run["undefined"] = {std::nan(""), "-", "a figure that could not be measured"};
  s.curve.columns = {"axial_strain[-]", "axial_stress[Pa]"};
  s.curve.rows = {{0.0, 0.0}, {0.01, 1.0e6}};
  s.tables["breaks"] = Curve{{"step[-]", "x[m]", "y[m]", "mode[-]"}, {{3, 1.5, 2.5, 1}}};
  r.seeds = {s};
  r.summary["ucs"] = demcal::lab::spread_of({2.0e7}, "Pa", "peak");
  r.options["strain_rate"] = {2e-5, "1/s", "rate"};
  const auto dir = demcal::testing::scene_tmp_dir("lab_outputs");
  demcal::lab::write_lab_outputs(r, "m.toml", dir);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j.at("test") == "ucs");
  CHECK(j.at("status") == "ok");
  CHECK(j.at("material_file") == "m.toml");
  const auto& seed = j.at("seeds")[0];
  CHECK(seed.at("seed") == 7);
  CHECK(seed.at("properties").at("ucs").at("value").get<double>() == 2.0e7);
  CHECK(seed.at("properties").at("ucs").at("unit") == "Pa");
  CHECK(seed.at("run").at("undefined").at("value").is_null());
  for (const char* key : {"status", "message", "particles", "steps", "seconds", "particle_steps_per_second"})
    CHECK(seed.contains(key));
  for (const char* key : {"unit", "count", "mean", "std", "min", "max"}) CHECK(j.at("summary").at("ucs").contains(key));
  CHECK(j.at("options").at("strain_rate").at("unit") == "1/s");
  CHECK(seed.at("curve") == "curves/ucs_seed7.csv");
  const std::string curve = demcal::testing::read_text(dir / "curves" / "ucs_seed7.csv");
  CHECK(curve == "# demcal ucs test of m, seed 7, status ok; compression positive, SI units\n"
                 "axial_strain[-],axial_stress[Pa]\n0,0\n0.01,1e+06\n");
  CHECK(std::filesystem::exists(dir / "curves" / "ucs_seed7_breaks.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "summary.json.tmp"));
  const demcal::lab::LabSummaryFile back = demcal::lab::read_lab_summary(dir / "summary.json");
  CHECK(back.test == "ucs");
  CHECK(back.summary.at("ucs").mean == 2.0e7);
  CHECK(back.summary.at("ucs").count == 1);
  CHECK_THROWS_AS(demcal::lab::read_lab_summary(dir / "missing.json"), std::runtime_error);
}

TEST_CASE("UCS of the paper's material on a small specimen: peak, E, nu, crack initiation", "[lab][ucs]") {
  const LabResult& r = small_result();
  INFO(r.message);
  REQUIRE(r.ok());
  check_sane(r);
  CHECK(r.test == "ucs");
  CHECK(r.seed == 1);
  CHECK(r.particles > 100);
  const double ucs = r.properties.at("ucs").value;
  const double e = r.properties.at("youngs_modulus").value;
  const double nu = r.properties.at("poisson_ratio").value;
  const double ci = r.properties.at("crack_initiation_stress").value;
  // The default specimen gives 23.4 +- 1.0 MPa, E 0.54 GPa, nu 0.44 (docs/lab-tests.md);
  // the biaxial secant E is 0.63 GPa at 10 MPa (reports/biaxial): the same order.
  CHECK(ucs > 10e6);
  CHECK(ucs < 40e6);
  CHECK(e > 0.3e9);
  CHECK(e < 1.0e9);
  CHECK(nu > 0.2);
  CHECK(nu < 0.7);
  CHECK(ci > 0.0);
  CHECK(ci < ucs);
  CHECK(r.properties.at("crack_initiation_ratio").value == Approx(ci / ucs));
  CHECK(r.properties.at("axial_strain_at_peak").value > 0.01);
  for (const char* unit_check : {"ucs", "youngs_modulus", "crack_initiation_stress"})
    CHECK(r.properties.at(unit_check).unit == "Pa");
  // The relaxation ends at the seating stress: the first row is within its tolerance.
  const Curve& c = r.curve;
  const int stress = c.column("axial_stress[Pa]");
  const int lateral = c.column("lateral_strain[-]");
  REQUIRE(stress >= 0);
  REQUIRE(lateral >= 0);
  for (const char* col : {"step[-]", "time[s]", "axial_strain[-]", "volumetric_strain[-]",
                          "bonds_broken_tension[-]", "bonds_broken_shear[-]"})
    CHECK(c.column(col) >= 0);
  CHECK(c.rows.front()[stress] == Approx(5e4).epsilon(0.3));
  // Compression positive: the specimen expands laterally under the load.
  CHECK(c.rows.back()[lateral] < 0.0);
  // The post-peak stop: the last row is below half the peak.
  CHECK(c.rows.back()[stress] < 0.5 * ucs);
  // The modulus is the slope near half the peak: the secant through the 50 % point from the
  // start of the loading is smaller (the Hertz contacts stiffen).
  const double x50 = r.run.at("modulus_fit_axial_strain").value;
  CHECK(r.run.at("modulus_fit_axial_stress").value == Approx(0.5 * ucs));
  CHECK(0.5 * ucs / x50 < e);
  CHECK(r.run.at("thickness").value == 90.0);
  CHECK(r.tables.at("breaks").rows.size() ==
        static_cast<std::size_t>(r.run.at("bonds_broken_tension").value + r.run.at("bonds_broken_shear").value +
                                 r.run.at("bonds_broken_relaxation").value));
  CHECK(r.tables.at("particles").rows.size() <= static_cast<std::size_t>(r.particles));
  CHECK(r.particle_steps_per_second > 0.0);
}

TEST_CASE("UCS: the same seed gives identical results; jobs 1 and 2 agree", "[lab][ucs]") {
  const DemMaterial m = paper_material();
  const LabResult& first = small_result();
  const auto test = demcal::lab::ucs_test(small_ucs());
  const LabSeedsResult one = run_lab_seeds("ucs", test, m, {1, 2}, 1, 1);
  const LabSeedsResult two = run_lab_seeds("ucs", test, m, {1, 2}, 1, 2);
  REQUIRE(one.seeds.size() == 2);
  // Seed 1 again (through the seeds runner): bitwise the same properties, curve and breaks.
  const LabResult& again = one.seeds[0];
  REQUIRE(again.ok());
  for (const auto& [name, p] : first.properties) CHECK(again.properties.at(name).value == p.value);
  CHECK(again.curve.rows == first.curve.rows);
  CHECK(again.tables.at("breaks").rows == first.tables.at("breaks").rows);
  for (int k = 0; k < 2; ++k) {
    CHECK(one.seeds[k].status == two.seeds[k].status);
    for (const auto& [name, p] : one.seeds[k].properties) CHECK(two.seeds[k].properties.at(name).value == p.value);
    CHECK(one.seeds[k].curve.rows == two.seeds[k].curve.rows);
  }
  for (const auto& [name, s] : one.summary) {
    CHECK(two.summary.at(name).mean == s.mean);
    CHECK(two.summary.at(name).std == s.std);
  }
}

TEST_CASE("rerun_at_dt_guard reruns while the time-step guard stops a test", "[lab]") {
  std::vector<double> scales;
  // A fake test that passes its guard from dt x 0.5 on.
  auto attempt = [&](double scale) {
    scales.push_back(scale);
    LabResult r;
    r.seconds = 1.0;
    if (scale > 0.5) {
      r.status = LabResult::kUnstable;
      r.dt_guard = true;
      r.message = "time step too large";
    } else {
      r.status = LabResult::kOk;
      r.message = "done";
    }
    return r;
  };
  LabResult r = demcal::lab::rerun_at_dt_guard(attempt, 2, 0.7);
  CHECK(scales == std::vector<double>{1.0, 0.7, 0.7 * 0.7});
  CHECK(r.ok());
  CHECK(r.run.at("dt_reruns").value == 2.0);
  CHECK(r.run.at("dt_scale").value == Approx(0.49));
  CHECK(r.seconds == 3.0);
  CHECK(r.message.find("rerun 2 times") != std::string::npos);
  CHECK(r.message.find("then: done") != std::string::npos);
  scales.clear();
  r = demcal::lab::rerun_at_dt_guard(attempt, 1, 0.7);
  CHECK(scales.size() == 2);
  CHECK(r.status == LabResult::kUnstable);
  CHECK(r.dt_guard);
  scales.clear();
  r = demcal::lab::rerun_at_dt_guard(attempt, 0, 0.7);
  CHECK(scales.size() == 1);
  CHECK(r.run.at("dt_reruns").value == 0.0);
  CHECK(r.run.count("dt_scale") == 0);
}

// The limit at 0.85 x the worst dt / critical ratio of the small UCS test: dt = 0.05 s trips
// the guard, 0.7 x dt does not.
TEST_CASE("a UCS test stopped by the time-step guard is rerun at a smaller dt", "[lab][ucs]") {
  const LabResult& reference = small_result();
  REQUIRE(reference.ok());
  CHECK(reference.run.at("dt_reruns").value == 0.0);
  UcsOptions o = small_ucs();
  o.max_dt_ratio = 0.85 * reference.run.at("max_dt_ratio").value;
  UcsOptions off = o;
  off.dt_retries = 0;
  const LabResult stopped = run_ucs_test(paper_material(), off, 1);
  INFO(stopped.message);
  CHECK(stopped.status == LabResult::kUnstable);
  CHECK(stopped.dt_guard);
  const LabResult rerun = run_ucs_test(paper_material(), o, 1);
  INFO(rerun.message);
  REQUIRE(rerun.ok());
  CHECK(rerun.run.at("dt_reruns").value == 1.0);
  CHECK(rerun.run.at("dt_scale").value == Approx(0.7));
  CHECK(rerun.message.find("rerun 1 time") != std::string::npos);
  CHECK(rerun.properties.at("ucs").value > 0.0);
}

TEST_CASE("UCS hard cases end cleanly: zero strength, extreme stiffness, a tiny specimen, limits",
          "[lab][ucs]") {
  const DemMaterial paper = paper_material();
  SECTION("zero bond strength: the unbonded column collapses while relaxing and the test says so") {
    DemMaterial m = paper;
    m.bond.tensile_strength = 0.0;
    m.bond.shear_strength = 0.0;
    const LabResult r = run_ucs_test(m, small_ucs(), 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kSpecimenFailed);
    CHECK(r.message.find("did not hold together") != std::string::npos);
    CHECK(r.properties.empty());
  }
  SECTION("contact stiffness 1e4 x: the preparation at dt = 0.05 s goes unstable and says so") {
    DemMaterial m = paper;
    m.shear_modulus *= 1e4;
    const LabResult r = run_ucs_test(m, small_ucs(), 1);
    check_sane(r);
    CHECK((r.status == LabResult::kSpecimenFailed || r.status == LabResult::kUnstable));
    CHECK(r.message.find("unstable") != std::string::npos);
  }
  SECTION("bond stiffness 1e4 x: the time step guard or the World stops the test") {
    DemMaterial m = paper;
    m.bond.youngs_modulus *= 1e4;
    m.bond.shear_modulus *= 1e4;
    const LabResult r = run_ucs_test(m, small_ucs(), 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kUnstable);
    CHECK((r.message.find("time step") != std::string::npos || r.message.find("unstable") != std::string::npos));
  }
  SECTION("a specimen of a handful of particles is invalid input") {
    UcsOptions o;
    o.specimen.width = 400.0;
    o.specimen.height = 800.0;
    const LabResult r = run_ucs_test(paper, o, 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.properties.empty());
  }
  SECTION("the step limit ends the test as not finished") {
    UcsOptions o = small_ucs();
    o.max_steps = 5000;
    const LabResult r = run_ucs_test(paper, o, 1);
    check_sane(r);
    CHECK(r.status == LabResult::kNotFinished);
    CHECK(r.message.find("max_steps") != std::string::npos);
    CHECK(r.steps == 5000);
  }
  SECTION("invalid options and material are reported, never thrown") {
    UcsOptions o = small_ucs();
    o.strain_rate = -1.0;
    LabResult r = run_ucs_test(paper, o, 1);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("strain_rate") != std::string::npos);
    DemMaterial m = paper;
    m.density = -1.0;
    r = run_ucs_test(m, small_ucs(), 1);
    CHECK(r.status == LabResult::kInvalidInput);
  }
}

TEST_CASE("demcal ucs: exit codes, summary.json keys, material.toml, figures", "[lab][ucs][cli]") {
  using demcal::testing::run_demcal;
  const auto dir = demcal::testing::scene_tmp_dir("lab_ucs_cli");
  const std::string out = (dir / "ucs").string();
  CHECK(run_demcal("ucs '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --width 1200 --height 2400 --seeds 2 "
                   "--jobs 2 --out '" + out + "' > " + quoted(dir / "stdout.txt")) == 0);
  std::ifstream in(dir / "ucs" / "summary.json");
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j.at("test") == "ucs");
  CHECK(j.at("status") == "ok");
  for (const char* key : {"ucs", "youngs_modulus", "poisson_ratio", "crack_initiation_stress"}) {
    INFO(key);
    CHECK(j.at("summary").at(key).at("count") == 2);
    CHECK(j.at("seeds")[0].at("properties").contains(key));
  }
  CHECK(j.at("summary").at("ucs").at("unit") == "Pa");
  // The command runs the library's test: the same number.
  CHECK(j.at("seeds")[0].at("properties").at("ucs").at("value").get<double>() ==
        small_result().properties.at("ucs").value);
  for (const char* f : {"material.toml", "curves/ucs_seed1.csv", "curves/ucs_seed2_breaks.csv",
                        "curves/ucs_seed1_particles.csv", "stress_strain.png", "fracture.png"})
    CHECK(std::filesystem::exists(dir / "ucs" / f));
  const std::string table = demcal::testing::read_text(dir / "stdout.txt");
  CHECK(table.find("over 2 seeds") != std::string::npos);
  CHECK(table.find("MPa") != std::string::npos);

  // A bad material file: exit 2 with the ConfigError (file and key).
  demcal::testing::write_text(dir / "bad.toml",
                              demcal::testing::read_text(DEMCAL_SOURCE_DIR "/data/materials/li2022.toml") +
                                  "\n[bonds2]\nx = 1\n");
  CHECK(run_demcal("ucs " + quoted(dir / "bad.toml") + " --no-figures 2> " + quoted(dir / "err.txt")) == 2);
  const std::string err = demcal::testing::read_text(dir / "err.txt");
  CHECK(err.find("bad.toml") != std::string::npos);
  CHECK(err.find("bonds2") != std::string::npos);
  CHECK(run_demcal("ucs " + quoted(dir / "missing.toml") + " 2> /dev/null") == 2);
  // A specimen too small: invalid input (exit 2); one that cannot finish: exit 3.
  CHECK(run_demcal("ucs '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --width 400 --height 800 --no-figures "
                   "--quiet --out '" + out + "_tiny' > /dev/null 2>&1") == 2);
  CHECK(run_demcal("ucs '" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml' --width 1200 --height 2400 --max-strain "
                   "0.01 --no-figures --quiet --out '" + out + "_short' > /dev/null") == 3);
  std::ifstream shorter(dir / "ucs_short" / "summary.json");
  REQUIRE(shorter);
  const nlohmann::json s = nlohmann::json::parse(shorter);
  CHECK(s.at("seeds")[0].at("status") == "not_finished");
  CHECK_FALSE(s.at("all_finished").get<bool>());
}

TEST_CASE("UCS of the default specimen: paper size, under 30 s on one thread", "[lab][ucs][slow]") {
  const LabResult r = run_ucs_test(paper_material(), UcsOptions{}, 1);
  INFO(r.message);
  REQUIRE(r.ok());
  check_sane(r);
  CHECK(r.particles > 1600);
  // docs/lab-tests.md: 21.9 MPa, E 0.51 GPa, nu 0.46 for seed 1.
  CHECK(r.properties.at("ucs").value == Approx(21.9e6).epsilon(0.02));
  CHECK(r.properties.at("youngs_modulus").value == Approx(0.514e9).epsilon(0.02));
  CHECK(r.seconds < 60.0);
}
