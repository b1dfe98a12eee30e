// Invariance of the dynamics under a translation or a rotation of the whole scene.
//
// The same scene (a bonded, frictional block falling into a V of two line walls under
// gravity, with viscous damping) is run as given, translated, and rotated (positions,
// velocities, wall end points and gravity; spins are scalars in 2D). Mapped back, the
// trajectories must agree to rounding. Rounding cannot be avoided: a translation changes the
// last bits of every coordinate and a rotation those of every component, and the contacts
// amplify such differences (a granular assembly is chaotic), so the bound is stated relative
// to the radius and the speeds, for a run short enough that the amplification stays modest.
//
// PFC local damping acts per Cartesian degree of freedom (F_x and F_y damped separately, as
// the brief specifies), so it is invariant under translation but not under rotation; the
// rotated scene uses viscous damping, which is isotropic.
#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::hertz_material;
using testing::lattice_block;
using testing::step_ok;
using testing::Uniform;

constexpr int kSteps = 300;

WorldSetup falling_block(DampingType damping) {
  WorldSetup s;
  s.options.threads = 2;
  s.options.gravity = {0.0, -9.8};
  Material m = hertz_material(0.5, 1.0e7, 0.25, 2500.0);
  m.damping = damping;
  m.damping_coefficient = damping == DampingType::kLocal ? 0.3 : 0.002;
  s.materials = {m};
  Uniform u(99);
  s.particles = lattice_block(10, 6, 1.95, {-9.0, 8.0}, 0.9, 1.0, 0.2, 0.1, u);
  LineWall left, right;
  left.name = "left";
  left.p1 = {-40.0, 30.0};
  left.p2 = {0.0, -2.0};
  right.name = "right";
  right.p1 = {0.0, -2.0};
  right.p2 = {40.0, 30.0};
  s.walls = {left, right};
  return s;
}

// Applies an affine map to a setup: x -> map_point(x), vectors -> map_vector(v).
WorldSetup transformed(WorldSetup s, const std::function<Vec2(Vec2)>& map_point,
                       const std::function<Vec2(Vec2)>& map_vector) {
  for (ParticleInit& p : s.particles) {
    p.position = map_point(p.position);
    p.velocity = map_vector(p.velocity);
  }
  for (LineWall& w : s.walls) {
    w.p1 = map_point(w.p1);
    w.p2 = map_point(w.p2);
    w.velocity = map_vector(w.velocity);
  }
  s.options.gravity = map_vector(s.options.gravity);
  return s;
}

World run(WorldSetup s, double dt) {
  World w(std::move(s));
  BondRule rule;
  rule.region = Box{{-100.0, -100.0}, {100.0, 100.0}};
  rule.parameters.youngs_modulus = 2.0e7;
  rule.parameters.shear_modulus = 2.0e7;
  rule.parameters.tensile_strength = 1.0e5;
  rule.parameters.shear_strength = 2.0e5;
  rule.gap_tolerance = 0.05;
  REQUIRE(w.create_bonds(rule) > 50);
  w.set_time_step(dt);
  for (int k = 0; k < kSteps; ++k) step_ok(w);
  return w;
}

struct Difference {
  double position = 0.0;  // max |x' - x| / r_min
  double velocity = 0.0;  // max |v' - v| / max |v|
  double spin = 0.0;      // max |w' - w| / max |w|
};

// Differences between a reference run and a transformed one mapped back by `back`.
Difference compare(const World& ref, const World& other,
                   const std::function<Vec2(Vec2)>& back_point,
                   const std::function<Vec2(Vec2)>& back_vector) {
  Difference d;
  double v_max = 0.0, w_max = 0.0, r_min = 1e300;
  for (int i = 0; i < ref.num_particles(); ++i) {
    v_max = std::max(v_max, norm(ref.velocities()[i]));
    w_max = std::max(w_max, std::abs(ref.spins()[i]));
    r_min = std::min(r_min, ref.radii()[i]);
  }
  for (int i = 0; i < ref.num_particles(); ++i) {
    d.position = std::max(d.position, norm(back_point(other.positions()[i]) - ref.positions()[i]));
    d.velocity =
        std::max(d.velocity, norm(back_vector(other.velocities()[i]) - ref.velocities()[i]));
    d.spin = std::max(d.spin, std::abs(other.spins()[i] - ref.spins()[i]));
  }
  d.position /= r_min;
  d.velocity /= v_max;
  d.spin /= w_max;
  return d;
}

// The same bonds (as pairs of particle ids) broke at the same steps in the same modes. The
// order within one step follows the solver's internal particle order, which is spatial and
// so changes with a rotation: compare sorted lists.
bool same_break_sequence(const World& a, const World& b) {
  auto key = [](const World& w) {
    std::vector<std::tuple<int64_t, int32_t, int32_t, int>> k;
    for (const BondBreak& x : w.bond_breaks())
      k.emplace_back(x.step, std::min(x.i, x.j), std::max(x.i, x.j), static_cast<int>(x.mode));
    std::sort(k.begin(), k.end());
    return k;
  };
  return key(a) == key(b);
}

}  // namespace

// Measured after 300 steps (1.5 s, the block has hit the walls and broken ~90 bonds):
//   translation by (1234.6, -876.5) m: positions 3.8e-10 r, velocities 4.9e-10 of the largest
//   speed, spins 9.8e-10 of the largest spin;
//   rotation by 0.7 rad: 1.2e-12, 3.4e-12, 4.2e-12.
// The translated run starts with coordinate roundings of ulp(1234) = 2.3e-13 m instead of
// ulp(10) = 1.8e-15 m, hence the larger number; in both, the difference then grows by a
// factor 20-40 every 200 steps (measured over 200-600 steps), the chaos of colliding grains.
// The bounds leave a factor of about 10 on these numbers; a real asymmetry (a sign or frame
// error in a contact, a wall normal, damping that depends on the axes) gives O(1) errors.
TEST_CASE("Translating the whole scene does not change the motion", "[physics]") {
  const WorldSetup base = falling_block(DampingType::kLocal);
  const double dt = 5e-3;
  const World ref = run(base, dt);
  REQUIRE(ref.contact_stats().wall_contacts > 0);
  REQUIRE(ref.bond_breaks().size() > 0);
  const Vec2 shift{1234.5678, -876.54321};
  const World moved = run(transformed(
                              base, [&](Vec2 x) { return x + shift; }, [](Vec2 v) { return v; }),
                          dt);
  const Difference d = compare(
      ref, moved, [&](Vec2 x) { return x - shift; }, [](Vec2 v) { return v; });
  INFO("translation: position " << d.position << " r, velocity " << d.velocity << ", spin "
                                << d.spin << "; breaks " << ref.bond_breaks().size() << " vs "
                                << moved.bond_breaks().size());
  CHECK(same_break_sequence(ref, moved));
  CHECK(d.position < 1e-8);
  CHECK(d.velocity < 1e-8);
  CHECK(d.spin < 1e-8);
}

TEST_CASE("Rotating the whole scene rotates the motion", "[physics]") {
  const WorldSetup base = falling_block(DampingType::kViscous);
  const double dt = 5e-3;
  const World ref = run(base, dt);
  REQUIRE(ref.contact_stats().wall_contacts > 0);
  const double angle = 0.7;  // [rad]
  const double c = std::cos(angle), s = std::sin(angle);
  auto rot = [&](Vec2 v) { return Vec2{c * v.x - s * v.y, s * v.x + c * v.y}; };
  auto unrot = [&](Vec2 v) { return Vec2{c * v.x + s * v.y, -s * v.x + c * v.y}; };
  const World turned = run(transformed(base, rot, rot), dt);
  const Difference d = compare(ref, turned, unrot, unrot);
  INFO("rotation: position " << d.position << " r, velocity " << d.velocity << ", spin " << d.spin
                             << "; breaks " << ref.bond_breaks().size() << " vs "
                             << turned.bond_breaks().size());
  REQUIRE(ref.bond_breaks().size() > 0);
  CHECK(same_break_sequence(ref, turned));
  CHECK(d.position < 5e-11);
  CHECK(d.velocity < 5e-11);
  CHECK(d.spin < 5e-11);
}

}  // namespace demcal
