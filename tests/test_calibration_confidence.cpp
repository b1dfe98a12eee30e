// The confidence region of calibrated parameters (calibration/confidence.h) on an exact linear
// model: y = y0 + J (u - u0) at 9 points around u0, noise S = diag(s^2). The 95 % half-width
// of u_j is 1.96 sqrt(((J^T S^-1 J)^-1)_jj) exactly, mapped through the scaling (a log
// parameter gets an asymmetric interval); fewer targets than parameters, a rank-deficient
// Jacobian or no noise give no region, with the reason.
#include <cmath>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "calibration/confidence.h"

using namespace demcal::calibration;

namespace {

ParameterSpace space() {
  ParameterSpace s;
  Parameter a;
  a.name = "bonds.shear_strength";
  a.lower = 1e6;
  a.upper = 1e8;
  a.scaling = Scaling::kLog;
  Parameter b;
  b.name = "contact.friction";
  b.lower = 0.1;
  b.upper = 1.0;
  s.parameters = {a, b};
  return s;
}

// Observables of a 3 x 3 grid around u0 under y = y0 + J (u - u0).
std::vector<std::pair<std::vector<double>, std::vector<double>>> grid(const std::vector<double>& u0,
                                                                      const double (&jac)[2][2]) {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> pts;
  for (int i = -1; i <= 1; ++i)
    for (int k = -1; k <= 1; ++k) {
      const std::vector<double> u = {u0[0] + 0.02 * i, u0[1] + 0.03 * k};
      const double d0 = u[0] - u0[0], d1 = u[1] - u0[1];
      pts.push_back({u, {10e6 + jac[0][0] * d0 + jac[0][1] * d1, 18.0 + jac[1][0] * d0 + jac[1][1] * d1}});
    }
  return pts;
}

}  // namespace

TEST_CASE("confidence region of an exact linear model", "[calibration]") {
  const std::vector<double> u0 = {0.6, 0.5};
  const double jac[2][2] = {{2.0e7, 4.0e6}, {-3.0, 25.0}};  // dc/du, dphi/du
  const std::vector<double> noise = {0.3e6, 0.4};             // [Pa], [deg]
  const ConfidenceRegion r = confidence_region(space(), u0, grid(u0, jac), noise);
  INFO(r.message);
  REQUIRE(r.ok);
  CHECK(r.points_used == 9);
  // (J^T S^-1 J)^-1 = J^-1 S J^-T for a square J.
  const double det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
  const double inv[2][2] = {{jac[1][1] / det, -jac[0][1] / det}, {-jac[1][0] / det, jac[0][0] / det}};
  double cov[2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      cov[a][b] = inv[a][0] * inv[b][0] * noise[0] * noise[0] + inv[a][1] * inv[b][1] * noise[1] * noise[1];
  for (int j = 0; j < 2; ++j) CHECK(r.parameters[j].unit_std == Approx(std::sqrt(cov[j][j])).epsilon(1e-9));
  CHECK(r.correlation[0][1] == Approx(cov[0][1] / std::sqrt(cov[0][0] * cov[1][1])).epsilon(1e-9));
  CHECK(r.correlation[0][0] == Approx(1.0));
  // Log scaling: C = 1e6 100^u, the interval is u0 -+ 1.96 sd mapped, so asymmetric in C.
  const ParameterInterval& c = r.parameters[0];
  const double sd = std::sqrt(cov[0][0]);
  CHECK(c.value == Approx(1e6 * std::pow(100.0, 0.6)));
  CHECK(c.lower95 == Approx(1e6 * std::pow(100.0, 0.6 - 1.959963984540054 * sd)));
  CHECK(c.upper95 == Approx(1e6 * std::pow(100.0, 0.6 + 1.959963984540054 * sd)));
  CHECK(c.upper95 - c.value > c.value - c.lower95);
  // Linear scaling: symmetric.
  const ParameterInterval& mu = r.parameters[1];
  CHECK(mu.upper95 - mu.value == Approx(mu.value - mu.lower95));
  CHECK_FALSE(mu.beyond_bounds);
  // Twice the noise, twice the width.
  const ConfidenceRegion wide = confidence_region(space(), u0, grid(u0, jac), {0.6e6, 0.8});
  REQUIRE(wide.ok);
  CHECK(wide.parameters[1].unit_std == Approx(2.0 * mu.unit_std));
}

TEST_CASE("no confidence region without identifiability or noise", "[calibration]") {
  const std::vector<double> u0 = {0.6, 0.5};
  const double dependent[2][2] = {{2.0e7, 4.0e7}, {1.0, 2.0}};  // both targets see u0 + 2 u1 only
  ConfidenceRegion r = confidence_region(space(), u0, grid(u0, dependent), {0.3e6, 0.4});
  CHECK_FALSE(r.ok);
  CHECK(r.message.find("rank deficient") != std::string::npos);
  const double jac[2][2] = {{2.0e7, 4.0e6}, {-3.0, 25.0}};
  r = confidence_region(space(), u0, grid(u0, jac), {0.3e6});
  CHECK_FALSE(r.ok);
  CHECK(r.message.find("not identifiable") != std::string::npos);
  r = confidence_region(space(), u0, grid(u0, jac), {0.3e6, std::nan("")});
  CHECK_FALSE(r.ok);
  CHECK(r.message.find("noise") != std::string::npos);
}
