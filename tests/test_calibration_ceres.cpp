// Ceres least squares in the unit cube (calibration/ceres_search.h): exact on a linear
// problem, robust to small-scale noise with the wide difference step, bounded, and failed
// evaluations handled.
#include <cmath>

#include <catch2/catch.hpp>

#include "calibration/ceres_search.h"

using demcal::calibration::ceres_search;
using demcal::calibration::CeresSearchOptions;

namespace {

// Two residuals, zero at (0.3, 0.7), plus an optional ripple of amplitude `noise` and period
// 1e-3 (a stand-in for the small-scale roughness of a DEM objective).
std::optional<std::vector<double>> residuals(const std::vector<double>& u, double noise) {
  const double ripple = noise * std::sin(6283.0 * (u[0] + 2.0 * u[1]));
  return std::vector<double>{(u[0] - 0.3) + 0.5 * (u[1] - 0.7) + ripple, 2.0 * (u[1] - 0.7) - ripple};
}

}  // namespace

TEST_CASE("Ceres solves a linear least-squares problem in the unit cube", "[calibration]") {
  for (const char* method : {"levenberg_marquardt", "dogleg"}) {
    CeresSearchOptions o;
    o.method = method;
    const auto r = ceres_search([](const std::vector<double>& u) { return residuals(u, 0.0); }, 2, {0.9, 0.1}, o);
    INFO(method << ": " << r.message);
    REQUIRE(r.ok);
    CHECK(r.best_unit[0] == Approx(0.3).margin(1e-6));
    CHECK(r.best_unit[1] == Approx(0.7).margin(1e-6));
    CHECK(r.best_cost < 1e-10);
    CHECK(r.evaluations > 0);
    CHECK(r.failures == 0);
  }
}

TEST_CASE("the wide difference step steps over small-scale noise; bounds hold", "[calibration]") {
  CeresSearchOptions o;
  auto noisy = [](const std::vector<double>& u) { return residuals(u, 1e-3); };
  const auto wide = ceres_search(noisy, 2, {0.9, 0.1}, o);
  INFO(wide.message);
  REQUIRE(wide.ok);
  CHECK(std::abs(wide.best_unit[0] - 0.3) < 5e-3);
  CHECK(std::abs(wide.best_unit[1] - 0.7) < 5e-3);
  // The optimum outside the cube: the search stops on the bound.
  auto outside = [](const std::vector<double>& u) {
    return std::optional<std::vector<double>>(std::vector<double>{u[0] - 1.5, u[1] - 0.4});
  };
  const auto b = ceres_search(outside, 2, {0.2, 0.2}, o);
  REQUIRE(b.ok);
  CHECK(b.best_unit[0] == Approx(1.0).margin(1e-9));
  // The cost left on the bound (0.125) dominates, so the relative function tolerance (1e-6)
  // stops the search once u_1 is within about sqrt(1e-6 x 0.125) of its optimum.
  CHECK(b.best_unit[1] == Approx(0.4).margin(1e-3));
}

TEST_CASE("failed evaluations and bad options in the Ceres search", "[calibration]") {
  CeresSearchOptions o;
  // Failures beyond u_1 > 0.8: the search still converges from a start next to them.
  auto fragile = [](const std::vector<double>& u) -> std::optional<std::vector<double>> {
    if (u[1] > 0.8) return std::nullopt;
    return residuals(u, 0.0);
  };
  const auto r = ceres_search(fragile, 2, {0.5, 0.76}, o);
  INFO(r.message);
  REQUIRE(r.ok);
  CHECK(r.failures >= 1);
  CHECK(r.best_unit[1] == Approx(0.7).margin(1e-4));
  o.method = "gauss_newton";
  CHECK_FALSE(ceres_search(fragile, 2, {0.5, 0.5}, o).ok);
  CHECK(ceres_search(fragile, 2, {0.5, 0.5}, o).message.find("not one of") != std::string::npos);
  o.method = "dogleg";
  o.difference_step = 0.0;
  CHECK(ceres_search(fragile, 2, {0.5, 0.5}, o).message.find("difference_step") != std::string::npos);
}
