// The linear contact law: a head-on impact is half a period of a harmonic oscillator.
//
// For the linear law F_n = k U_n with effective mass m* the contact lasts
//   t_c = pi sqrt(m* / k),
// the overlap peaks at delta_max = v sqrt(m* / k) and the rebound speed equals the impact
// speed. The pair stiffness follows the mixing rule of material.h (springs in series,
// k = k_a k_b / (k_a + k_b)): two particles of one material with k_n give k = k_n / 2. A
// particle on a line wall has m* = m and k mixed from its own and the wall's material.
// Leapfrog integrates the oscillator with the frequency (2 / dt) asin(omega dt / 2), i.e. the
// half period comes out short by (omega dt)^2 / 24 to leading order: the test checks that
// number, not only a loose tolerance. Its discrete invariant
//   (1/2) m* v(t - dt/2) v(t + dt/2) + (1/2) k x(t)^2 = (1/2) m* v^2
// puts the sampled amplitude between v / omega and (v / omega)(1 + (omega dt)^2 / 8) (at a
// turning point v(t -+ dt/2) = -+ omega A dt / 2).
//
// Measured: the contact duration equals leapfrog's half period to 1e-9 (the partial steps at
// entry and exit cancel), its error against pi sqrt(m*/k) is 6.6e-4, 1.7e-4, 4.1e-5 at
// N = 25, 50, 100 steps per contact (order 2.00); delta_max is 1.2e-3, 1.5e-4, 1.6e-6 above
// v / omega (bounds 2.0e-3, 4.9e-4, 1.2e-4); rebound speeds 1.0e-4, 9e-6, 2.4e-7 low.
#include <algorithm>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::linear_material;
using testing::particle;
using testing::step_ok;

constexpr double kRadius = 1.0;  // [m]

struct Impact {
  double max_overlap = 0.0, duration = 0.0, rebound_speed = 0.0;
};

// Same measurement as the Hertz test: crossings by linear interpolation (exact for leapfrog
// positions), the peak by a parabola through the three samples around it.
template <class Overlap, class Speed>
Impact measure(World& w, Overlap overlap, Speed speed) {
  const double dt = w.time_step();
  std::vector<double> u{overlap()};
  while (w.step_count() < 1000000) {
    step_ok(w);
    u.push_back(overlap());
    if (u.size() > 2 && u[u.size() - 2] > 0.0 && u.back() <= 0.0) break;
  }
  REQUIRE(u.back() <= 0.0);
  const std::size_t k_max = std::max_element(u.begin(), u.end()) - u.begin();
  const double a = u[k_max - 1], b = u[k_max], c = u[k_max + 1];
  Impact r;
  r.max_overlap = b + (c - a) * (c - a) / (8.0 * (2.0 * b - a - c));
  std::size_t k_in = 1;
  while (u[k_in] <= 0.0) ++k_in;
  const std::size_t k_out = u.size() - 1;
  const double t_in = dt * (static_cast<double>(k_in) - u[k_in] / (u[k_in] - u[k_in - 1]));
  const double t_out = dt * (static_cast<double>(k_out) - u[k_out] / (u[k_out] - u[k_out - 1]));
  r.duration = t_out - t_in;
  r.rebound_speed = speed();
  return r;
}

}  // namespace

TEST_CASE("Linear law: two spheres bounce for half a period pi sqrt(m*/k)", "[physics]") {
  const double k_material = 4.0e6, v = 0.5;    // [N/m], relative speed [m/s]
  const double m = 2500.0 * 4.0 / 3.0 * M_PI;  // r = 1 m sphere
  const double m_eff = 0.5 * m, k = 0.5 * k_material;
  const double omega = std::sqrt(k / m_eff);
  const double t_c = M_PI / omega, dmax = v / omega;  // 0.161 s, 0.0256 m
  std::vector<double> err_duration;
  for (int n : {25, 50, 100}) {
    const double dt = t_c / n;
    WorldSetup s;
    s.options.threads = 1;
    s.options.rotation = false;
    s.materials = {linear_material(k_material, 0.5 * k_material)};
    s.particles = {particle({0.0, 0.0}, kRadius, {0.5 * v, 0.0}),
                   particle({2.0 * kRadius + 0.01, 0.0}, kRadius, {-0.5 * v, 0.0})};
    World w(std::move(s));
    w.set_time_step(dt);
    const Impact r = measure(
        w, [&] { return 2.0 * kRadius - norm(w.positions()[1] - w.positions()[0]); },
        [&] { return norm(w.velocities()[1] - w.velocities()[0]); });
    // Leapfrog's half period: pi / omega_dt with omega_dt = (2 / dt) asin(omega dt / 2).
    const double t_leapfrog = M_PI * dt / (2.0 * std::asin(0.5 * omega * dt));
    const double leading = (omega * dt) * (omega * dt) / 24.0;
    INFO("N = " << n << ": t_c " << r.duration << " s (theory " << t_c << ", leapfrog "
                << t_leapfrog << "), delta_max " << r.max_overlap << " m (theory " << dmax
                << "), rebound " << r.rebound_speed << " m/s");
    err_duration.push_back(std::abs(r.duration / t_c - 1.0));
    // The measured half period is leapfrog's, up to the partial steps at entry and exit.
    CHECK(r.duration == Approx(t_leapfrog).epsilon(0.05 * leading));
    CHECK(r.duration < t_c);
    CHECK(std::abs(r.max_overlap / dmax - 1.0) <= 3.0 * leading);  // (omega dt)^2 / 8
    CHECK(r.rebound_speed == Approx(v).epsilon(leading));
  }
  // Second order in dt.
  CHECK(std::log2(err_duration[0] / err_duration[1]) == Approx(2.0).margin(0.1));
  CHECK(std::log2(err_duration[1] / err_duration[2]) == Approx(2.0).margin(0.1));
  CHECK(err_duration.back() < 5e-3);
}

TEST_CASE("Linear law: a sphere bouncing on a line wall (m* = m, stiffnesses in series)",
          "[physics]") {
  const double k_particle = 3.0e6, k_wall = 6.0e6, v = 0.5;
  const double k = k_particle * k_wall / (k_particle + k_wall);  // 2e6 N/m
  const double m = 2500.0 * 4.0 / 3.0 * M_PI;
  const double omega = std::sqrt(k / m);
  const double t_c = M_PI / omega;  // 0.229 s
  const double dt = t_c / 100;
  WorldSetup s;
  s.options.threads = 1;
  s.options.rotation = false;
  s.materials = {linear_material(k_particle, k_particle), linear_material(k_wall, k_wall)};
  s.materials[1].name = "wall";
  LineWall floor;
  floor.name = "floor";
  floor.p1 = {-10.0, 0.0};
  floor.p2 = {10.0, 0.0};
  floor.material = 1;
  s.walls = {floor};
  s.particles = {particle({0.0, kRadius + 0.01}, kRadius, {0.0, -v})};
  World w(std::move(s));
  w.set_time_step(dt);
  const Impact r = measure(
      w, [&] { return kRadius - w.positions()[0].y; }, [&] { return w.velocities()[0].y; });
  const double leading = (omega * dt) * (omega * dt) / 24.0;  // 4.1e-5
  const double t_leapfrog = M_PI * dt / (2.0 * std::asin(0.5 * omega * dt));
  INFO("t_c " << r.duration << " s (theory " << t_c << "), delta_max " << r.max_overlap
              << " m (theory " << v / omega << "), rebound " << r.rebound_speed);
  CHECK(r.duration == Approx(t_leapfrog).epsilon(0.05 * leading));
  CHECK(std::abs(r.max_overlap * omega / v - 1.0) <= 3.0 * leading);
  CHECK(r.rebound_speed == Approx(v).epsilon(leading));
}

}  // namespace demcal
