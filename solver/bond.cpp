#include "solver/bond.h"

#include <algorithm>
#include <cmath>

namespace demcal {

const char* to_string(BondModel m) { return m == BondModel::kContact ? "contact" : "parallel"; }

bool BondParameters::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (model == BondModel::kParallel) {
    auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
    if (!positive(radius_multiplier)) return fail("bond radius_multiplier must be > 0");
    if (!positive(normal_stiffness_area)) return fail("bond normal_stiffness must be > 0 [Pa/m]");
    if (!positive(shear_stiffness_area)) return fail("bond shear_stiffness must be > 0 [Pa/m]");
    if (!(tensile_strength >= 0.0) || !std::isfinite(tensile_strength))
      return fail("bond tensile_strength must be >= 0 and finite");
    if (!(cohesion >= 0.0) || !std::isfinite(cohesion))
      return fail("bond cohesion must be >= 0 and finite");
    if (!(friction_angle >= 0.0 && friction_angle < M_PI / 2.0))
      return fail("bond friction angle must be in [0, 90) deg");
    if (!positive(thickness)) return fail("bond thickness must be > 0 [m]");
    return true;
  }
  if (!(youngs_modulus > 0.0) || !std::isfinite(youngs_modulus))
    return fail("bond youngs_modulus must be > 0");
  if (!(shear_modulus > 0.0) || !std::isfinite(shear_modulus))
    return fail("bond shear_modulus must be > 0");
  // A zero strength is allowed: such a bond breaks at its first step (tension >= 0, or
  // |F_s| >= 0), so the material is in effect unbonded and every break is still logged.
  if (!(tensile_strength >= 0.0) || !std::isfinite(tensile_strength))
    return fail("bond tensile_strength must be >= 0 and finite");
  if (!(shear_strength >= 0.0) || !std::isfinite(shear_strength))
    return fail("bond shear_strength must be >= 0 and finite");
  if (!(compressive_strength >= 0.0) || !std::isfinite(compressive_strength))
    return fail("bond compressive_strength must be >= 0 and finite (0: never crushed)");
  return true;
}

Bond make_bond(int32_t i, int32_t j, double r_i, double r_j, double distance,
               const BondParameters& p) {
  Bond b;
  b.i = std::min(i, j);
  b.j = std::max(i, j);
  const double r_min = std::min(r_i, r_j);
  const double area = M_PI * r_min * r_min;
  // A parallel bond is stress-free at its bonding distance (its constants: parallel_bond.h).
  b.length = p.length == BondLength::kSumOfRadii && p.model == BondModel::kContact ? r_i + r_j
                                                                                  : distance;
  b.normal_stiffness = p.youngs_modulus * area / b.length;
  b.shear_stiffness = p.shear_modulus * area / b.length;
  b.max_tension = p.tensile_strength * area;
  b.max_shear = p.shear_strength * area;
  b.max_compression = p.model == BondModel::kContact ? p.compressive_strength * area : 0.0;
  b.coulomb = p.shear_criterion == BondShearCriterion::kCoulomb;
  b.add_contact_shear = p.shear_spring == BondShearSpring::kBondAndContact;
  return b;
}

}  // namespace demcal
