// Small building blocks shared by the physics verification tests (tests/test_physics_*.cpp):
// materials with the paper's constants, and comparisons of whole particle states.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "solver/world.h"

namespace demcal::testing {

/// Hertz-Mindlin material; the paper's rock by default (brief, section 6), no damping.
inline Material hertz_material(double friction = 0.0, double shear_modulus = 2.9e9,
                               double poisson_ratio = 0.2, double density = 2500.0) {
  Material m;
  m.name = "hertz";
  m.contact = ContactLaw::kHertzMindlin;
  m.shear_modulus = shear_modulus;
  m.poisson_ratio = poisson_ratio;
  m.density = density;
  m.friction = friction;
  return m;
}

/// Linear-spring material, no damping.
inline Material linear_material(double normal_stiffness, double shear_stiffness,
                                double friction = 0.0, double density = 2500.0) {
  Material m;
  m.name = "linear";
  m.contact = ContactLaw::kLinear;
  m.normal_stiffness = normal_stiffness;
  m.shear_stiffness = shear_stiffness;
  m.density = density;
  m.friction = friction;
  return m;
}

/// A group; fix is a combination of FixFlags, velocity [m/s] and spin [rad/s] the prescribed
/// motion of the fixed components.
inline Group group(const char* name, uint8_t fix = 0, Vec2 velocity = {}, double spin = 0.0) {
  Group g;
  g.name = name;
  g.fix = fix;
  g.velocity = velocity;
  g.spin = spin;
  return g;
}

inline ParticleInit particle(Vec2 position, double radius, Vec2 velocity = {}, int group = 0,
                             int material = 0) {
  ParticleInit p;
  p.position = position;
  p.radius = radius;
  p.velocity = velocity;
  p.group = group;
  p.material = material;
  return p;
}

/// Uniform numbers in [0, 1) from a fixed-seed generator whose output sequence the C++
/// standard defines (std::uniform_real_distribution is implementation-defined).
struct Uniform {
  std::mt19937_64 gen;
  explicit Uniform(uint64_t seed) : gen(seed) {}
  double operator()() { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }
};

/// Particles on a triangular lattice of nx x ny sites with spacing `spacing` [m] starting at
/// `origin`, radii uniform in [r_lo, r_hi] [m] (overlapping where 2 r > spacing), velocities
/// uniform in [-v, v] per component [m/s] and spins in [-w, w] [rad/s].
inline std::vector<ParticleInit> lattice_block(int nx, int ny, double spacing, Vec2 origin,
                                               double r_lo, double r_hi, double v, double w,
                                               Uniform& u, int group = 0, int material = 0) {
  std::vector<ParticleInit> out;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      ParticleInit p;
      p.position = origin + Vec2{spacing * (ix + 0.5 * (iy % 2)), spacing * std::sqrt(0.75) * iy};
      p.radius = r_lo + (r_hi - r_lo) * u();
      p.velocity = {v * (2.0 * u() - 1.0), v * (2.0 * u() - 1.0)};
      p.omega = w * (2.0 * u() - 1.0);
      p.group = group;
      p.material = material;
      out.push_back(p);
    }
  return out;
}

/// One step; FAILs the test with the world's status message when the step fails.
inline void step_ok(World& w) {
  if (!w.step())
    FAIL("step " << w.step_count() << " failed: " << to_string(w.status().state) << ": "
                 << w.status().message);
}

/// Bitwise equality of two arrays of trivially copyable values.
template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0);
}

/// Bitwise equality of two break logs, field by field (the struct has padding).
inline bool same_breaks(const std::vector<BondBreak>& a, const std::vector<BondBreak>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const BondBreak &x = a[k], &y = b[k];
    if (x.step != y.step || x.bond != y.bond || x.i != y.i || x.j != y.j || x.mode != y.mode ||
        std::memcmp(&x.position, &y.position, sizeof(Vec2)) != 0)
      return false;
  }
  return true;
}

}  // namespace demcal::testing
