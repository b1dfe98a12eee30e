// The wall servo: the gain formula against hand values, the clamp, and the closed loop on a
// linear spring model (a wall pressing a spring, and a wall pressing a mass on a spring)
// converging to the target without oscillation and within the expected number of steps.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "experiments/biaxial/box_walls.h"
#include "experiments/biaxial/servo.h"
#include "solver/world.h"

using demcal::biaxial::servo_gain;
using demcal::biaxial::servo_velocity;
using demcal::biaxial::ServoOptions;
using demcal::biaxial::WallServo;

TEST_CASE("servo gain and velocity: hand values, clamp, no contacts", "[biaxial]") {
  // g = alpha A / (k dt) = 0.5 * 720000 / (5e12 * 0.05) = 1.44e-6 m/(s Pa).
  CHECK(servo_gain(5e12, 720000.0, 0.05, 0.5) == Approx(1.44e-6));
  CHECK(std::isinf(servo_gain(0.0, 1.0, 0.05, 0.5)));
  // 1 % of 10 MPa too high: the wall backs off at 0.144 m/s.
  CHECK(servo_velocity(10.1e6, 10e6, 1.44e-6, 10.0) == Approx(0.144));
  CHECK(servo_velocity(9.9e6, 10e6, 1.44e-6, 10.0) == Approx(-0.144));
  CHECK(servo_velocity(20e6, 10e6, 1.44e-6, 5.0) == 5.0);
  CHECK(servo_velocity(0.0, 10e6, 1.44e-6, 5.0) == -5.0);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(servo_velocity(0.0, 10e6, inf, 3.0) == -3.0);  // no contact: approach at the clamp
  CHECK(servo_velocity(10e6, 10e6, inf, 3.0) == 0.0);
  ServoOptions o;
  std::string err;
  CHECK(o.IsValid(&err));
  o.relaxation = 1.5;
  CHECK_FALSE(o.IsValid(&err));
}

namespace {

// A wall at x_w pressing a linear spring of stiffness k whose other end is fixed at 0:
// stress = k (x0 - x_w) / A for x_w < x0. Returns the stress history.
std::vector<double> spring_loop(double alpha, double integral_steps, int steps) {
  const double k = 2e12, area = 7.2e5, dt = 0.05, target = 10e6, x0 = 0.0;
  ServoOptions o;
  o.relaxation = alpha;
  o.integral_steps = integral_steps;
  WallServo servo(o);
  servo.set_stiffness(k, area, dt);
  double x = x0;  // wall just touching
  std::vector<double> stress;
  for (int n = 0; n < steps; ++n) {
    const double s = x < x0 ? k * (x0 - x) / area : 0.0;
    stress.push_back(s);
    x += servo.velocity(s, target, 100.0) * dt;  // outward = +x
  }
  return stress;
}

}  // namespace

TEST_CASE("servo on a linear spring converges geometrically without oscillation", "[biaxial]") {
  for (double alpha : {0.2, 0.5, 1.0}) {
    const std::vector<double> s = spring_loop(alpha, 0.0, 200);
    // Each step removes exactly alpha of the error: monotone approach from below.
    for (std::size_t n = 1; n < s.size(); ++n) {
      CHECK(s[n] >= s[n - 1]);
      CHECK(s[n] <= 10e6 * (1.0 + 1e-12));
    }
    const double error_10 = 1.0 - s[10] / 10e6;
    CHECK(error_10 == Approx(std::pow(1.0 - alpha, 10)).margin(1e-12));
    CHECK(s.back() == Approx(10e6).epsilon(1e-9));
  }
  // With integral action the loop still settles (no sustained oscillation).
  const std::vector<double> s = spring_loop(0.5, 50.0, 3000);
  CHECK(s.back() == Approx(10e6).epsilon(1e-6));
}

TEST_CASE("servo on a mass-spring chain settles without oscillation", "[biaxial]") {
  // A wall presses particle 1 (mass m) through a contact spring k_c; the particle is held by a
  // softer spring k_s to a fixed base: the wall contact is stiffer than the specimen behind
  // it, as in a DEM specimen. Local damping 0.4 as in the paper, dt 0.3 sqrt(m / k_c).
  const double m = 2.26e9, kc = 5e10, ks = 5e9, area = 1e4, target = 1e6;
  const double dt = 0.3 * std::sqrt(m / kc);
  ServoOptions o;
  o.velocity_feed_forward = false;
  WallServo servo(o);
  servo.set_stiffness(kc, area, dt);
  double xw = 0.0, xp = 0.0, vp = 0.0;  // wall touching the particle, everything at rest
  int crossings = 0;  // sign changes of the error beyond 0.1 % of the target
  double prev = -1.0, s = 0.0, overshoot = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double fc = xw > xp ? kc * (xw - xp) : 0.0;  // the wall (left) pushes towards +x
    s = fc / area;
    double f = fc - ks * xp;
    f -= 0.4 * std::abs(f) * (vp > 0 ? 1.0 : (vp < 0 ? -1.0 : 0.0));
    vp += f / m * dt;
    xp += vp * dt;
    const double v_out = servo.velocity(s, target, 1e3);
    xw -= v_out * dt;  // outward = -x for this wall
    const double e = s / target - 1.0;
    if (std::abs(e) > 1e-3) {
      if (prev * e < 0.0) ++crossings;
      prev = e;
    }
    overshoot = std::max(overshoot, e);
  }
  CHECK(s == Approx(target).epsilon(1e-9));
  CHECK(crossings == 0);     // approaches from below: no oscillation
  CHECK(overshoot < 1e-6);
}

TEST_CASE("wall contact stiffness is the sum of the Hertz tangent stiffnesses", "[biaxial]") {
  demcal::WorldSetup setup;
  demcal::Material m;
  m.name = "rock";
  m.shear_modulus = 2.9e9;
  m.poisson_ratio = 0.2;
  m.density = 2500.0;
  setup.materials = {m};
  demcal::ParticleInit a, b;
  a.position = {100.0, 58.0};  // overlap 2 m with the bottom wall at y = 0 (r = 60)
  a.radius = 60.0;
  b.position = {300.0, 79.0};  // overlap 1 m (r = 80)
  b.radius = 80.0;
  b.velocity = {0.0, -0.2};
  setup.particles = {a, b};
  setup.walls = demcal::biaxial::make_box_walls({0.0, 1000.0, 0.0, 1000.0}, 100.0, 0);
  demcal::World world(std::move(setup));
  const double cn = 2.0 * 2.9e9 * std::sqrt(2.0) / (3.0 * 0.8);
  const double ka = 1.5 * cn * std::sqrt(2.0 * 60.0 * 2.0), kb = 1.5 * cn * std::sqrt(2.0 * 80.0 * 1.0);
  CHECK(demcal::biaxial::wall_contact_stiffness(world, demcal::biaxial::kBottom) == Approx(ka + kb));
  CHECK(demcal::biaxial::wall_contact_stiffness(world, demcal::biaxial::kTop) == 0.0);
  const auto c = demcal::biaxial::wall_contacts(world, demcal::biaxial::kBottom, {0.0, -1.0});
  CHECK(c.count == 2);
  CHECK(c.particle_velocity == Approx(0.2 * kb / (ka + kb)));  // outward (down) positive
  const auto near = demcal::biaxial::particles_near_wall(world, demcal::biaxial::kBottom, 10.0);
  CHECK(near == std::vector<int>{0, 1});
}
