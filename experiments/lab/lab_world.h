// The World of a lab test and the tables every lab test writes.
//
// make_lab_world(): the particles of a prepared specimen (their positions, velocities, spins
// and radii), material 0 = the DEM material's contact (DemMaterial::contact_material, friction
// 0 while the bonds are made, then the working friction), material 1 = the platens' (the same
// law with friction wall_friction), the walls given (the platens, platens.h), the material's
// mass model (with the disc model the material's thickness is the discs'), and bonds between
// touching particles by the material's bond rule (gap tolerance and
// DemMaterial::bond_parameters(stress thickness)) at the state given, i.e. at the state of the
// specimen's compaction as the biaxial test does by default. The lateral walls of the
// compaction box are not part of this World: the lab tests are unconfined, and building the
// World without them is the same as removing them at the instant of bonding.
// Detached particles: an unconfined specimen is the largest cluster of particles joined by
// bonds. The particles outside it (rattlers of the packing without a bond, small bonded
// groups at the surface) are held by nothing once the box is gone: they drift off with their
// velocity, spoil the lateral gauge and leave the domain. They are removed before the test
// (LabWorldInfo::detached_removed). Particles that leave the domain later (fragments after
// the failure) are removed too (LostParticlePolicy::kRemove) and counted.
//
// Tables (lab_test.h Curve, written by write_lab_outputs):
//   breaks:    step[-], x[m], y[m], mode[-]   every bond break since the bonding: the World
//              step before which it broke, the contact point (midpoint of the centres) and
//              the mode, 0 = tension, 1 = shear, 2 = compression (crushed);
//   particles: x[m], y[m], radius[m]          the active particles at the end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/biaxial/specimen.h"
#include "experiments/lab/lab_test.h"
#include "solver/world.h"

namespace demcal::lab {

struct LabWorldOptions {
  double wall_friction = 0.0;  ///< friction of the platens [-], >= 0
  int threads = 1;             ///< OpenMP threads; 0 = the OpenMP default
  /// WorldOptions::energy_growth_factor [-]; as in the biaxial test (biaxial_test.h: a bond
  /// failure in a quiet specimen multiplies the kinetic energy by 1e3-1e4 without any
  /// numerical instability). Default 1e8.
  double energy_growth_factor = 1e8;
};

struct LabWorldInfo {
  int64_t bonds_created = 0;  ///< bonds made at the state given [-]
  int detached_removed = 0;   ///< particles outside the largest bonded cluster, removed [-]
};

/// The World described in the file comment; `info` (may be null) receives its figures.
/// Throws std::invalid_argument when the World cannot be built (invalid material values).
World make_lab_world(const DemMaterial& material, const std::vector<biaxial::SpecimenParticle>& particles,
                     std::vector<LineWall> walls, double stress_thickness, const LabWorldOptions& options,
                     LabWorldInfo* info);

/// Ids of the active particles outside the largest cluster of particles joined by intact
/// bonds (ties: the cluster of the smallest id). Every particle when there is no bond.
std::vector<int> detached_particles(const World& world);

/// The breaks table (file comment) of world.bond_breaks()[from...].
Curve breaks_table(const World& world, std::size_t from = 0);
/// The particles table (file comment).
Curve particles_table(const World& world);

/// Counts the breaks recorded since `seen` (advanced) by mode.
void count_breaks(const World& world, std::size_t& seen, int64_t& tension, int64_t& shear);

/// Extent of particles [m]: min(x - r), max(x + r), min(y - r), max(y + r).
struct Extent {
  double left = 0.0, right = 0.0, bottom = 0.0, top = 0.0;
};
Extent particle_extent(const std::vector<biaxial::SpecimenParticle>& particles);
/// The same of the active particles of `world`.
Extent active_extent(const World& world);

}  // namespace demcal::lab
