// NLopt searches of the unit cube (calibration/nlopt_search.h): every method finds the
// minimum of a smooth bowl, failures become penalties, bad options are reported.
#include <cmath>

#include <catch2/catch.hpp>

#include "calibration/nlopt_search.h"

using demcal::calibration::nlopt_method_names;
using demcal::calibration::nlopt_search;
using demcal::calibration::NloptSearchOptions;

namespace {

// A tilted bowl with its minimum 0 at (0.3, 0.7).
std::optional<double> bowl(const std::vector<double>& u) {
  const double a = u[0] - 0.3, b = u[1] - 0.7;
  return a * a + 4.0 * b * b + a * b;
}

}  // namespace

TEST_CASE("every NLopt method finds the minimum of a bowl in the unit cube", "[calibration]") {
  for (const std::string& m : nlopt_method_names()) {
    NloptSearchOptions o;
    o.method = m;
    const bool global = m == "direct_l" || m == "crs2" || m == "isres";
    o.max_evaluations = global ? 2000 : 300;
    o.xtol_rel = 1e-8;
    const auto r = nlopt_search(bowl, {0.8, 0.2}, o);
    INFO(m << ": " << r.message << ", " << r.evaluations << " evaluations");
    REQUIRE(r.ok);
    CHECK(r.evaluations <= o.max_evaluations);
    CHECK(r.best_so_far.size() == static_cast<std::size_t>(r.evaluations));
    CHECK(r.best_value == r.best_so_far.back());
    const double tol = global ? 2e-2 : 1e-3;
    CHECK(std::abs(r.best_unit[0] - 0.3) < tol);
    CHECK(std::abs(r.best_unit[1] - 0.7) < tol);
  }
}

TEST_CASE("an NLopt search is repeatable and steps around failed evaluations", "[calibration]") {
  NloptSearchOptions o;
  o.method = "crs2";
  o.max_evaluations = 400;
  o.seed = 7;
  const auto a = nlopt_search(bowl, {0.5, 0.5}, o);
  const auto b = nlopt_search(bowl, {0.5, 0.5}, o);
  CHECK(a.best_unit == b.best_unit);
  CHECK(a.best_so_far == b.best_so_far);

  // Failures (u_0 > 0.6) are penalised: from a start whose first steps fail in part, the
  // search still finds the minimum and counts them. (A local method started where every
  // point of its first model fails stops with "no successful evaluation": see below.)
  int calls = 0;
  auto fragile = [&](const std::vector<double>& u) -> std::optional<double> {
    ++calls;
    if (u[0] > 0.6) return std::nullopt;
    return bowl(u);
  };
  o.method = "bobyqa";
  o.max_evaluations = 200;
  o.xtol_rel = 1e-8;
  const auto r = nlopt_search(fragile, {0.55, 0.2}, o);
  INFO(r.message);
  REQUIRE(r.ok);
  CHECK(r.failures >= 1);
  CHECK(r.evaluations == calls);
  CHECK(std::abs(r.best_unit[0] - 0.3) < 1e-2);
  CHECK(std::abs(r.best_unit[1] - 0.7) < 1e-2);
}

TEST_CASE("bad NLopt options are reported, not thrown", "[calibration]") {
  NloptSearchOptions o;
  o.method = "simplex";
  auto r = nlopt_search(bowl, {0.5, 0.5}, o);
  CHECK_FALSE(r.ok);
  CHECK(r.message.find("'simplex' is not one of bobyqa") != std::string::npos);
  o.method = "bobyqa";
  o.max_evaluations = 0;
  r = nlopt_search(bowl, {0.5, 0.5}, o);
  CHECK_FALSE(r.ok);
  CHECK(r.message.find("max_evaluations") != std::string::npos);
  o.max_evaluations = 10;
  r = nlopt_search([](const std::vector<double>&) -> std::optional<double> { return std::nullopt; }, {0.5, 0.5}, o);
  CHECK_FALSE(r.ok);
  CHECK(r.failures == r.evaluations);
  CHECK(r.message.find("no successful evaluation") != std::string::npos);
}
