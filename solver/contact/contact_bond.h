// The contact bond (BondModel::kContact, the paper's; solver/bond.h) as a sub-model of the
// pair kernel: tension spring K_n (d - L) for d > L (compression stays with the contact law),
// incremental shear spring K_s that replaces the contact's while the bond is intact (or, with
// Bond::add_contact_shear, K_s + k_t: in parallel with the contact law's tangential spring k_t,
// 0 when the pair is apart), no moment.
//   tension:  K_n (d - L) >= T A  breaks in tension;
//   shear:    |F_s + K_s vt dt| >= C A (or C A + mu max(F_n, 0), the Coulomb criterion);
//   compression (only with Bond::max_compression > 0): F_n >= S A, F_n the contact's force.
// Stateless: the bond's constants are in Bond, its shear force is the pair's stored F_s.
#pragma once

#include <cmath>

#include "solver/bond.h"

namespace demcal::contact {

/// Result of one step of a bond: intact, or broken and in which mode.
struct BondStep {
  bool intact = true;
  BreakMode mode = BreakMode::kTension;
};

/// One step of the contact bond at centre distance d [m], with fn [N] the contact's normal
/// force so far (from the normal law and dashpot; may be <= 0), k_contact [N/m] the contact
/// law's tangential stiffness at this overlap (0 apart) and fs [N] the stored shear force.
/// When the bond holds, fn becomes fn - tension and fs the bond's new shear force.
inline BondStep contact_bond_step(const Bond& bd, double d, double vt, double dt, double mu,
                                  double k_contact, double& fn, double& fs) {
  const double stretch = d - bd.length;
  const double tension = stretch > 0.0 ? bd.normal_stiffness * stretch : 0.0;
  // K_s + 0.0 == K_s exactly: the default (replace) is bitwise the spring of before.
  const double k_shear = bd.shear_stiffness + (bd.add_contact_shear ? k_contact : 0.0);
  const double fs_bond = fs + k_shear * vt * dt;
  const bool broke_t = tension >= bd.max_tension;
  const double shear_limit = bd.coulomb ? bd.max_shear + mu * (fn > 0.0 ? fn : 0.0) : bd.max_shear;
  const bool broke_s = std::abs(fs_bond) >= shear_limit;
  const bool broke_c = bd.max_compression > 0.0 && fn >= bd.max_compression;
  if (!broke_t && !broke_s && !broke_c) {
    fn -= tension;
    fs = fs_bond;
    return BondStep{true, BreakMode::kTension};
  }
  return BondStep{false, broke_t   ? BreakMode::kTension
                         : broke_s ? BreakMode::kShear
                                   : BreakMode::kCompression};
}

}  // namespace demcal::contact
