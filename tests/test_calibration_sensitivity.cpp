// Sensitivity analysis (calibration/sensitivity.h): the OAT and Morris designs have the shape
// and grid the method defines and repeat per seed; elementary effects of analytic functions
// are exact (linear: mu = mu* = a_j, sigma = 0; a product: sigma > 0; an unused parameter:
// mu* = 0); failures are skipped and counted; duplicates are evaluated once; identifiability
// finds the constrained parameters and the null space; the CSV files carry units, and the plot
// script draws them.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <catch2/catch.hpp>

#include "calibration/sensitivity.h"
#include "test_scene_support.h"

using namespace demcal::calibration;

namespace {

/// A batch of an analytic function of the unit cube; counts points and calls.
struct AnalyticBatch {
  std::function<std::optional<std::vector<double>>(const UnitPoint&)> f;
  int* calls = nullptr;
  int* points = nullptr;
  BatchValues operator()(const std::vector<UnitPoint>& x) const {
    if (calls) ++*calls;
    if (points) *points += static_cast<int>(x.size());
    BatchValues v;
    for (const UnitPoint& u : x) v.push_back(f(u));
    return v;
  }
};

const std::vector<double> kSlopes = {3.0, -2.0, 0.5, 7.25};

std::optional<std::vector<double>> linear(const UnitPoint& u) {
  double y = 1.5;
  for (std::size_t j = 0; j < u.size(); ++j) y += kSlopes[j] * u[j];
  return std::vector<double>{y};
}

bool on_grid(double u, int levels) {
  const double g = u * (levels - 1);
  return u >= 0.0 && u <= 1.0 && std::abs(g - std::round(g)) < 1e-12;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first line that is not a '#' comment.
std::string header_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') return line;
  return "";
}

}  // namespace

TEST_CASE("OAT design: levels x parameters points around the centre, ends included", "[sensitivity]") {
  const UnitPoint centre = {0.5, 0.2, 0.9};
  const OatDesign d = oat_design(centre, 4);
  REQUIRE(d.levels() == 4);
  REQUIRE(d.parameters() == 3);
  REQUIRE(d.points.size() == 12);
  CHECK(d.level_u.front() == 0.0);
  CHECK(d.level_u.back() == 1.0);
  for (int j = 0; j < 3; ++j)
    for (int l = 0; l < 4; ++l) {
      const UnitPoint& p = d.points[d.index(j, l)];
      CHECK(p[j] == Approx(l / 3.0).margin(1e-15));
      for (int i = 0; i < 3; ++i)
        if (i != j) CHECK(p[i] == centre[i]);
    }
  CHECK_THROWS_AS(oat_design(centre, 1), std::invalid_argument);
  CHECK_THROWS_AS(oat_design({0.5, 1.5}, 3), std::invalid_argument);
}

TEST_CASE("Morris trajectories move one coordinate by +-Delta per step on the grid", "[sensitivity]") {
  for (int levels : {2, 4, 6, 5}) {
    SensitivityOptions o;
    o.morris_levels = levels;
    o.trajectories = 20;
    o.seed = 7;
    const int n = 5;
    const MorrisDesign d = morris_design(n, o);
    INFO("levels " << levels);
    const double delta = levels % 2 == 0 ? levels / (2.0 * (levels - 1)) : (levels / 2) / double(levels - 1);
    CHECK(d.delta == Approx(delta).epsilon(1e-15));
    REQUIRE(d.trajectories.size() == 20);
    std::set<double> visited;
    for (const MorrisTrajectory& t : d.trajectories) {
      REQUIRE(t.points.size() == n + 1);
      REQUIRE(t.changed.size() == n);
      CHECK(std::set<int>(t.changed.begin(), t.changed.end()).size() == n);  // a permutation
      for (const UnitPoint& p : t.points)
        for (double u : p) {
          CHECK(on_grid(u, levels));
          visited.insert(u);
        }
      for (int k = 0; k < n; ++k) {
        int moved = 0;
        for (int j = 0; j < n; ++j) {
          const double step = t.points[k + 1][j] - t.points[k][j];
          if (step == 0.0) continue;
          ++moved;
          CHECK(j == t.changed[k]);
          CHECK(std::abs(std::abs(step) - d.delta) < 1e-12);
        }
        CHECK(moved == 1);
      }
    }
    CHECK(static_cast<int>(visited.size()) == levels);  // every level is used
  }
}

TEST_CASE("Morris designs repeat for a seed and differ between seeds", "[sensitivity]") {
  SensitivityOptions o;
  o.trajectories = 6;
  o.seed = 42;
  const auto a = morris_design(4, o).points();
  const auto b = morris_design(4, o).points();
  CHECK(a == b);
  o.seed = 43;
  CHECK(morris_design(4, o).points() != a);
  // The first point of seed 42 is pinned: the draws are explicit, so this holds with every
  // standard library (a change here changes every published design).
  o.seed = 42;
  const MorrisTrajectory first = morris_design(4, o).trajectories[0];
  CHECK(first.points[0] == UnitPoint{0.0, 0.0, 1.0 / 3.0, 0.0});
  CHECK(first.changed == std::vector<int>{0, 3, 1, 2});

  SECTION("Campolongo selection keeps the requested number and spreads them") {
    SensitivityOptions c = o;
    c.candidate_trajectories = 40;
    const MorrisDesign chosen = morris_design(4, c);
    CHECK(chosen.trajectories.size() == 6);
    CHECK(chosen.candidates == 40);
    CHECK(morris_design(4, c).points() == chosen.points());
    // The same 40 candidates, first 6 taken as they come, are less spread.
    SensitivityOptions all = o;
    all.trajectories = 40;
    std::vector<MorrisTrajectory> first_six = morris_design(4, all).trajectories;
    first_six.resize(6);
    CHECK(trajectory_spread(chosen.trajectories) > trajectory_spread(first_six));
  }
}

TEST_CASE("linear outputs: mu = mu* = slope, sigma = 0; OAT and Morris run in one batch each", "[sensitivity]") {
  int calls = 0, points = 0;
  SensitivityOptions o;
  o.trajectories = 8;
  o.oat_levels = 5;
  const SensitivityResult r = run_sensitivity(AnalyticBatch{linear, &calls, &points}, 1, {0.5, 0.5, 0.5, 0.5}, o);
  INFO(r.message);
  REQUIRE(r.status == SensitivityStatus::kSuccess);
  CHECK(calls == 2);
  CHECK(r.design_points == 4 * 5 + 8 * 5);
  CHECK(points == r.evaluations);
  CHECK(r.evaluations < r.design_points);  // the centre is in every OAT sweep: sent once
  CHECK(r.oat_values.size() == r.oat.points.size());
  CHECK(r.morris_values.size() == 8 * 5);
  for (int j = 0; j < 4; ++j) {
    const ElementaryEffects& e = r.statistics.at(j, 0);
    CHECK(std::abs(e.mu - kSlopes[j]) < 1e-12);
    CHECK(std::abs(e.mu_star - std::abs(kSlopes[j])) < 1e-12);
    CHECK(std::abs(e.sigma) < 1e-12);
    CHECK(e.effects == 8);
    CHECK(e.skipped == 0);
    CHECK(e.mu_star_normalised == Approx(e.mu_star / r.output_scales[0]));
  }
  // Values are mapped back in design order.
  for (std::size_t i = 0; i < r.oat.points.size(); ++i) CHECK((*r.oat_values[i])[0] == (*linear(r.oat.points[i]))[0]);
  const auto mp = r.morris.points();
  for (std::size_t i = 0; i < mp.size(); ++i) CHECK((*r.morris_values[i])[0] == (*linear(mp[i]))[0]);

  SECTION("the OAT Jacobian of a linear function is exact") {
    const JacobianEstimate j = jacobian_from_oat(r.oat, r.oat_values, 1, {0.5});
    REQUIRE(j.ok);
    CHECK(j.one_sided == 0);
    for (int p = 0; p < 4; ++p) CHECK(j.jacobian(0, p) == Approx(kSlopes[p] / 0.5));
  }
  SECTION("caller scales replace the standard deviation") {
    SensitivityOptions s = o;
    s.output_scales = {2.0};
    const SensitivityResult t = run_sensitivity(AnalyticBatch{linear}, 1, {0.5, 0.5, 0.5, 0.5}, s);
    CHECK(t.scales_from_caller);
    CHECK(t.statistics.at(0, 0).mu_star_normalised == Approx(1.5));
  }
}

TEST_CASE("interaction gives sigma > 0; an unused parameter has mu* = 0", "[sensitivity]") {
  auto f = [](const UnitPoint& u) {
    return std::optional<std::vector<double>>(std::vector<double>{u[0] * u[1], u[0] + 0.0 * u[2]});
  };
  SensitivityOptions o;
  o.trajectories = 10;
  o.seed = 3;
  const SensitivityResult r = run_sensitivity(AnalyticBatch{f}, 2, {0.5, 0.5, 0.5}, o);
  REQUIRE(r.ok());
  CHECK(r.statistics.at(0, 0).sigma > 0.0);
  CHECK(r.statistics.at(1, 0).sigma > 0.0);
  CHECK(r.statistics.at(2, 0).mu_star == 0.0);
  CHECK(r.statistics.at(2, 0).mu_star_normalised == 0.0);
  CHECK(r.statistics.at(1, 1).mu_star == 0.0);
  CHECK(r.statistics.at(0, 1).mu_star == Approx(1.0));
  CHECK(r.BriefReport().find("partial") == std::string::npos);
}

TEST_CASE("failed evaluations are skipped and counted; a malformed batch is reported", "[sensitivity]") {
  // Fails where u1 > 0.6; the second output is NaN where u0 is at the top of the grid.
  auto f = [](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[1] > 0.6) return std::nullopt;
    return std::vector<double>{2.0 * u[0] + u[1], u[0] == 1.0 ? std::nan("") : 1.0};
  };
  SensitivityOptions o;
  o.trajectories = 12;
  const SensitivityResult r = run_sensitivity(AnalyticBatch{f}, 2, {0.5, 0.5}, o);
  INFO(r.message);
  REQUIRE(r.status == SensitivityStatus::kPartial);
  CHECK(r.failed_evaluations > 0);
  CHECK(r.oat_failures == 2);  // u1 = 0.75 and 1 of the five levels
  int expected_skipped = 0, steps = 0;
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 2; ++k) {
      ++steps;
      const UnitPoint& a = r.morris.trajectories[t].points[k];
      const UnitPoint& b = r.morris.trajectories[t].points[k + 1];
      if (a[1] > 0.6 || b[1] > 0.6) ++expected_skipped;
    }
  REQUIRE(expected_skipped > 0);
  const ElementaryEffects& e0 = r.statistics.at(0, 0);
  const ElementaryEffects& e1 = r.statistics.at(1, 0);
  CHECK(e0.skipped + e1.skipped == expected_skipped);
  CHECK(e0.effects + e0.skipped == 12);
  CHECK(e0.effects + e1.effects + expected_skipped == steps);
  if (e0.effects > 0) CHECK(e0.mu == Approx(2.0));
  CHECK(r.statistics.at(0, 1).skipped >= e0.skipped);  // NaN output: that output only

  SECTION("every evaluation failed") {
    auto none = [](const UnitPoint&) -> std::optional<std::vector<double>> { return std::nullopt; };
    const SensitivityResult n = run_sensitivity(AnalyticBatch{none}, 1, {0.5, 0.5}, o);
    CHECK(n.status == SensitivityStatus::kFailed);
    CHECK(std::isnan(n.statistics.at(0, 0).mu_star));
    CHECK(n.statistics.at(0, 0).skipped == 12);
  }
  SECTION("wrong answer size and wrong vector length") {
    UnitBatch short_answer = [](const std::vector<UnitPoint>& x) { return BatchValues(x.size() - 1); };
    const SensitivityResult s = run_sensitivity(short_answer, 1, {0.5, 0.5}, o);
    CHECK(s.status == SensitivityStatus::kFailed);
    CHECK(s.message.find("returned") != std::string::npos);
    auto wrong_length = [](const UnitPoint& u) {
      return std::optional<std::vector<double>>(std::vector<double>{u[0]});
    };
    const SensitivityResult w = run_sensitivity(AnalyticBatch{wrong_length}, 2, {0.5, 0.5}, o);
    CHECK(w.status == SensitivityStatus::kFailed);
    CHECK(w.message.find("wrong length") != std::string::npos);
  }
  SECTION("invalid options are reported, not thrown") {
    SensitivityOptions bad = o;
    bad.candidate_trajectories = 3;
    std::string why;
    CHECK_FALSE(bad.IsValid(&why));
    CHECK(why.find("candidate_trajectories") != std::string::npos);
    CHECK(run_sensitivity(AnalyticBatch{f}, 2, {0.5, 0.5}, bad).status == SensitivityStatus::kFailed);
    CHECK(run_sensitivity(AnalyticBatch{f}, 2, {0.5, 1.2}, o).status == SensitivityStatus::kFailed);
    bad = o;
    bad.output_scales = {1.0};
    CHECK(run_sensitivity(AnalyticBatch{f}, 2, {0.5, 0.5}, bad).message.find("output_scales") != std::string::npos);
  }
}

TEST_CASE("OAT Jacobian falls back to one-sided differences", "[sensitivity]") {
  // Fails at u0 > 0.6: with 5 levels and centre 0.5 the level above (0.75) is missing.
  auto f = [](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[0] > 0.6) return std::nullopt;
    return std::vector<double>{4.0 * u[0] - u[1]};
  };
  SensitivityOptions o;
  o.run_morris = false;
  const SensitivityResult r = run_sensitivity(AnalyticBatch{f}, 1, {0.5, 0.5}, o);
  const JacobianEstimate j = jacobian_from_oat(r.oat, r.oat_values, 1);
  REQUIRE(j.ok);
  CHECK(j.one_sided == 1);
  CHECK(j.jacobian(0, 0) == Approx(4.0));
  CHECK(j.jacobian(0, 1) == Approx(-1.0));
  // Centre 0.6 is not a level: the two nearest successful levels below (0.25, 0.5).
  const SensitivityResult q = run_sensitivity(AnalyticBatch{f}, 1, {0.6, 0.5}, o);
  const JacobianEstimate k = jacobian_from_oat(q.oat, q.oat_values, 1);
  CHECK(k.jacobian(0, 0) == Approx(4.0));
}

TEST_CASE("Jacobian design: 2n clamped points and central differences", "[sensitivity]") {
  const JacobianDesign d = jacobian_design({0.5, 0.98}, 0.05);
  REQUIRE(d.points.size() == 4);
  CHECK(d.points[0][0] == Approx(0.55));
  CHECK(d.points[0][1] == 0.98);
  CHECK(d.points[1][0] == Approx(0.45));
  CHECK(d.points[2][1] == 1.0);
  CHECK(d.points[3][1] == Approx(0.93));
  auto f = [](const UnitPoint& u) {
    return std::optional<std::vector<double>>(std::vector<double>{u[0] * u[0] + 3.0 * u[1]});
  };
  BatchValues v = AnalyticBatch{f}(d.points);
  JacobianEstimate j = jacobian_from_design(d, v, 1);
  REQUIRE(j.ok);
  CHECK(j.jacobian(0, 0) == Approx(1.0));  // d(u0^2)/du0 at 0.5, exact for a central difference
  CHECK(j.jacobian(0, 1) == Approx(3.0));
  v[0] = std::nullopt;
  CHECK_FALSE(jacobian_from_design(d, v, 1).ok);
  j = jacobian_from_design(d, v, 1, {}, f({0.5, 0.98}));
  REQUIRE(j.ok);
  CHECK(j.one_sided == 1);
  CHECK(j.jacobian(0, 0) == Approx(0.95));  // backward difference (0.25 - 0.2025) / 0.05
  CHECK_THROWS_AS(jacobian_design({0.5}, 0.0), std::invalid_argument);
}

TEST_CASE("identifiability: constrained, unconstrained and null-space parameters", "[sensitivity]") {
  SECTION("J = diag(10, 0.1)") {
    Eigen::MatrixXd j(2, 2);
    j << 10.0, 0.0, 0.0, 0.1;
    const Identifiability id = identifiability(j);
    REQUIRE(id.ok);
    CHECK(id.rank == 2);
    CHECK(id.singular_values[0] == Approx(10.0));
    CHECK(id.condition_number == Approx(100.0));
    CHECK(id.parameter[0].half_width_unit == Approx(0.1));
    CHECK(id.parameter[1].half_width_unit == Approx(10.0));
    CHECK(id.parameter[0].constrained);
    CHECK_FALSE(id.parameter[1].constrained);
    CHECK(id.null_space.empty());
    CHECK(id.parameter[1].null_space_share == Approx(0.0).margin(1e-20));
  }
  SECTION("one residual, two parameters: the unconstrained combination is named") {
    Eigen::MatrixXd j(1, 2);
    j << 1.0, 2.0;
    const Identifiability id = identifiability(j);
    REQUIRE(id.ok);
    CHECK(id.rank == 1);
    CHECK(std::isinf(id.condition_number));
    REQUIRE(id.null_space.size() == 1);
    const Eigen::VectorXd& v = id.null_space[0];
    CHECK(std::abs((j * v)(0)) < 1e-12);
    CHECK(v(0) == Approx(2.0 / std::sqrt(5.0)));
    CHECK(v(1) == Approx(-1.0 / std::sqrt(5.0)));
    CHECK(id.parameter[0].null_space_share == Approx(0.8));
    CHECK(id.parameter[1].null_space_share == Approx(0.2));
    CHECK(std::isinf(id.parameter[0].half_width_unit));
    CHECK_FALSE(id.parameter[0].constrained);
    CHECK(id.message.find("unconstrained: 0.894 u[p0] - 0.447 u[p1]") != std::string::npos);
    CHECK(describe_direction(v, {"a", "b"}) == "0.894 u[a] - 0.447 u[b]");
  }
  SECTION("rank-deficient tall J: the free pair is found, the third stays bounded") {
    Eigen::MatrixXd j(3, 3);
    j << 1.0, 1.0, 0.0,  //
        2.0, 2.0, 0.0,   //
        0.0, 0.0, 5.0;
    const Identifiability id = identifiability(j);
    CHECK(id.rank == 2);
    REQUIRE(id.null_space.size() == 1);
    CHECK(std::abs(id.null_space[0](0) + id.null_space[0](1)) < 1e-12);
    CHECK(std::isinf(id.parameter[0].half_width_unit));
    CHECK(id.parameter[2].half_width_unit == Approx(0.2));
    CHECK(id.parameter[2].constrained);
  }
  SECTION("bad input") {
    Eigen::MatrixXd j(1, 2);
    j << 1.0, std::nan("");
    CHECK_FALSE(identifiability(j).ok);
    CHECK(identifiability(Eigen::MatrixXd(0, 2)).rank == 0);
  }
}

TEST_CASE("sensitivity CSV files carry units; the plot script draws them", "[sensitivity]") {
  ParameterSpace space;
  space.parameters = {{"bonds.tensile_strength", 1e6, 1e8, Scaling::kLog},
                      {"contact.friction", 0.1, 0.9, Scaling::kLinear}};
  const std::vector<LogColumn> outputs = {{"cohesion", "Pa"}, {"friction_angle_deg", "deg"}};
  // Cohesion follows the tensile strength; the friction angle moves little for its tolerance.
  auto f = [&](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[1] == 0.0 && u[0] == 1.0) return std::nullopt;
    const std::vector<double> x = space.from_unit(u);
    return std::vector<double>{0.2 * x[0] + 1e5 * u[1], 10.0 + 0.3 * x[1] + 0.02 * u[0] * u[1]};
  };
  SensitivityOptions o;
  o.trajectories = 5;
  const UnitPoint centre = {0.5, 0.5};
  const SensitivityResult r = run_sensitivity(AnalyticBatch{f}, 2, centre, o);
  REQUIRE(r.ok());
  const SensitivityColumns columns = sensitivity_columns(space, outputs);
  const JacobianEstimate j = jacobian_from_oat(r.oat, r.oat_values, 2, {0.5e6, 0.5});
  REQUIRE(j.ok);
  const Identifiability id = identifiability(j.jacobian);
  REQUIRE(id.rank == 2);
  CHECK(id.parameter[0].constrained);
  CHECK_FALSE(id.parameter[1].constrained);

  const auto dir = demcal::testing::scene_tmp_dir("sensitivity_csv");
  write_sensitivity_csvs(dir, r, columns);
  write_identifiability_csvs(dir, id, centre, columns);
  const std::string oat = read_text(dir / "oat.csv");
  CHECK(header_of(oat) ==
        "parameter,parameter_unit,level[-],u[-],value[parameter_unit],status,cohesion[Pa],friction_angle_deg[deg]");
  CHECK(oat.find("\nbonds.tensile_strength,Pa,0,0,1e+06,ok,") != std::string::npos);
  CHECK(oat.find("\nbonds.tensile_strength,Pa,4,1,1e+08,ok,") != std::string::npos);
  CHECK(oat.find(",failed,nan,nan") == std::string::npos);  // u1 = 0.5 at the centre: never fails in OAT
  CHECK(header_of(read_text(dir / "morris.csv")) ==
        "parameter,output,output_unit,mu[output_unit],mu_star[output_unit],sigma[output_unit],"
        "mu_star_normalised[-],effects[-],skipped[-]");
  const std::string runs_header = header_of(read_text(dir / "morris_runs.csv"));
  CHECK(runs_header.find("trajectory[-],step[-],changed,u_bonds.tensile_strength[-]") == 0);
  CHECK(runs_header.find(",bonds.tensile_strength[Pa],contact.friction[-],status,") != std::string::npos);
  CHECK(runs_header.find(",cohesion[Pa],friction_angle_deg[deg]") != std::string::npos);
  const std::string ident = read_text(dir / "identifiability.csv");
  CHECK(header_of(ident) ==
        "parameter,parameter_unit,centre_u[-],centre[parameter_unit],half_width_unit[-],"
        "half_width[parameter_unit],constrained,null_space_share[-]");
  CHECK(ident.find("\ncontact.friction,-,0.5,0.5,") != std::string::npos);
  CHECK(header_of(read_text(dir / "singular_values.csv")).find("index[-],singular_value[-],identified,v_") == 0);
  CHECK_THROWS_AS(oat_csv(r, sensitivity_columns(space, {{"cohesion", "Pa"}})), std::invalid_argument);

  const std::filesystem::path python = "/usr/bin/python3";
  const std::filesystem::path script =
      std::filesystem::path(DEMCAL_SOURCE_DIR) / "reports" / "calibration" / "plot_sensitivity.py";
  if (!std::filesystem::exists(python) || std::getenv("DEMCAL_SKIP_PLOTS")) {
    WARN("plot_sensitivity.py not run (no /usr/bin/python3, or DEMCAL_SKIP_PLOTS set)");
    return;
  }
  const std::string command = python.string() + " " + script.string() + " " + dir.string() + " --quiet";
  const int status = std::system(command.c_str());
  if (status != 0 && std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    WARN("plot_sensitivity.py not run: python3-matplotlib is not installed");
    return;
  }
  REQUIRE(status == 0);
  for (const char* png : {"tornado.png", "morris.png", "oat.png", "identifiability.png"}) {
    INFO(png);
    CHECK(std::filesystem::exists(dir / png));
    CHECK(std::filesystem::file_size(dir / png) > 1000);
  }
}
