// The Bayesian posterior on the surrogate (calibration/posterior.h): on a linear model with
// Gaussian noise the posterior is known in closed form (a Gaussian with the Gauss-Newton
// covariance), so the sampler's mean, quantiles and correlation are checked against it and
// against the Jacobian region (confidence.h); the filter's rounds simulate points where the
// posterior is; a seed repeats the chain exactly.
#include <cmath>

#include <catch2/catch.hpp>

#include "calibration/confidence.h"
#include "calibration/posterior.h"

using namespace demcal::calibration;

namespace {

// Two parameters in the unit cube, two observables:
//   y1 = 10 + 4 u1 + 2 u2,  y2 = 5 - 1 u1 + 3 u2   (linear, correlated)
std::vector<double> model(const std::vector<double>& u) {
  return {10.0 + 4.0 * u[0] + 2.0 * u[1], 5.0 - 1.0 * u[0] + 3.0 * u[1]};
}

ParameterSpace space() {
  ParameterSpace s;
  s.parameters.push_back({"contact.friction", 0.0, 1.0, Scaling::kLinear});
  s.parameters.push_back({"bonds.tensile_strength", 1e6, 1e8, Scaling::kLog});
  return s;
}

TargetSet targets_at(const std::vector<double>& u) {
  const std::vector<double> y = model(u);
  TargetSet t;
  t.targets.push_back({"cohesion", y[0], 0.1, 1.0});
  t.targets.push_back({"friction_angle_deg", y[1], 0.1, 1.0});
  return t;
}

std::vector<std::pair<std::vector<double>, std::vector<double>>> grid() {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> p;
  for (double a : {0.3, 0.4, 0.5, 0.6, 0.7})
    for (double b : {0.3, 0.45, 0.6}) p.emplace_back(std::vector<double>{a, b}, model({a, b}));
  return p;
}

}  // namespace

TEST_CASE("posterior of a linear model: the Gaussian of Gauss-Newton, as the Jacobian region says",
          "[calibration][posterior]") {
  const std::vector<double> truth = {0.5, 0.45};
  const std::vector<double> noise = {0.08, 0.06};
  PosteriorSettings s;
  s.enabled = true;
  s.iterations = 0;  // the existing points only
  s.samples = 60000;
  s.burn_in = 5000;
  const PosteriorResult p =
      posterior_filter(space(), targets_at(truth), truth, grid(), noise, {}, s, [](const auto&) {
        FAIL("no simulation without rounds");
        return std::vector<std::optional<std::vector<double>>>{};
      });
  INFO(p.message);
  REQUIRE(p.ok);
  REQUIRE(p.parameters.size() == 2);
  // Closed form: Cov = (J^T S^-1 J)^-1 with J = [[4, 2], [-1, 3]], S = diag(noise^2).
  const double j11 = 4, j12 = 2, j21 = -1, j22 = 3;
  const double a = j11 * j11 / (noise[0] * noise[0]) + j21 * j21 / (noise[1] * noise[1]);
  const double b = j11 * j12 / (noise[0] * noise[0]) + j21 * j22 / (noise[1] * noise[1]);
  const double d = j12 * j12 / (noise[0] * noise[0]) + j22 * j22 / (noise[1] * noise[1]);
  const double det = a * d - b * b;
  const double var1 = d / det, var2 = a / det, cov12 = -b / det;
  const double sd1 = std::sqrt(var1), sd2 = std::sqrt(var2);
  INFO("exact sd " << sd1 << ", " << sd2 << "; sampled " << p.parameters[0].unit_std << ", " << p.parameters[1].unit_std);
  // The surfaces are exact (a quadratic fits a plane; leave-one-out error ~ 0), so the
  // posterior is the Gaussian: sd within 5 %, the mean within 0.1 sd (Monte Carlo error of a
  // correlated chain), the correlation within 0.05.
  CHECK(p.parameters[0].unit_std == Approx(sd1).epsilon(0.05));
  CHECK(p.parameters[1].unit_std == Approx(sd2).epsilon(0.05));
  CHECK(std::abs(p.parameters[0].mean - truth[0]) < 0.1 * sd1);
  CHECK(p.correlation[0][1] == Approx(cov12 / (sd1 * sd2)).margin(0.05));
  // The 95 % quantiles of u1 (linear scaling: physical = u) are mean -+ 1.96 sd.
  CHECK(p.parameters[0].lower95 == Approx(truth[0] - 1.96 * sd1).margin(0.15 * sd1));
  CHECK(p.parameters[0].upper95 == Approx(truth[0] + 1.96 * sd1).margin(0.15 * sd1));
  // A log-scaled parameter: its quantiles are the unit quantiles mapped, so asymmetric.
  const Parameter t = space().parameters[1];  // a copy: space() returns a temporary
  CHECK(p.parameters[1].lower95 == Approx(unit_to_value(t, truth[1] - 1.96 * sd2)).epsilon(0.05));
  CHECK(p.parameters[1].upper95 == Approx(unit_to_value(t, truth[1] + 1.96 * sd2)).epsilon(0.05));
  // The Jacobian region of the same points and noise gives the same intervals.
  const ConfidenceRegion ci = confidence_region(space(), truth, grid(), noise);
  REQUIRE(ci.ok);
  CHECK(ci.parameters[0].lower95 == Approx(p.parameters[0].lower95).epsilon(0.05));
  CHECK(ci.parameters[1].upper95 == Approx(p.parameters[1].upper95).epsilon(0.05));
  CHECK(p.samples.size() <= 2000);
  CHECK(p.samples.size() >= 1000);
  const std::string csv = posterior_samples_csv(p, space());
  CHECK(csv.find("contact.friction[-],bonds.tensile_strength[Pa]") != std::string::npos);
  const auto j = posterior_json(p, s);
  CHECK(j.at("parameters").size() == 2);
  CHECK(j.at("ok") == true);
}

TEST_CASE("posterior filter: rounds simulate points where the posterior is; a seed repeats the chain",
          "[calibration][posterior]") {
  const std::vector<double> truth = {0.62, 0.38};
  const std::vector<double> noise = {0.05, 0.05};
  PosteriorSettings s;
  s.enabled = true;
  s.iterations = 2;
  s.points_per_iteration = 3;
  s.samples = 5000;
  s.burn_in = 2000;
  s.seed = 7;
  std::vector<std::vector<double>> asked;
  const PosteriorSimulate simulate = [&](const std::vector<std::vector<double>>& unit) {
    std::vector<std::optional<std::vector<double>>> out;
    for (const auto& u : unit) {
      asked.push_back(u);
      if (asked.size() == 2) out.push_back(std::nullopt);  // one failed evaluation
      else out.push_back(model(u));
    }
    return out;
  };
  // A coarse grid far from the truth's neighbourhood: the filter adds points near it.
  std::vector<std::pair<std::vector<double>, std::vector<double>>> coarse;
  for (double a : {0.1, 0.5, 0.9})
    for (double b : {0.1, 0.5, 0.9}) coarse.emplace_back(std::vector<double>{a, b}, model({a, b}));
  const PosteriorResult p = posterior_filter(space(), targets_at(truth), {0.5, 0.5}, coarse, noise, {0.1, 0.1}, s, simulate);
  INFO(p.message);
  REQUIRE(p.ok);
  CHECK(p.simulations == 6);
  REQUIRE(p.rounds.size() == 2);
  CHECK(p.rounds[0].failed + p.rounds[1].failed == 1);
  CHECK(p.points_used == 9 + 5);
  for (const auto& u : asked) {
    INFO(u[0] << ", " << u[1]);
    CHECK(std::abs(u[0] - truth[0]) < 0.1);  // drawn from the posterior, not the prior
    CHECK(std::abs(u[1] - truth[1]) < 0.1);
  }
  CHECK(std::abs(p.parameters[0].median - truth[0]) < 0.05);
  // The same seed: the same chain and points; another seed: another chain.
  const std::vector<std::vector<double>> first = asked;
  asked.clear();
  const PosteriorResult again = posterior_filter(space(), targets_at(truth), {0.5, 0.5}, coarse, noise, {0.1, 0.1}, s, simulate);
  CHECK(asked == first);
  CHECK(again.parameters[0].lower95 == p.parameters[0].lower95);
  asked.clear();
  s.seed = 8;
  const PosteriorResult other = posterior_filter(space(), targets_at(truth), {0.5, 0.5}, coarse, noise, {0.1, 0.1}, s, simulate);
  CHECK(other.parameters[0].lower95 != p.parameters[0].lower95);
  // Without a known noise there is no likelihood: said, not guessed.
  const PosteriorResult none = posterior_filter(space(), targets_at(truth), {0.5, 0.5}, coarse, {0.05, std::nan("")},
                                                {}, s, simulate);
  CHECK_FALSE(none.ok);
  CHECK(none.message.find("noise") != std::string::npos);
}
