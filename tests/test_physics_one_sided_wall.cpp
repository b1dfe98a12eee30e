// One-sided line walls (solver/line_wall.h): a centre pressed through the line is pushed back.
//
// A sphere-mass disc (r = 1 m, m = 2500 (4/3) pi kg) falls on a linear floor (k = 2e6 N/m in
// series) so fast that the analytic peak overlap v / omega is 1.5 r: its centre must cross the
// line. With a one-sided floor the contact stays a linear spring beyond the line (overlap
// r + distance), so the impact is still half a period of the oscillator: peak overlap
// v / omega and rebound speed v (leapfrog errors of order (omega dt)^2, 1e-3 here). A
// two-sided floor flips its normal at the crossing and expels the disc below it. On the
// allowed side the one-sided wall computes exactly the two-sided forces: a gentle impact gives
// bitwise the same trajectory.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::linear_material;
using testing::particle;
using testing::step_ok;

constexpr double kR = 1.0;                 // [m]
constexpr double kParticleK = 3.0e6, kWallK = 6.0e6;
constexpr double kK = kParticleK * kWallK / (kParticleK + kWallK);  // 2e6 N/m
const double kMass = 2500.0 * 4.0 / 3.0 * M_PI;
const double kOmega = std::sqrt(kK / kMass);

World falling_disc(double v, int side) {
  WorldSetup s;
  s.options.threads = 1;
  s.options.rotation = false;
  s.materials = {linear_material(kParticleK, kParticleK), linear_material(kWallK, kWallK)};
  s.materials[1].name = "wall";
  LineWall floor;
  floor.name = "floor";
  floor.p1 = {-10.0, 0.0};
  floor.p2 = {10.0, 0.0};
  floor.material = 1;
  floor.side = side;
  s.walls = {floor};
  s.particles = {particle({0.0, kR + 0.01}, kR, {0.0, -v})};
  World w(std::move(s));
  w.set_time_step(M_PI / kOmega / 200.0);
  return w;
}

TEST_CASE("One-sided wall: a disc driven through the line rebounds as from a linear spring",
          "[physics]") {
  const double v = 1.5 * kR * kOmega;  // peak overlap 1.5 r
  for (int side : {0, 1}) {
    World w = falling_disc(v, side);
    double max_overlap = 0.0;
    while (w.step_count() < 100000) {
      step_ok(w);
      const double y = w.positions()[0].y;
      max_overlap = std::max(max_overlap, kR - y);
      if (y > kR + 0.01 || y < -2.0 * kR) break;
    }
    const double y = w.positions()[0].y, vy = w.velocities()[0].y;
    INFO("side " << side << ": y " << y << " m, vy " << vy << " m/s, max overlap " << max_overlap);
    if (side == 0) {
      // The two-sided floor expels the disc on its far side.
      CHECK(y < -kR);
      CHECK(vy < 0.0);
    } else {
      CHECK(y > kR);
      CHECK(vy == Approx(v).epsilon(1e-3));
      CHECK(max_overlap == Approx(v / kOmega).epsilon(1e-3));
      CHECK(max_overlap > 1.4 * kR);
    }
  }
}

TEST_CASE("One-sided wall: on its allowed side the forces are bitwise a two-sided wall's",
          "[physics]") {
  World a = falling_disc(0.5, 0), b = falling_disc(0.5, 1);
  bool same = true;
  double max_overlap = 0.0;
  for (int k = 0; k < 400; ++k) {
    step_ok(a);
    step_ok(b);
    max_overlap = std::max(max_overlap, kR - a.positions()[0].y);
    same = same && a.positions()[0] == b.positions()[0] && a.velocities()[0] == b.velocities()[0];
  }
  CHECK(max_overlap > 0.03 * kR);           // the disc has touched the floor (v / omega = 0.036 r)
  CHECK(kR - a.positions()[0].y < 0.0);     // and left it
  CHECK(same);
}

TEST_CASE("One-sided wall: side must be -1, 0 or +1", "[physics]") {
  WorldSetup s;
  s.materials = {linear_material(kParticleK, kParticleK)};
  LineWall w;
  w.name = "bad";
  w.p1 = {0.0, 0.0};
  w.p2 = {1.0, 0.0};
  w.side = 2;
  s.walls = {w};
  s.particles = {particle({0.0, 2.0}, kR)};
  CHECK_THROWS_WITH(World(std::move(s)), Catch::Contains("wall 'bad' has side 2"));
}

}  // namespace
}  // namespace demcal
