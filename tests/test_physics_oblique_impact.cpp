// Oblique impacts in the gross-sliding regime against rigid-body impulse theory with Coulomb
// friction (e.g. Maw, Barber and Fawcett 1976; Thornton 1997).
//
// While the contact point slides throughout the impact, the tangential force is mu F_n at
// every instant, so the tangential impulse is mu times the normal impulse J_n:
//   delta v_t = mu delta v_n  (opposing the slip),   delta omega = mu J_n r / I,
// with J_n = m* (1 + e) v_n and e = 1 without damping. Gross sliding lasts the whole impact
// when the initial slip speed exceeds the change of slip, which for spheres (I = 2/5 m r^2)
// is 7 mu v_n (sphere on a wall: mu 2 v_n (1 + m r^2 / I)); the scenes below use 2.4 and 9.5
// times that.
//
// The solver applies the tangential force at the middle of the overlap (lever arm
// a = r - U_n / 2, conventions.h), so the spin change lies between mu J_n (r - delta_max/2) / I
// and mu J_n r / I: delta_max / (2 r) is 0.17-0.26 % here, and the tests check that bracket
// as well as the brief's ~1 % agreement with mu J_n r / I.
//
// Measured (sphere on wall): dv_t / dv_n = mu to 3e-15, rebound speed 1.6e-7 low, spin change
// 0.14 % below mu J_n r / I (bracket 0.17 %). Two spheres: tangential impulse 0.18 % above
// mu J_n (the line of centres turns, see below), spin change 0.19 % below.
#include <cmath>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::particle;
using testing::step_ok;

constexpr double kRadius = 60.0;  // [m]
constexpr double kMu = 0.3;

double sphere_mass(double r) { return 2500.0 * 4.0 / 3.0 * M_PI * r * r * r; }

}  // namespace

TEST_CASE("Oblique sliding impact of a sphere on a line wall follows impulse theory", "[physics]") {
  const double vn = 0.5, vt = 10.0;  // approach and sliding speed [m/s]; vt / (7 mu vn) = 9.5
  WorldSetup s;
  s.options.threads = 1;  // two particles: threads would only add overhead
  s.materials = {hertz_material(kMu)};
  LineWall floor;
  floor.name = "floor";
  floor.p1 = {-5000.0, 0.0};
  floor.p2 = {5000.0, 0.0};
  s.walls = {floor};
  s.particles = {particle({0.0, kRadius + 0.05}, kRadius, {vt, -vn})};
  World w(std::move(s));
  // Contact time on a wall (m* = m, R* = R) is about 1.2 s; 400 steps per contact.
  w.set_time_step(3e-3);
  double max_overlap = 0.0;
  bool touched = false;
  while (w.step_count() < 100000) {
    step_ok(w);
    const double un = kRadius - w.positions()[0].y;
    if (un > 0.0) touched = true;
    max_overlap = std::max(max_overlap, un);
    if (touched && un < -0.01) break;
  }
  REQUIRE(touched);
  const Vec2 v = w.velocities()[0];
  const double omega = w.spins()[0];
  const double m = sphere_mass(kRadius), inertia = 0.4 * m * kRadius * kRadius;
  const double dvn = v.y - (-vn);  // > 0: the normal impulse pushes the sphere up
  const double dvt = v.x - vt;     // < 0: friction opposes the sliding to the right
  const double j_n = m * dvn;
  INFO("dv_n = " << dvn << " m/s, dv_t = " << dvt << " m/s, omega = " << omega
                 << " rad/s, max overlap = " << max_overlap << " m");

  // e = 1: the normal speed is restored (leapfrog error ~1e-5 at this step, see the head-on
  // test; 1e-3 bounds it with margin).
  CHECK(v.y == Approx(vn).epsilon(1e-3));
  // Sliding throughout: the contact point still slides forward after the impact.
  CHECK(v.x + omega * kRadius > 0.0);
  // Tangential impulse = mu normal impulse. Every contact step is at the Coulomb limit and the
  // wall's normal is exactly (0, -1), so this holds to the rounding of the sums.
  CHECK(-dvt == Approx(kMu * dvn).epsilon(1e-10));
  // Spin: friction -mu F_n x at the bottom of the sphere gives a clockwise (negative) torque
  // -r mu F_n; the sphere starts to roll to the right.
  const double omega_theory = -kMu * j_n * kRadius / inertia;
  CHECK(omega < 0.0);
  CHECK(omega == Approx(omega_theory).epsilon(0.01));
  // Lever-arm bracket (see the file comment).
  CHECK(std::abs(omega) <= std::abs(omega_theory) * (1.0 + 1e-12));
  CHECK(std::abs(omega) >= std::abs(omega_theory) * (1.0 - 0.5 * max_overlap / kRadius));
  // Against the impact speed itself (J_n = 2 m v_n for e = 1).
  CHECK(-dvt == Approx(kMu * 2.0 * vn).epsilon(1e-3));
}

TEST_CASE("Oblique sliding impact of two spinning spheres follows impulse theory", "[physics]") {
  // Head-on approach along x (relative speed vn); the slip comes from equal spins omega_0 of
  // both spheres (contact-point slip 2 omega_0 r = 5 m/s, 2.4 times 7 mu vn). The tangential
  // velocities stay small, so the line of centres turns by only ~1e-4 rad during the contact.
  const double vn = 1.0, omega0 = 2.5 / kRadius;
  WorldSetup s;
  s.options.threads = 1;  // two particles: threads would only add overhead
  s.materials = {hertz_material(kMu)};
  s.particles = {particle({0.0, 0.0}, kRadius, {0.5 * vn, 0.0}),
                 particle({2.0 * kRadius + 0.05, 0.0}, kRadius, {-0.5 * vn, 0.0})};
  s.particles[0].omega = omega0;
  s.particles[1].omega = omega0;
  World w(std::move(s));
  w.set_time_step(2e-3);  // contact time ~0.9 s
  double max_overlap = 0.0;
  bool touched = false;
  while (w.step_count() < 100000) {
    step_ok(w);
    const double un = 2.0 * kRadius - norm(w.positions()[1] - w.positions()[0]);
    if (un > 0.0) touched = true;
    max_overlap = std::max(max_overlap, un);
    if (touched && un < -0.01) break;
  }
  REQUIRE(touched);
  const Vec2 dx_end = w.positions()[1] - w.positions()[0];
  const double theta_end = std::atan2(dx_end.y, dx_end.x);  // turn of the line of centres
  const double m = sphere_mass(kRadius), inertia = 0.4 * m * kRadius * kRadius;
  const Vec2 va = w.velocities()[0], vb = w.velocities()[1];
  const double wa = w.spins()[0], wb = w.spins()[1];
  INFO("v_A = (" << va.x << ", " << va.y << "), v_B = (" << vb.x << ", " << vb.y << "), omega_A = "
                 << wa << ", omega_B = " << wb << ", max overlap = " << max_overlap
                 << " m, line of centres turned by " << theta_end << " rad");
  // Elastic: the normal velocities are exchanged (e = 1, m* = m / 2, J_n = m vn).
  CHECK(va.x == Approx(-0.5 * vn).epsilon(1e-3));
  CHECK(vb.x == Approx(0.5 * vn).epsilon(1e-3));
  CHECK(va.x == -vb.x);  // momentum conservation, exactly (pair forces are equal and opposite)
  CHECK(va.y == -vb.y);
  CHECK(wa == wb);  // the two spheres are mirror images
  const double j_n = m * (0.5 * vn - va.x);
  // The contact points of both spheres move up (+y) at A's right side and down at B's left
  // side: B slides along -t relative to A, so friction pushes A down (-y) and B up, and both
  // torques are clockwise: the spins decrease.
  //
  // Rigid-body theory keeps the normal fixed; here the friction impulse itself turns the line
  // of centres by theta_end = 2.3e-3 rad by the end of the contact, which tilts the impulses
  // against the fixed x and y axes: the ratio of the y and x impulses is mu + theta (1 + mu^2)
  // at angle theta, so it may differ from mu by at most theta_end (1 + mu^2) / mu = 0.85 %
  // (measured 0.18 %). The brief's ~1 % is checked too.
  const double tangential_ratio = -va.y / (kMu * j_n / m);
  CHECK(tangential_ratio == Approx(1.0).epsilon(0.01));
  CHECK(std::abs(tangential_ratio - 1.0) <= theta_end * (1.0 + kMu * kMu) / kMu);
  // Spin change mu J r / I: the measured J (from the x impulse) is low by at most
  // mu theta_end + theta_end^2 / 2 (the tilt), the lever arm is short by at most
  // delta_max / 2 (file comment): this brackets the ratio (measured 0.9981).
  const double d_omega = kMu * j_n * kRadius / inertia;
  for (double dw : {omega0 - wa, omega0 - wb}) {
    CHECK(dw == Approx(d_omega).epsilon(0.01));
    CHECK(dw / d_omega <= 1.0 / (1.0 - kMu * theta_end - 0.5 * theta_end * theta_end));
    CHECK(dw / d_omega >= 1.0 - 0.5 * max_overlap / kRadius);
  }
  // Still sliding at the end: the slip -(omega_A + omega_B) r + (v_B - v_A) . t keeps its sign.
  CHECK((vb.y - va.y) - (wa + wb) * kRadius < 0.0);
}

}  // namespace demcal
