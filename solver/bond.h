// Breakable bonds between particles (brief, section 4).
//
// A bond joins two particles that were in contact (within a gap tolerance) when the bond rule
// ran. Its cross-section is A = pi r_min^2 with r_min the smaller radius, its length L is
// r_a + r_b (default) or the centre distance at bonding, and its springs are
//   K_n = E_b A / L [N/m] (tension only; compression uses the contact law), K_s = G_b A / L [N/m]
// (incremental shear, no Coulomb limit while intact). It breaks permanently when
//   tension: K_n (d - L) >= T A,     shear: |F_s| >= C A   (or C A + mu F_n, an option),
// and, only when a compressive strength S is given, compression: F_n >= S A (F_n the contact
// law's normal force, compression positive; the bond is crushed). After breaking the pair is an ordinary frictional contact; a bond never re-forms.
//
// That is the contact bond (BondModel::kContact, the paper's). The parallel bond
// (BondModel::kParallel, Potyondy & Cundall 2004; solver/contact/parallel_bond.h) is a cement
// of radius R = lambda r_min and thickness t that carries force and moment beside the contact.
#pragma once

#include <cstdint>
#include <string>

#include "solver/vec2.h"

namespace demcal {

enum class BondLength { kSumOfRadii, kBondingDistance };
enum class BondShearCriterion {
  kStrength,  ///< |F_s| >= C A (the paper)
  kCoulomb,   ///< |F_s| >= C A + mu max(F_n, 0)
};

/// Shear spring of an intact contact bond.
enum class BondShearSpring {
  kBond,            ///< K_s alone: the bond replaces the contact's tangential spring (default)
  kBondAndContact,  ///< K_s + k_t: the bond's and the contact law's springs in parallel while the
                    ///< pair is in compression (k_t of the contact law at the current overlap;
                    ///< the bond's alone in tension)
};

enum class BondModel {
  kContact,   ///< the paper's contact bond (this file)
  kParallel,  ///< Potyondy & Cundall's parallel bond (solver/contact/parallel_bond.h)
};
const char* to_string(BondModel m);  ///< "contact" / "parallel" (the file spelling)

/// Parameters of a bond rule. Units in brackets. The contact bond uses youngs_modulus ..
/// shear_criterion; the parallel bond uses tensile_strength and the fields after `model`.
struct BondParameters {
  double youngs_modulus = 0.0;    ///< E_b [Pa]
  double shear_modulus = 0.0;     ///< G_b [Pa]
  double tensile_strength = 0.0;  ///< T [Pa], >= 0 (0: the bond breaks at its first step)
  double shear_strength = 0.0;    ///< C [Pa], >= 0 (0: the bond breaks at its first step)
  BondLength length = BondLength::kSumOfRadii;
  BondShearCriterion shear_criterion = BondShearCriterion::kStrength;
  BondShearSpring shear_spring = BondShearSpring::kBond;
  /// S [Pa], > 0: the contact bond breaks (is crushed) when the pair's compressive normal
  /// force reaches S A; 0 (default): a bond never breaks in compression (the paper).
  double compressive_strength = 0.0;

  BondModel model = BondModel::kContact;
  // Parallel bond (PFC linearpbond): cement radius R = radius_multiplier r_min, section
  // A = 2 R t, second moment I = 2 R^3 t / 3 (2D, t = thickness); stiffness per unit area;
  // breaks when sigma = -F_n/A + |M| R / I >= tensile_strength (tension), else when
  // tau = |F_s| / A >= cohesion + (F_n / A) tan(friction_angle) (F_n compression positive).
  double radius_multiplier = 1.0;       ///< lambda [-], > 0
  double normal_stiffness_area = 0.0;   ///< kn_bar [Pa/m] (normal stiffness per unit area)
  double shear_stiffness_area = 0.0;    ///< ks_bar [Pa/m]
  double cohesion = 0.0;                ///< c_bar [Pa], >= 0
  double friction_angle = 0.0;          ///< phi_bar [rad], in [0, pi/2)
  double thickness = 1.0;               ///< t [m] of the cement (2D), > 0

  bool IsValid(std::string* error) const;
};

/// State and constants of one bond. The shear force of an intact bond is the contact's stored
/// tangential force (World keeps bonded pairs in the pair list while they are intact).
struct Bond {
  int32_t i = 0, j = 0;         ///< particle ids (World::bonds(); internal indices inside World)
  double length = 0.0;          ///< L [m]
  double normal_stiffness = 0.0;  ///< K_n [N/m]
  double shear_stiffness = 0.0;   ///< K_s [N/m]
  double max_tension = 0.0;     ///< T A [N]
  double max_shear = 0.0;       ///< C A [N]
  double max_compression = 0.0; ///< S A [N]; 0: never breaks in compression
  bool coulomb = false;         ///< shear limit C A + mu max(F_n, 0) instead of C A
  bool add_contact_shear = false;  ///< shear stiffness K_s + k_t (BondShearSpring::kBondAndContact)
  bool intact = true;
};

enum class BreakMode : uint8_t { kTension = 0, kShear = 1, kCompression = 2 };
inline const char* to_string(BreakMode m) {
  return m == BreakMode::kTension ? "tension" : m == BreakMode::kShear ? "shear" : "compression";
}

/// One recorded bond failure.
struct BondBreak {
  int64_t step = 0;  ///< World::step_count() before the step in which the bond broke
  int32_t bond = 0;     ///< index into World::bonds(); breaks of one step are in bond order
  int32_t i = 0, j = 0;  ///< particle ids
  Vec2 position;  ///< contact point (midpoint between the centres) [m]
  BreakMode mode = BreakMode::kTension;
};

/// Builds the constants of a bond between radii r_i, r_j [m] at centre distance d [m].
Bond make_bond(int32_t i, int32_t j, double r_i, double r_j, double distance,
               const BondParameters& p);

}  // namespace demcal
