// Energy conservation without dissipation: a frictionless Hertz gas in a box of line walls,
// and a bonded pair oscillating between bond tension and Hertz compression.
//
// Leapfrog keeps velocities at half steps: after a step, velocities() are v(t + dt/2) and
// positions() are x(t + dt). World::energy() adds the kinetic energy of those half-step
// velocities to the potential energy at x(t + dt), which is off by about sum F.v dt/2, an
// O(dt) artefact of the staggering, not of the dynamics (a free fall under gravity shows it
// as a steady decrease of m g^2 dt^2 / 2 per step). The tests therefore also form the
// time-centred energy
//   E_c(t) = U(x(t)) + [K(v(t - dt/2)) + K(v(t + dt/2))] / 2,
// which differs from the true energy by O(dt^2) while contacts are active and equals it
// between contacts, and for which leapfrog (a symplectic method) has no secular drift.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::particle;
using testing::step_ok;
using testing::Uniform;

LineWall wall(const char* name, Vec2 a, Vec2 b) {
  LineWall w;
  w.name = name;
  w.p1 = a;
  w.p2 = b;
  return w;
}

// A gas of n discs (radii 0.8-1.2 m, sphere mass, random velocities up to 1 m/s) in a
// size x size box of line walls. G = 1e7 Pa gives contact times of ~0.1 s and overlaps of
// a few % of the radius.
WorldSetup hertz_gas(int n, double size, uint64_t seed) {
  WorldSetup s;
  s.options.threads = 1;
  s.materials = {hertz_material(0.0, 1.0e7, 0.25, 2500.0)};
  s.walls = {wall("bottom", {0.0, 0.0}, {size, 0.0}), wall("right", {size, 0.0}, {size, size}),
             wall("top", {size, size}, {0.0, size}), wall("left", {0.0, size}, {0.0, 0.0})};
  Uniform u(seed);
  while (static_cast<int>(s.particles.size()) < n) {
    const double r = 0.8 + 0.4 * u();
    const Vec2 x{r + (size - 2.0 * r) * u(), r + (size - 2.0 * r) * u()};
    bool free = true;
    for (const ParticleInit& p : s.particles)
      if (norm(p.position - x) < p.radius + r + 0.05) free = false;
    if (!free) continue;
    s.particles.push_back(particle(x, r, {2.0 * u() - 1.0, 2.0 * u() - 1.0}));
  }
  return s;
}

struct EnergyHistory {
  double initial = 0.0;          // [J] time-centred energy at the first sample
  double max_dev_centred = 0.0;  // max |E_c - E_c(0)| / E_c(0)
  double max_dev_raw = 0.0;      // max |E - E(0)| / E(0) of World::energy().total()
  double final_dev = 0.0;        // (E_c(end) - E_c(0)) / E_c(0)
  int64_t contact_steps = 0;     // steps with at least one contact
};

// Runs `steps` steps and follows the energy. The run ends on a step without any contact, so
// the final value is pure kinetic energy and carries no O(dt^2) contact term.
EnergyHistory follow_energy(World& w, int64_t steps) {
  EnergyHistory h;
  step_ok(w);
  EnergyBreakdown prev = w.energy();
  double k_prev = prev.kinetic_translation + prev.kinetic_rotation;
  double e_raw0 = prev.total();
  double e_c0 = -1.0, e_c = 0.0;
  int64_t k = 0;
  while (true) {
    step_ok(w);
    ++k;
    const EnergyBreakdown e = w.energy();
    const double kin = e.kinetic_translation + e.kinetic_rotation;
    // Potential part at the positions after the previous step, kinetic average around them.
    e_c = prev.total() - k_prev + 0.5 * (k_prev + kin);
    if (e_c0 < 0.0) e_c0 = e_c;
    h.max_dev_centred = std::max(h.max_dev_centred, std::abs(e_c / e_c0 - 1.0));
    h.max_dev_raw = std::max(h.max_dev_raw, std::abs(e.total() / e_raw0 - 1.0));
    const bool touching = w.contact_stats().contacts + w.contact_stats().wall_contacts > 0;
    if (touching) ++h.contact_steps;
    prev = e;
    k_prev = kin;
    if (k >= steps && !touching && prev.normal_elastic == 0.0) break;
    if (k >= steps + 100000) FAIL("no step without contacts after " << k << " steps");
  }
  h.initial = e_c0;
  h.final_dev = e_c / e_c0 - 1.0;
  return h;
}

}  // namespace

TEST_CASE("A frictionless Hertz gas conserves energy", "[physics]") {
  // 16 discs in a 20 m box (area fraction 0.13), 40 s, with contacts in about a third of
  // the steps. Binary contact time t_c ~ 0.14 s (relative speed ~1 m/s, delta_max ~ 5 cm),
  // the solver's critical step estimate is 0.043 s; dt = t_c / 70 and t_c / 140.
  const std::vector<double> dts = {2e-3, 1e-3};
  std::vector<EnergyHistory> runs;
  std::vector<double> drift;
  for (double dt : dts) {
    World w(hertz_gas(16, 20.0, 12345));
    REQUIRE(w.contact_stats().contacts + w.contact_stats().wall_contacts == 0);
    w.set_time_step(dt);
    const double e_start = w.energy().total();  // purely kinetic: nothing touches
    runs.push_back(follow_energy(w, static_cast<int64_t>(40.0 / dt)));
    // The run ends without contacts, so World::energy().total() is again exact there.
    drift.push_back(w.energy().total() / e_start - 1.0);
    const EnergyHistory& h = runs.back();
    INFO("dt = " << dt << " s: drift of World::energy().total() " << drift.back()
                 << ", max |E_c - E_c0| / E_c0 = " << h.max_dev_centred
                 << ", max |E - E0| / E0 of the raw total during contacts " << h.max_dev_raw
                 << ", steps with contacts " << h.contact_steps << " of " << w.step_count());
    CHECK(h.contact_steps > 0.2 * static_cast<double>(w.step_count()));  // the gas did collide
  }
  // Measured at dt = 2e-3 / 1e-3 s: drift -3.2e-5 / +4.2e-6; max centred deviation
  // 5.0e-4 / 1.4e-4 (order 1.8); max raw deviation 8.9e-3 / 4.9e-3 (order 0.85: the O(dt)
  // staggering artefact). Bounds: a symplectic integrator has no secular drift, only the
  // error of each collision, which shrinks at least as dt^2 (head-on test: 2e-5 per
  // collision at t_c / 160); 2e-5 over the whole run at t_c / 140 leaves a factor 5 on the
  // measurement. The centred energy is within O(dt^2) of the true one while contacts are
  // active: 5e-4 at dt = 1e-3 s (factor 3.5), and halving dt must divide it by more than
  // 2^1.5.
  CHECK(std::abs(drift[1]) < 2e-5);
  CHECK(std::abs(drift[0]) < 2e-4);
  CHECK(runs[1].max_dev_centred < 5e-4);
  CHECK(runs[0].max_dev_centred / runs[1].max_dev_centred > std::pow(2.0, 1.5));
}

TEST_CASE("A bonded pair oscillating through tension and compression conserves energy",
          "[physics]") {
  // Two r = 1 m discs, bond K_n = E_b A / L = 7.9e6 N/m (tension period 2 pi sqrt(m*/K_n)
  // = 0.16 s), Hertz (G = 1e7 Pa) in compression; the pair swings between 1.5 cm of stretch
  // and 3.2 cm of overlap for 20 s without breaking. The motion is along the line of centres
  // (rotation off), a conservative nonlinear oscillator.
  std::vector<double> max_dev;
  for (double dt : {2e-3, 1e-3}) {
    WorldSetup s;
    s.options.threads = 1;
    s.options.rotation = false;
    s.materials = {hertz_material(0.0, 1.0e7, 0.25, 2500.0)};
    s.particles = {particle({0.0, 0.0}, 1.0, {-0.3, 0.0}), particle({2.0, 0.0}, 1.0, {0.3, 0.0})};
    World w(std::move(s));
    BondRule rule;
    rule.parameters.youngs_modulus = 5.0e6;
    rule.parameters.shear_modulus = 5.0e6;
    rule.parameters.tensile_strength = 1.0e9;
    rule.parameters.shear_strength = 1.0e9;
    REQUIRE(w.create_bonds(rule) == 1);
    w.set_time_step(dt);
    double e_c0 = -1.0, dev = 0.0, min_gap = 1e9, max_gap = -1e9;
    step_ok(w);
    EnergyBreakdown prev = w.energy();
    double k_prev = prev.kinetic_translation;
    for (int k = 0; k < static_cast<int>(20.0 / dt); ++k) {
      step_ok(w);
      const EnergyBreakdown e = w.energy();
      const double e_c = prev.total() - k_prev + 0.5 * (k_prev + e.kinetic_translation);
      if (e_c0 < 0.0) e_c0 = e_c;
      dev = std::max(dev, std::abs(e_c / e_c0 - 1.0));
      const double gap = norm(w.positions()[1] - w.positions()[0]) - 2.0;
      min_gap = std::min(min_gap, gap);
      max_gap = std::max(max_gap, gap);
      prev = e;
      k_prev = e.kinetic_translation;
    }
    REQUIRE(w.bonds_intact() == 1);
    // Both springs were used: the bond stretched and the contact was compressed.
    CHECK(max_gap > 0.01);
    CHECK(min_gap < -0.02);
    max_dev.push_back(dev);
    INFO("dt = " << dt << " s: max |E_c - E_c0| / E_c0 = " << dev << ", gap " << min_gap << " .. "
                 << max_gap << " m");
  }
  // Measured: 3.4e-3 (dt = 2e-3 s) and 8.1e-4 (1e-3 s), order 2.07 - the O((omega dt)^2)
  // oscillation of leapfrog's shadow energy (omega dt = 0.04 in tension), without drift.
  CHECK(max_dev[1] < 2e-3);
  CHECK(max_dev[0] / max_dev[1] > std::pow(2.0, 1.7));
}

}  // namespace demcal
