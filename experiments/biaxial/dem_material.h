// A DEM rock material: everything that defines the micro-mechanics of a bonded granular rock,
// and nothing about a particular test. It is what the calibration varies and writes, what the
// biaxial test (biaxial_test.h) and the shortening model take, and what a material file
// (material_file.h, data/materials/*.toml) stores.
//
//   - the particle contact law: Hertz-Mindlin in the PFC form of the brief (G, nu; see
//     solver/hertz_mindlin.h), grain density, working friction, damping;
//   - the bonds (solver/bond.h): E_b, G_b, T, C, length convention, shear criterion, and the
//     gap tolerance of the bond rule;
//   - the particle sizes (radii and number fractions) and the mass model;
//   - the out-of-plane thickness t [m] that turns 2D forces into stresses (brief, section 2).
//
// Thickness of the 2D model. A stress needs t; demcal never hides it (docs/conventions.md).
// Two rules:
//   kGiven:   t is a number of the material (the same t in the biaxial test and in the
//             shortening model: the paper's cohesion is reproduced with t = 90 m, the value of
//             the brief's formula on the paper's settled sandbox);
//   kPacking: t = (4/3) (sum r^3 / sum r^2) phi_2D, the brief's formula, evaluated on the
//             specimen itself (phi_2D = disc area / box area of the specimen as built).
// The default is kPacking, the brief's formula; data/materials/li2022.toml gives t = 90 m.
// With the disc mass model the thickness is also the discs' thickness, so it must be given.
//
// Units: SI; every field's unit in brackets. Compression positive (solver/conventions.h).
#pragma once

#include <string>
#include <vector>

#include "solver/bond.h"
#include "solver/mass_model.h"
#include "solver/material.h"

namespace demcal::biaxial {

/// One particle size of the mix.
struct ParticleSize {
  double radius = 0.0;    ///< [m]
  double fraction = 0.0;  ///< number fraction [-]; the fractions of a mix sum to 1
  bool operator==(const ParticleSize&) const = default;
};

/// True when every radius is > 0, every fraction in (0, 1] and the fractions sum to 1
/// (within 1e-9); otherwise false with a message.
bool sizes_valid(const std::vector<ParticleSize>& sizes, std::string* error);

enum class ThicknessRule {
  kGiven,    ///< t = DemMaterial::thickness
  kPacking,  ///< t = (4/3) (sum r^3 / sum r^2) phi_2D of the specimen
};
const char* to_string(ThicknessRule rule);  ///< "given" / "packing" (the file spelling)

struct DemMaterial {
  std::string name = "rock";  ///< a label written into every output

  // Particle contact (Hertz-Mindlin, PFC form). Defaults: the paper (brief, section 6).
  double shear_modulus = 2.9e9;  ///< G [Pa]
  double poisson_ratio = 0.2;    ///< nu [-], in [0, 0.5)
  double density = 2500.0;       ///< grain density rho [kg/m^3]
  double friction = 0.3;         ///< working friction mu [-] (preparation uses 0)
  DampingType damping = DampingType::kLocal;
  double damping_coefficient = 0.4;  ///< alpha (local) or beta (viscous) [-], in [0, 1)

  // Bonds.
  BondParameters bond{2.0e8, 2.0e8, 1.0e7, 2.0e7, BondLength::kSumOfRadii,
                      BondShearCriterion::kStrength};
  double bond_gap_tolerance = 0.0;  ///< [m] pairs with gap <= this are bonded (0 = touching)

  // Particles.
  std::vector<ParticleSize> sizes = {{60.0, 0.5}, {80.0, 0.5}};
  MassModel mass_model = MassModel::kSphere;

  // Stress thickness.
  ThicknessRule thickness_rule = ThicknessRule::kPacking;
  double thickness = 0.0;  ///< t [m], used (and required > 0) when thickness_rule is kGiven

  /// False with a message naming the field when a value is out of range.
  bool IsValid(std::string* error) const;

  /// The solver material of the particles, with the given friction [-] (0 while preparing).
  Material contact_material(double friction_coefficient) const;

  /// Smallest and largest radius of the mix [m].
  double min_radius() const;
  double max_radius() const;
  /// Mean of r^2 over the number fractions [m^2] (sets the particle count of a box).
  double mean_square_radius() const;

  /// Every field equal (exact comparison of the numbers).
  bool operator==(const DemMaterial& other) const;
};

/// The brief's thickness t = (4/3) (sum r^3 / sum r^2) phi_2D [m] for the given radii [m] and
/// disc-area fraction phi_2D [-] (the thickness for which the layer's bulk density is the
/// grain density when masses are those of spheres).
double packing_thickness(const std::vector<double>& radii, double area_fraction);

}  // namespace demcal::biaxial
