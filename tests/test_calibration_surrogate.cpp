// Surrogate search of the unit cube (calibration/surrogate.h): Latin hypercube designs
// (stratified, repeatable, maximin), response surfaces (a quadratic recovers an exact
// quadratic, falls back to linear; an RBF interpolates and generalises), and the trust-region
// search (hits on linear and noisy nonlinear problems within a few dozen evaluations, reports
// unreachable targets, steps around failures, one-batch design, evaluation budget kept).
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "calibration/surrogate.h"

using demcal::calibration::fit_surrogate;
using demcal::calibration::latin_hypercube;
using demcal::calibration::make_surface;
using demcal::calibration::min_pairwise_distance;
using demcal::calibration::QuadraticSurface;
using demcal::calibration::quadratic_term_count;
using demcal::calibration::RbfKernel;
using demcal::calibration::RbfSurface;
using demcal::calibration::surrogate_residuals;
using demcal::calibration::surrogate_search;
using demcal::calibration::SurrogateSearchOptions;
using demcal::calibration::SurrogateSearchResult;
using demcal::calibration::UnitBatch;
using demcal::calibration::UnitPoint;

namespace {

using Values = std::vector<std::optional<std::vector<double>>>;
using PointResiduals = std::function<std::optional<std::vector<double>>(const UnitPoint&)>;

/// A batch function from a pointwise one that records the size of every call.
struct CountingBatch {
  PointResiduals f;
  std::vector<std::size_t> sizes;
  std::vector<UnitPoint> first_batch;
  UnitBatch batch() {
    return [this](const std::vector<UnitPoint>& points) {
      if (sizes.empty()) first_batch = points;
      sizes.push_back(points.size());
      Values out;
      for (const UnitPoint& u : points) out.push_back(f(u));
      return out;
    };
  }
};

/// The exact quadratic of the fit tests, with its coefficients in coefficients() order.
const std::vector<double> kQuadratic = {0.7, -1.2, 0.4, 2.0, -0.8, 1.5};  // 1, u0, u1, u0^2, u0 u1, u1^2
double quadratic(const UnitPoint& u) {
  const auto& c = kQuadratic;
  return c[0] + c[1] * u[0] + c[2] * u[1] + c[3] * u[0] * u[0] + c[4] * u[0] * u[1] + c[5] * u[1] * u[1];
}

double smooth(const UnitPoint& u) { return std::sin(2.0 * u[0]) + u[1] * u[1] + 0.5 * u[0] * u[1]; }

void check_bounds_and_history(const SurrogateSearchResult& r, const SurrogateSearchOptions& o) {
  CHECK(r.evaluations <= o.max_evaluations);
  CHECK(r.best_so_far.size() == static_cast<std::size_t>(r.evaluations));
  CHECK(r.points.size() == static_cast<std::size_t>(r.evaluations));
  CHECK(r.values.size() == static_cast<std::size_t>(r.evaluations));
  for (const UnitPoint& p : r.points)
    for (double x : p) CHECK((x >= 0.0 && x <= 1.0));
  if (!r.best_so_far.empty()) CHECK(r.best_so_far.back() == r.best_value);
}

}  // namespace

TEST_CASE("a Latin hypercube puts one point in every interval of every dimension", "[surrogate]") {
  for (int points : {1, 7, 16}) {
    for (int dims : {1, 3}) {
      const auto design = latin_hypercube(points, dims, 42);
      REQUIRE(design.size() == static_cast<std::size_t>(points));
      for (int k = 0; k < dims; ++k) {
        std::set<int> cells;
        for (const UnitPoint& p : design) {
          REQUIRE(p.size() == static_cast<std::size_t>(dims));
          CHECK((p[k] >= 0.0 && p[k] < 1.0));
          cells.insert(static_cast<int>(std::floor(p[k] * points)));
        }
        CHECK(cells.size() == static_cast<std::size_t>(points));
        CHECK(*cells.begin() == 0);
        CHECK(*cells.rbegin() == points - 1);
      }
    }
  }
  CHECK(latin_hypercube(0, 2, 1).empty());
  CHECK(latin_hypercube(5, 0, 1).empty());
}

TEST_CASE("a Latin hypercube repeats for a seed, differs between seeds, and maximin helps", "[surrogate]") {
  CHECK(latin_hypercube(10, 3, 5) == latin_hypercube(10, 3, 5));
  CHECK(latin_hypercube(10, 3, 5) != latin_hypercube(10, 3, 6));
  // The points are not on the interval centres: positions inside the intervals are random.
  const auto d = latin_hypercube(10, 2, 5);
  int off_centre = 0;
  for (const UnitPoint& p : d) off_centre += std::abs(p[0] * 10 - std::floor(p[0] * 10) - 0.5) > 1e-3;
  CHECK(off_centre >= 8);
  for (uint64_t seed : {1, 2, 3, 4}) {
    const double single = min_pairwise_distance(latin_hypercube(12, 2, seed, 1));
    const double best = min_pairwise_distance(latin_hypercube(12, 2, seed, 30));
    CHECK(best >= single);
  }
  // Over seeds, choosing among candidates improves the typical design.
  double single_sum = 0.0, best_sum = 0.0;
  for (uint64_t seed = 10; seed < 20; ++seed) {
    single_sum += min_pairwise_distance(latin_hypercube(12, 2, seed, 1));
    best_sum += min_pairwise_distance(latin_hypercube(12, 2, seed, 30));
  }
  CHECK(best_sum > 1.2 * single_sum);
  CHECK(min_pairwise_distance({{0.0, 0.0}, {0.3, 0.4}, {1.0, 1.0}}) == Approx(0.5));
  CHECK(min_pairwise_distance({{0.5}}) == HUGE_VAL);
}

TEST_CASE("a quadratic surface recovers an exact quadratic", "[surrogate]") {
  const auto points = latin_hypercube(15, 2, 3);
  std::vector<double> values;
  for (const UnitPoint& u : points) values.push_back(quadratic(u));
  QuadraticSurface s;
  const auto q = s.fit(points, values);
  INFO(q.message);
  REQUIRE(q.ok);
  CHECK_FALSE(q.linear_fallback);
  CHECK(q.terms == quadratic_term_count(2));
  CHECK(q.terms == 6);
  CHECK(q.rank == 6);
  CHECK(q.r_squared == Approx(1.0).margin(1e-12));
  CHECK(q.loo_rms < 1e-9);
  const auto c = s.coefficients();
  REQUIRE(c.size() == kQuadratic.size());
  for (std::size_t t = 0; t < c.size(); ++t) CHECK(c[t] == Approx(kQuadratic[t]).margin(1e-9));
  CHECK(s.predict({0.123, 0.987}) == Approx(quadratic({0.123, 0.987})).margin(1e-10));
  // Weights do not change an exact fit.
  const auto weights = demcal::calibration::trust_region_weights(points, {0.2, 0.2}, 0.1, 1.0);
  CHECK(*std::min_element(weights.begin(), weights.end()) >= 1e-3);
  CHECK(*std::max_element(weights.begin(), weights.end()) <= 1.0);
  REQUIRE(s.fit(points, values, weights).ok);
  for (std::size_t t = 0; t < kQuadratic.size(); ++t) CHECK(s.coefficients()[t] == Approx(kQuadratic[t]).margin(1e-8));
  CHECK(demcal::calibration::trust_region_weights(points, {0.2, 0.2}, 0.1, 0.0) == std::vector<double>(15, 1.0));
  CHECK(demcal::calibration::trust_region_weights({{0.2, 0.2}}, {0.2, 0.2}, 0.1, 2.0)[0] == 1.0);

  // With noise: R^2 below 1, and the PRESS leave-one-out error equals refitting without the point.
  std::vector<double> noisy = values;
  for (std::size_t i = 0; i < noisy.size(); ++i) noisy[i] += 0.05 * std::sin(37.0 * i);
  const auto qn = s.fit(points, noisy);
  CHECK(qn.r_squared < 1.0);
  CHECK(qn.r_squared > 0.9);
  double press = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto p = points;
    auto v = noisy;
    p.erase(p.begin() + i);
    v.erase(v.begin() + i);
    QuadraticSurface one;
    REQUIRE(one.fit(p, v).ok);
    press += std::pow(noisy[i] - one.predict(points[i]), 2);
  }
  CHECK(qn.loo_rms == Approx(std::sqrt(press / points.size())).epsilon(1e-8));
}

TEST_CASE("a quadratic surface falls back to linear with too few points", "[surrogate]") {
  // 3 variables: 10 quadratic terms; 6 points fit the linear model exactly for linear data.
  const auto points = latin_hypercube(6, 3, 9);
  std::vector<double> values;
  for (const UnitPoint& u : points) values.push_back(1.0 + 2.0 * u[0] - 3.0 * u[1] + 0.5 * u[2]);
  QuadraticSurface s;
  const auto q = s.fit(points, values);
  INFO(q.message);
  REQUIRE(q.ok);
  CHECK(q.linear_fallback);
  CHECK(s.is_linear());
  CHECK(q.terms == 4);
  CHECK(q.message.find("linear fallback") != std::string::npos);
  const auto c = s.coefficients();
  REQUIRE(c.size() == 4);
  CHECK(c[0] == Approx(1.0).margin(1e-10));
  CHECK(c[1] == Approx(2.0).margin(1e-10));
  CHECK(c[2] == Approx(-3.0).margin(1e-10));
  CHECK(c[3] == Approx(0.5).margin(1e-10));
  // Too few even for a linear model: not ok, predicts the mean.
  const auto few = s.fit({{0.1, 0.2, 0.3}, {0.5, 0.5, 0.5}}, {1.0, 3.0});
  CHECK_FALSE(few.ok);
  CHECK(s.predict({0.9, 0.9, 0.9}) == Approx(2.0));
}

TEST_CASE("an RBF surface interpolates its data and predicts a smooth function between them", "[surrogate]") {
  const auto points = latin_hypercube(30, 2, 11);
  std::vector<double> values;
  for (const UnitPoint& u : points) values.push_back(smooth(u));
  for (RbfKernel kernel : {RbfKernel::cubic, RbfKernel::thin_plate}) {
    RbfSurface s(kernel);
    const auto q = s.fit(points, values);
    INFO(q.message);
    REQUIRE(q.ok);
    CHECK(q.r_squared == Approx(1.0).margin(1e-10));
    for (std::size_t i = 0; i < points.size(); ++i) CHECK(s.predict(points[i]) == Approx(values[i]).margin(1e-9));
    // Between the data (away from the corners, where it extrapolates) within 1 % of the
    // function's range (about 2.4); RMS over the whole cube within 0.03.
    double worst_inside = 0.0, squares = 0.0;
    const auto probes = latin_hypercube(100, 2, 12);
    for (const UnitPoint& u : probes) {
      const double e = std::abs(s.predict(u) - smooth(u));
      squares += e * e;
      if (u[0] > 0.15 && u[0] < 0.85 && u[1] > 0.15 && u[1] < 0.85) worst_inside = std::max(worst_inside, e);
    }
    CHECK(worst_inside < 0.02);
    CHECK(std::sqrt(squares / probes.size()) < 0.03);
    CHECK(q.loo_rms < 0.03);
    // Rippa's leave-one-out error equals refitting without each point.
    double press = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      auto p = points;
      auto v = values;
      p.erase(p.begin() + i);
      v.erase(v.begin() + i);
      RbfSurface one(kernel);
      REQUIRE(one.fit(p, v).ok);
      press += std::pow(values[i] - one.predict(points[i]), 2);
    }
    CHECK(q.loo_rms > 0.0);
    CHECK(q.loo_rms == Approx(std::sqrt(press / points.size())).epsilon(1e-6));
  }
  // A linear function is reproduced exactly by the linear tail.
  std::vector<double> linear;
  for (const UnitPoint& u : points) linear.push_back(0.3 + u[0] - 2.0 * u[1]);
  RbfSurface s;
  REQUIRE(s.fit(points, linear).ok);
  CHECK(s.predict({0.77, 0.05}) == Approx(0.3 + 0.77 - 0.1).margin(1e-9));
  CHECK(make_surface("rbf")->name() == "rbf");
  CHECK(make_surface("quadratic")->name() == "quadratic");
  CHECK(make_surface("kriging") == nullptr);
}

TEST_CASE("the surrogate search hits a linear target with tolerance 0.01 in a few evaluations", "[surrogate]") {
  // r = A (u - u*) / tol: the quadratic surfaces are exact after the design.
  const double tol = 0.01;
  CountingBatch f{[&](const UnitPoint& u) -> std::optional<std::vector<double>> {
    const double a = u[0] - 0.37, b = u[1] - 0.61;
    return std::vector<double>{(1.0 * a + 0.5 * b) / tol, (-0.3 * a + 1.2 * b) / tol};
  }};
  SurrogateSearchOptions o;
  const auto r = surrogate_search(f.batch(), 2, {0.9, 0.1}, o);
  INFO(r.BriefReport());
  REQUIRE(r.ok);
  CHECK(r.hit);
  CHECK(r.unmet.empty());
  CHECK(r.evaluations <= 15);
  CHECK(std::abs(r.best_unit[0] - 0.37) < 5e-3);
  CHECK(std::abs(r.best_unit[1] - 0.61) < 5e-3);
  for (double x : r.best_residuals) CHECK(std::abs(x) < 1.0);
  CHECK(r.message.find("hit") == 0);
  check_bounds_and_history(r, o);
  // The design went in one call: the start and 8 LHS points (6 quadratic terms + 2).
  REQUIRE(!f.sizes.empty());
  CHECK(f.sizes.front() == 9);
  CHECK(f.first_batch.front() == UnitPoint{0.9, 0.1});
  CHECK(r.batches == static_cast<int>(f.sizes.size()));
  REQUIRE(!r.history.empty());
  CHECK(r.history.front().r_squared.size() == 2);
  CHECK(r.history.front().r_squared[0] == Approx(1.0).margin(1e-9));
  CHECK(r.history.front().loo_rms[0] < 1e-6);
  CHECK(r.history.front().predicted_value < 1e-12);

  // The same with RBF surfaces.
  o.surface = "rbf";
  const auto rbf = surrogate_search(f.batch(), 2, {0.9, 0.1}, o);
  INFO(rbf.BriefReport());
  CHECK(rbf.hit);
  CHECK(rbf.evaluations <= 15);
}

TEST_CASE("the surrogate search hits a noisy nonlinear target and repeats exactly", "[surrogate]") {
  // Two nonlinear residuals of tolerance 0.01, met at u* = (0.63, 0.42), with a small
  // deterministic ripple (5 % of a tolerance) standing in for DEM noise. A quadratic fitted
  // with equal weights over the cube misses this target on some seeds; the trust-region
  // weights (options.locality) make it local.
  const double tol = 0.01;
  auto raw = [](const UnitPoint& u) {
    return std::vector<double>{std::exp(2.5 * u[0] * u[1]) + u[0], std::sin(4.0 * u[1]) + std::cos(3.0 * u[0])};
  };
  const std::vector<double> target = raw({0.63, 0.42});
  CountingBatch f{[&](const UnitPoint& u) -> std::optional<std::vector<double>> {
    const auto v = raw(u);
    return std::vector<double>{(v[0] - target[0]) / tol + 0.05 * std::sin(200.0 * u[0]),
                               (v[1] - target[1]) / tol + 0.05 * std::sin(200.0 * u[1])};
  }};
  for (const char* surface : {"quadratic", "rbf"}) {
    SurrogateSearchOptions o;
    o.surface = surface;
    o.max_evaluations = 40;
    const auto r = surrogate_search(f.batch(), 2, {0.2, 0.8}, o);
    INFO(surface << ": " << r.BriefReport());
    REQUIRE(r.ok);
    CHECK(r.hit);
    CHECK(r.evaluations <= 40);
    CHECK(r.iterations >= 2);  // not solved by the first surrogate alone
    CHECK(std::abs(r.best_unit[0] - 0.63) < 0.02);
    CHECK(std::abs(r.best_unit[1] - 0.42) < 0.02);
    check_bounds_and_history(r, o);
    for (std::size_t i = 1; i < r.history.size(); ++i)
      CHECK(r.history[i].centre_value <= r.history[i - 1].centre_value);
    const auto again = surrogate_search(f.batch(), 2, {0.2, 0.8}, o);
    CHECK(again.points == r.points);
    CHECK(again.best_so_far == r.best_so_far);
    // A different seed, a different design.
    o.seed = 2;
    const auto other = surrogate_search(f.batch(), 2, {0.2, 0.8}, o);
    CHECK(other.points != r.points);
  }
}

TEST_CASE("an unreachable target is reported with its unmet residual, on the boundary", "[surrogate]") {
  // u0 + u1 = 2.4 is outside the cube: the least squares point is the corner (1, 1), where r_1
  // (u0 - u1) is met and r_0 is not.
  const double tol = 0.05;
  CountingBatch f{[&](const UnitPoint& u) -> std::optional<std::vector<double>> {
    return std::vector<double>{(u[0] + u[1] - 2.4) / tol, (u[0] - u[1]) / tol};
  }};
  SurrogateSearchOptions o;
  const auto r = surrogate_search(f.batch(), 2, {0.5, 0.5}, o);
  INFO(r.BriefReport());
  REQUIRE(r.ok);
  CHECK_FALSE(r.hit);
  CHECK(r.unmet == std::vector<int>{0});
  CHECK(r.best_unit[0] == Approx(1.0).margin(1e-6));
  CHECK(r.best_unit[1] == Approx(1.0).margin(1e-6));
  CHECK(r.best_residuals[0] == Approx(-8.0).margin(1e-4));
  CHECK(r.message.find("hit") == std::string::npos);
  check_bounds_and_history(r, o);
}

TEST_CASE("failed evaluations in a corner are counted and stepped around", "[surrogate]") {
  // Runs fail where u0 > 0.7 and u1 > 0.7 (the start is there); the target (0.62, 0.66) is next to it.
  const double tol = 0.02;
  int failed = 0;
  CountingBatch f{[&](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[0] > 0.7 && u[1] > 0.7) {
      ++failed;
      return std::nullopt;
    }
    const double a = u[0] - 0.62, b = u[1] - 0.66;
    return std::vector<double>{(a + 0.4 * b + 0.5 * a * a) / tol, (b - 0.2 * a + 0.8 * a * b) / tol};
  }};
  for (const char* surface : {"quadratic", "rbf"}) {
    failed = 0;
    SurrogateSearchOptions o;
    o.surface = surface;
    const auto r = surrogate_search(f.batch(), 2, {0.9, 0.9}, o);
    INFO(surface << ": " << r.BriefReport());
    REQUIRE(r.ok);
    CHECK(r.hit);
    CHECK(r.failures == failed);
    CHECK(r.failures >= 1);
    CHECK_FALSE(r.values.front().has_value());
    check_bounds_and_history(r, o);
  }
  // The least-squares point (0.85, 0.85) is where the runs fail: the candidates that fail
  // shrink the region (ratio -inf), and the search settles on the edge of the failures, near
  // the best feasible points (0.85, 0.7) and (0.7, 0.85), value 56.25.
  CountingBatch beyond{[](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[0] > 0.7 && u[1] > 0.7) return std::nullopt;
    return std::vector<double>{(u[0] - 0.85) / 0.02, (u[1] - 0.85) / 0.02};
  }};
  {
    SurrogateSearchOptions o;
    const auto r = surrogate_search(beyond.batch(), 2, {0.3, 0.3}, o);
    INFO(r.BriefReport());
    REQUIRE(r.ok);
    CHECK_FALSE(r.hit);
    CHECK(r.unmet.size() >= 1);
    CHECK(r.failures >= 2);
    CHECK(r.best_value < 1.02 * 56.25);
    bool failed_candidate = false;
    for (const auto& h : r.history) failed_candidate = failed_candidate || h.ratio == -HUGE_VAL;
    CHECK(failed_candidate);
    check_bounds_and_history(r, o);
  }
  // Everything fails: reported, not thrown.
  CountingBatch none{[](const UnitPoint&) -> std::optional<std::vector<double>> { return std::nullopt; }};
  SurrogateSearchOptions o;
  const auto r = surrogate_search(none.batch(), 2, {0.5, 0.5}, o);
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.hit);
  CHECK(r.failures == r.evaluations);
  CHECK(r.evaluations == 9);
  CHECK(none.sizes.size() == 1);
  CHECK(r.message.find("every design evaluation failed") != std::string::npos);
  // Wrong lengths and non-finite values count as failures; a throwing batch stops the search.
  CountingBatch odd{[](const UnitPoint& u) -> std::optional<std::vector<double>> {
    if (u[0] < 0.3) return std::vector<double>{1.0};
    if (u[0] > 0.8) return std::vector<double>{NAN, 0.0};
    return std::vector<double>{(u[0] - 0.5) / 0.01, (u[1] - 0.5) / 0.01};
  }};
  const auto w = surrogate_search(odd.batch(), 2, {0.1, 0.5}, o);
  INFO(w.BriefReport());
  CHECK(w.ok);
  CHECK(w.failures >= 2);
  UnitBatch thrower = [](const std::vector<UnitPoint>&) -> Values { throw std::runtime_error("cluster down"); };
  const auto t = surrogate_search(thrower, 2, {0.5, 0.5}, o);
  CHECK_FALSE(t.ok);
  CHECK(t.message.find("cluster down") != std::string::npos);
}

TEST_CASE("the design goes in one batch and max_evaluations is never exceeded", "[surrogate]") {
  // The unreachable problem keeps the search going until the budget ends it.
  auto unreachable = [](const UnitPoint& u) -> std::optional<std::vector<double>> {
    return std::vector<double>{(u[0] + u[1] + u[2] - 3.5) / 0.05, (u[0] - u[2]) / 0.05 + 0.1 * std::sin(50.0 * u[1])};
  };
  SurrogateSearchOptions o;
  o.refine_points = 2;
  o.max_evaluations = 23;
  o.min_radius = 1e-9;
  CountingBatch f{unreachable};
  const auto r = surrogate_search(f.batch(), 2, {0.5, 0.5, 0.5}, o);
  INFO(r.BriefReport());
  CHECK(r.ok);
  CHECK_FALSE(r.hit);
  CHECK(r.evaluations == 23);
  CHECK(r.message.find("evaluation limit") != std::string::npos);
  // 3 variables: 10 quadratic terms + 2 = 12 design points and the start.
  REQUIRE(f.sizes.size() >= 2);
  CHECK(f.sizes.front() == 13);
  std::size_t total = 0;
  for (std::size_t i = 0; i < f.sizes.size(); ++i) {
    total += f.sizes[i];
    if (i > 0) CHECK(f.sizes[i] <= 3);
  }
  CHECK(total == 23);
  CHECK(r.batches == static_cast<int>(f.sizes.size()));
  CHECK(r.iterations == static_cast<int>(r.history.size()));
  check_bounds_and_history(r, o);

  // A budget smaller than the design truncates the design (the start kept first).
  o.max_evaluations = 5;
  CountingBatch g{unreachable};
  const auto small = surrogate_search(g.batch(), 2, {0.2, 0.3, 0.4}, o);
  CHECK(small.evaluations == 5);
  REQUIRE(g.sizes.size() == 1);
  CHECK(g.sizes.front() == 5);
  CHECK(g.first_batch.front() == UnitPoint{0.2, 0.3, 0.4});
  CHECK(small.iterations == 0);

  // Explicit design size.
  o.max_evaluations = 40;
  o.initial_points = 20;
  CountingBatch h{unreachable};
  surrogate_search(h.batch(), 2, {0.2, 0.3, 0.4}, o);
  CHECK(h.sizes.front() == 21);
}

TEST_CASE("bad surrogate options are reported, and the fitted surrogate can be evaluated", "[surrogate]") {
  auto f = [](const std::vector<UnitPoint>& p) {
    Values out;
    for (const UnitPoint& u : p) out.push_back(std::vector<double>{(u[0] - 0.5) / 0.1});
    return out;
  };
  SurrogateSearchOptions o;
  std::string why;
  CHECK(o.IsValid(&why));
  o.surface = "kriging";
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("'kriging' is not one of quadratic, rbf") != std::string::npos);
  CHECK(surrogate_search(f, 1, {0.5}, o).message == why);
  o = SurrogateSearchOptions();
  o.rbf_kernel = "gaussian";
  CHECK_FALSE(o.IsValid(&why));
  o = SurrogateSearchOptions();
  o.max_evaluations = 0;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("max_evaluations") != std::string::npos);
  o = SurrogateSearchOptions();
  o.min_radius = 0.0;
  CHECK_FALSE(o.IsValid(&why));
  o = SurrogateSearchOptions();
  CHECK_FALSE(surrogate_search(f, 1, {}, o).ok);
  CHECK_FALSE(surrogate_search(f, 0, {0.5}, o).ok);

  // One variable works too (and the surrogate of the log can be evaluated for a report).
  const auto r = surrogate_search(f, 1, {0.0}, o);
  INFO(r.BriefReport());
  CHECK(r.hit);
  const auto model = fit_surrogate(r.points, r.values, 1, o);
  REQUIRE(model.ok);
  CHECK(surrogate_residuals(model, {0.8})[0] == Approx(3.0).margin(1e-9));
}
