// Head-on impact of two identical elastic spheres under the Hertz law, against Hertz theory,
// and the convergence of the leapfrog integrator in dt.
//
// The brief's PFC form is classical Hertz for identical particles. With R~ = 2 R_A R_B /
// (R_A + R_B) = 2 R* (R* = R_A R_B / (R_A + R_B) = R/2) and E = 2 G (1 + nu),
//   E* = E / (2 (1 - nu^2)) = 2 G (1 + nu) / (2 (1 - nu)(1 + nu)) = G / (1 - nu),
//   F_n = [2 G sqrt(2 R~) / (3 (1 - nu))] U^(3/2) = [2 G 2 sqrt(R*) / (3 (1 - nu))] U^(3/2)
//       = (4/3) E* sqrt(R*) U^(3/2),
// which is Hertz's law. Energy conservation, (1/2) m* v^2 = (2/5) (4/3) E* sqrt(R*) delta^(5/2),
// gives the maximum overlap
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),   m* = m/2,
// and the contact lasts t_c = 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2))
//                          = 2.9432752 delta_max / v;
// the rebound speed equals the impact speed.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "solver/hertz_mindlin.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::particle;
using testing::step_ok;

constexpr double kRadius = 60.0;  // [m]
constexpr double kSpeed = 2.0;    // relative impact speed [m/s]
constexpr double kG = 2.9e9, kNu = 0.2, kRho = 2500.0;
constexpr double kContactConstant = 2.9432751843;  // 2 int_0^1 dx / sqrt(1 - x^2.5)

struct Impact {
  double max_overlap = 0.0;    // [m]
  double duration = 0.0;       // [s]
  double rebound_speed = 0.0;  // [m/s]
};

struct Theory {
  double max_overlap, duration;
};

Theory hertz_theory() {
  const double m = kRho * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius;
  const double m_eff = 0.5 * m, r_eff = 0.5 * kRadius;
  const double e_modulus = 2.0 * kG * (1.0 + kNu);
  const double e_eff = e_modulus / (2.0 * (1.0 - kNu * kNu));
  const double dmax =
      std::pow(15.0 * m_eff * kSpeed * kSpeed / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  return {dmax, kContactConstant * dmax / kSpeed};
}

// Runs the impact at time step dt [s]. The spheres start 0.1 m apart and approach with
// +-v/2. Between two samples the leapfrog positions move linearly in time (x += v dt), so the
// contact start and end are found exactly by linear interpolation of the overlap; the maximum
// overlap is refined by a parabola through the three samples around it.
Impact run_impact(double dt) {
  WorldSetup s;
  s.options.threads = 1;       // two particles: threads would only add overhead
  s.options.rotation = false;  // a central impact without friction exerts no torque
  s.materials = {hertz_material(0.0, kG, kNu, kRho)};
  s.particles = {particle({0.0, 0.0}, kRadius, {0.5 * kSpeed, 0.0}),
                 particle({2.0 * kRadius + 0.1, 0.0}, kRadius, {-0.5 * kSpeed, 0.0})};
  World w(std::move(s));
  w.set_time_step(dt);
  auto overlap = [&] { return 2.0 * kRadius - norm(w.positions()[1] - w.positions()[0]); };
  std::vector<double> u{overlap()};
  while (w.step_count() < 100000) {
    step_ok(w);
    u.push_back(overlap());
    if (u.size() > 2 && u[u.size() - 2] > 0.0 && u.back() <= 0.0) break;
  }
  REQUIRE(u.back() <= 0.0);
  const std::size_t k_max = std::max_element(u.begin(), u.end()) - u.begin();
  Impact r;
  const double a = u[k_max - 1], b = u[k_max], c = u[k_max + 1];
  r.max_overlap = b + (c - a) * (c - a) / (8.0 * (2.0 * b - a - c));
  std::size_t k_in = 1;
  while (u[k_in] <= 0.0) ++k_in;
  const std::size_t k_out = u.size() - 1;
  const double t_in = dt * (static_cast<double>(k_in) - u[k_in] / (u[k_in] - u[k_in - 1]));
  const double t_out = dt * (static_cast<double>(k_out) - u[k_out] / (u[k_out] - u[k_out - 1]));
  r.duration = t_out - t_in;
  r.rebound_speed = norm(w.velocities()[1] - w.velocities()[0]);
  return r;
}

}  // namespace

TEST_CASE("Hertz normal impact of two identical spheres matches Hertz theory", "[physics]") {
  const Theory th = hertz_theory();
  // Cross-check the PFC constant against E*: (4/3) E* sqrt(R*) == C_n sqrt(R~).
  const double e_eff = 2.0 * kG * (1.0 + kNu) / (2.0 * (1.0 - kNu * kNu));
  CHECK(4.0 / 3.0 * e_eff * std::sqrt(0.5 * kRadius) ==
        Approx(hertz::normal_constant(kG, kNu) * std::sqrt(hertz::brief_radius(kRadius, kRadius)))
            .epsilon(1e-14));
  INFO("theory: delta_max = " << th.max_overlap << " m, t_c = " << th.duration << " s");

  // Time steps t_c / N. The solver's critical-step estimate for this contact is about
  // sqrt(m / k_n(delta_max)) = 0.28 s = t_c / 2.8, so N >= 20 is always stable.
  const std::vector<int> steps_per_contact = {20, 40, 80, 160};
  std::vector<double> err_overlap, err_duration, err_speed;
  std::ostringstream log;
  for (int n : steps_per_contact) {
    const Impact r = run_impact(th.duration / n);
    err_overlap.push_back(std::abs(r.max_overlap / th.max_overlap - 1.0));
    err_duration.push_back(std::abs(r.duration / th.duration - 1.0));
    err_speed.push_back(std::abs(r.rebound_speed / kSpeed - 1.0));
    log << "N = " << n << ": delta_max err " << err_overlap.back() << ", t_c err "
        << err_duration.back() << ", rebound err " << err_speed.back() << "\n";
  }
  INFO(log.str());
  // At the finest step (dt = t_c / 160) the simulation matches theory to better than 0.5 %,
  // the requirement. Measured: delta_max 1.8e-5, t_c 2.0e-5, rebound speed 1.6e-6. The error
  // is second order, about 0.5 (dt / t_c)^2 (0.9e-3 and 1.2e-3 at N = 20), so a second,
  // sharper bound of 1e-4 at N = 160 still leaves a factor 5 and catches a loss of accuracy.
  CHECK(err_overlap.back() < 5e-3);
  CHECK(err_duration.back() < 5e-3);
  CHECK(err_speed.back() < 5e-3);
  CHECK(err_overlap.back() < 1e-4);
  CHECK(err_duration.back() < 1e-4);
  CHECK(err_speed.back() < 1e-4);

  // Observed order p: least-squares slope of log(error) against log(dt). Leapfrog is second
  // order; the non-smooth onset of the Hertz force (F ~ U^1.5, a missed partial step costs an
  // impulse ~ dt^2.5) does not spoil that. Measured p = 1.90 (delta_max) and 1.98 (t_c); the
  // step-to-step orders are 1.87 / 1.81 / 2.06 and 1.98 / 1.96 / 2.01. The rebound-speed error
  // (4e-4, 4.7e-6, 5.3e-6, 1.6e-6) depends on where the contact starts within a step and has
  // no clean order, so it is only bounded above.
  auto fitted_order = [&](const std::vector<double>& e) {
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    const double n = static_cast<double>(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) {
      const double x = std::log(1.0 / steps_per_contact[k]), y = std::log(e[k]);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  const double p_overlap = fitted_order(err_overlap), p_duration = fitted_order(err_duration);
  INFO("fitted order: delta_max " << p_overlap << ", t_c " << p_duration);
  CHECK(p_overlap == Approx(2.0).margin(0.2));
  CHECK(p_duration == Approx(2.0).margin(0.1));
}

}  // namespace demcal
