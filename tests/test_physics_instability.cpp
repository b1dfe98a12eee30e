// A run that goes wrong says so: too large a time step gives status kUnstable with a message
// (and never hands out non-finite positions as a good state); a particle leaving the domain
// stops the run (kParticleLost) or is removed, as the policy says.
#include <algorithm>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "solver/cancellation.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::lattice_block;
using testing::particle;
using testing::step_ok;
using testing::Uniform;

// A compressed 20 x 20 block at rest, no gravity, in a closed box of line walls around its
// bounding box. Default: radii 0.9-1.1 m on a 1.9 m lattice, overlaps up to 0.3 m.
WorldSetup compressed_block(double spacing = 1.9, double r_lo = 0.9, double r_hi = 1.1) {
  WorldSetup s;
  s.options.threads = 2;
  s.materials = {hertz_material(0.3, 1.0e7, 0.25, 2500.0)};
  Uniform u(5);
  s.particles = lattice_block(20, 20, spacing, {0.0, 0.0}, r_lo, r_hi, 0.0, 0.0, u);
  Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
  for (const ParticleInit& p : s.particles) {
    lo = Vec2{std::min(lo.x, p.position.x - p.radius), std::min(lo.y, p.position.y - p.radius)};
    hi = Vec2{std::max(hi.x, p.position.x + p.radius), std::max(hi.y, p.position.y + p.radius)};
  }
  auto wall = [](Vec2 a, Vec2 b) {
    LineWall w;
    w.p1 = a;
    w.p2 = b;
    return w;
  };
  s.walls = {wall(lo, {hi.x, lo.y}), wall({hi.x, lo.y}, hi), wall(hi, {lo.x, hi.y}),
             wall({lo.x, hi.y}, lo)};
  return s;
}

bool all_finite(const World& w) {
  for (int i = 0; i < w.num_particles(); ++i)
    if (!is_finite(w.positions()[i]) || !is_finite(w.velocities()[i]) ||
        !std::isfinite(w.spins()[i]))
      return false;
  return true;
}

// Steps until the world fails or max_steps; every state reported as ok must be finite.
void run_until_failure(World& w, int max_steps) {
  while (w.step_count() < max_steps) {
    const bool ok = w.step();
    REQUIRE(ok == w.status().ok());
    if (!ok) break;
    REQUIRE(all_finite(w));
  }
}

}  // namespace

TEST_CASE("A time step far above the critical one is reported as unstable", "[physics]") {
  // 50 x critical on the strongly compressed block: the first step throws particles by many
  // radii. 4 x critical on a gently compressed one (overlaps <= 1 cm, 1 % of r): the motion
  // starts small and the instability of leapfrog beyond omega dt = 2 (amplification ~14 per
  // step at omega dt = 4) has to build up before a check catches it.
  struct Case {
    const char* name;
    double factor, spacing, r_lo, r_hi;
  };
  for (const Case& c : {Case{"50 x critical, strong compression", 50.0, 1.9, 0.9, 1.1},
                        Case{"4 x critical, gentle compression", 4.0, 1.99, 0.995, 1.0}}) {
    DYNAMIC_SECTION(c.name) {
      World w(compressed_block(c.spacing, c.r_lo, c.r_hi));
      const double dt_crit = w.critical_time_step();
      w.set_time_step(c.factor * dt_crit);
      run_until_failure(w, 20000);
      INFO("critical step " << dt_crit << " s, failed at step " << w.status().step << ": "
                            << w.status().message);
      REQUIRE(w.status().state == WorldState::kUnstable);
      CHECK(std::string(to_string(w.status().state)) == "unstable");
      CHECK(w.status().message.find("time step") != std::string::npos);
      CHECK(w.status().step == w.step_count() - 1);  // the failing step is counted
      CHECK(w.status().particle >= -1);
      CHECK(w.status().particle < w.num_particles());
      // A failed world refuses to go on.
      const int64_t steps = w.step_count();
      CHECK_FALSE(w.step());
      CHECK(w.step_count() == steps);
      CHECK(w.status().state == WorldState::kUnstable);
    }
  }
}

TEST_CASE("The same scene at 0.5 x the critical step stays stable", "[physics]") {
  World w(compressed_block());
  w.set_time_step(0.5 * w.critical_time_step());
  run_until_failure(w, 3000);
  INFO(w.status().message);
  CHECK(w.status().ok());
  CHECK(w.step_count() == 3000);
}

TEST_CASE("A particle leaving the domain stops the run or is removed", "[physics]") {
  // Ten resting discs and one flying off to the right at 4 m/s (0.02 radii per step, far below
  // the step limit). The automatic domain is the bounding box grown by half its size on each
  // side: here x up to 20 + 0.5 * 22 = 31 m, so the flyer leaves it after about 2.6 s.
  auto scene = [](LostParticlePolicy policy) {
    WorldSetup s;
    s.options.threads = 1;
    s.options.lost_particles = policy;
    s.options.gravity = {0.0, 0.0};
    s.materials = {hertz_material(0.3, 1.0e7, 0.25, 2500.0)};
    for (int k = 0; k < 10; ++k) s.particles.push_back(particle({2.0 * k, 0.0}, 1.0));
    s.particles.push_back(particle({20.0, 3.0}, 1.0, {4.0, 0.0}));
    return s;
  };
  const double dt = 5e-3;
  const int flyer = 10;

  SECTION("policy stop") {
    World w(scene(LostParticlePolicy::kStop));
    w.set_time_step(dt);
    const Box domain = w.domain();
    run_until_failure(w, 5000);
    INFO(w.status().message);
    REQUIRE(w.status().state == WorldState::kParticleLost);
    CHECK(w.status().particle == flyer);
    CHECK_FALSE(domain.contains(w.status().position));
    CHECK(w.status().message.find("left the domain") != std::string::npos);
    // It left at the expected time: x(t) = 20 + 4 t crosses the domain edge.
    const double t_exit = (domain.hi.x - 20.0) / 4.0;
    CHECK(static_cast<double>(w.status().step + 1) * dt == Approx(t_exit).margin(dt));
    CHECK(w.num_active() == 11);
    CHECK_FALSE(w.step());
  }

  SECTION("policy remove") {
    World w(scene(LostParticlePolicy::kRemove));
    w.set_time_step(dt);
    run_until_failure(w, 2000);
    INFO(w.status().message);
    CHECK(w.status().ok());
    CHECK(w.step_count() == 2000);  // the run went on
    CHECK(w.num_active() == 10);
    CHECK_FALSE(w.active(flyer));
    for (int i = 0; i < flyer; ++i) CHECK(w.active(i));
    // The remaining particles are untouched: they rest where they started.
    for (int i = 0; i < flyer; ++i) CHECK(w.positions()[i] == w.initial_positions()[i]);
    // The removed particle carries no energy any more.
    CHECK(w.kinetic_energy() == 0.0);
  }
}

}  // namespace demcal

namespace demcal {

TEST_CASE("A cancellation request fails the next step without computing it", "[physics]") {
  // solver/cancellation.h: what the Python module's Ctrl-C uses to stop every simulation.
  World w(compressed_block());
  w.set_time_step(0.1 * w.critical_time_step());
  for (int k = 0; k < 10; ++k) REQUIRE(w.step());
  const std::vector<Vec2> before(w.positions().begin(), w.positions().end());
  request_cancellation();
  const bool stepped = w.step();
  clear_cancellation();
  CHECK_FALSE(stepped);
  CHECK(w.status().state == WorldState::kCancelled);
  CHECK(w.status().message.find("cancelled at step 10") != std::string::npos);
  CHECK(w.step_count() == 10);
  for (int i = 0; i < w.num_particles(); ++i) {
    CHECK(w.positions()[i].x == before[i].x);
    CHECK(w.positions()[i].y == before[i].y);
  }
  // The request cleared, the same World goes on, bitwise as one never cancelled.
  World b(compressed_block());
  b.set_time_step(0.1 * b.critical_time_step());
  for (int k = 0; k < 10; ++k) REQUIRE(w.step());
  for (int k = 0; k < 20; ++k) REQUIRE(b.step());
  REQUIRE(w.step_count() == 20);
  for (int i = 0; i < w.num_particles(); ++i) {
    CHECK(w.positions()[i].x == b.positions()[i].x);
    CHECK(w.velocities()[i].y == b.velocities()[i].y);
  }
}

}  // namespace demcal
