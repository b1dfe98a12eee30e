#include "experiments/biaxial/quasi_static.h"

#include <algorithm>
#include <cmath>

#include "solver/world.h"

namespace demcal::biaxial {

double unbalanced_force_ratio(const World& world) {
  return unbalanced_force_ratio(world, world.num_particles());
}

double unbalanced_force_ratio(const World& world, int particles) {
  return unbalanced_force_ratio(world, particles, Vec2{});
}

double unbalanced_force_ratio(const World& world, int particles, const Vec2& gravity) {
  double contact_sum = 0.0;
  int64_t contact_count = 0;
  for (const ContactView& c : world.contacts()) {
    contact_sum += norm(c.force_on_i);
    ++contact_count;
  }
  const auto& force = world.contact_forces();
  const auto& mass = world.masses();
  const auto& group = world.particle_groups();
  const auto& groups = world.groups();
  double unbalanced_sum = 0.0;
  int64_t free_count = 0;
  for (int i = 0; i < std::min(particles, world.num_particles()); ++i) {
    if (!world.active(i) || (groups[group[i]].fix & (kFixX | kFixY)) == (kFixX | kFixY)) continue;
    unbalanced_sum += norm(force[i] + mass[i] * gravity);
    ++free_count;
  }
  if (contact_count == 0 || contact_sum <= 0.0 || free_count == 0) return 0.0;
  return (unbalanced_sum / static_cast<double>(free_count)) /
         (contact_sum / static_cast<double>(contact_count));
}

double kinetic_energy_ratio(const World& world) {
  const EnergyBreakdown e = world.energy();
  const double kinetic = e.kinetic_translation + e.kinetic_rotation;
  const double elastic = e.normal_elastic + e.shear_elastic + e.bond_elastic;
  if (elastic <= 0.0) return kinetic > 0.0 ? INFINITY : 0.0;
  return kinetic / elastic;
}

double inertial_number(double strain_rate, double mean_diameter, double density,
                       double mean_stress) {
  if (!(mean_stress > 0.0)) return 0.0;
  return std::abs(strain_rate) * mean_diameter * std::sqrt(density / mean_stress);
}

}  // namespace demcal::biaxial
