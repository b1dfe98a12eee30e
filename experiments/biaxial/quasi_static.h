// Indicators of quasi-static equilibrium of a granular assembly, used to decide when a
// preparation or confinement phase has settled and reported in the biaxial curve.
//
//   unbalanced force ratio  R = mean_i |F_i| / mean_c |f_c|
//       F_i: the resultant contact force on free particle i (no gravity in these tests),
//       f_c: the force of contact (or intact bond) c between particles. PFC's "mean
//       unbalanced force over mean contact force"; R -> 0 at static equilibrium, 1e-3 to 1e-2
//       is usual for "settled".
//   kinetic energy ratio    K / (elastic energy stored in contacts and bonds)
//   inertial number         I = gamma_dot d sqrt(rho / p)   (GDR MiDi 2004)
//       gamma_dot: shear (here axial) strain rate [1/s], d: mean particle diameter [m],
//       rho: grain density [kg/m^3], p: mean stress [Pa]. I < 1e-3 is quasi-static.
#pragma once

#include "solver/vec2.h"

namespace demcal {
class World;
}

namespace demcal::biaxial {

/// R [-] as defined above; 0 when there is no contact force at all.
double unbalanced_force_ratio(const World& world);
/// The same with only the particles of id < `particles` as the free particles (the others,
/// e.g. a membrane's discs, carry external forces that their contact forces balance).
double unbalanced_force_ratio(const World& world, int particles);
/// The same with gravity [m/s^2] in the resultant: F_i = contact force + m_i g (a heap at rest
/// under its weight has R -> 0; without g its contact forces balance the weight, not zero).
double unbalanced_force_ratio(const World& world, int particles, const Vec2& gravity);

/// Kinetic energy over elastic energy (normal, shear and bond springs) [-]; 0 when both are 0.
double kinetic_energy_ratio(const World& world);

/// I [-]; 0 when p <= 0.
double inertial_number(double strain_rate, double mean_diameter, double density,
                       double mean_stress);

}  // namespace demcal::biaxial
