#include "experiments/material/dem_material.h"

#include <algorithm>
#include <cmath>

namespace demcal::material {

const char* to_string(ThicknessRule rule) {
  return rule == ThicknessRule::kGiven ? "given" : "packing";
}

bool sizes_valid(const std::vector<ParticleSize>& sizes, std::string* error) {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (sizes.empty()) return fail("at least one particle size is needed");
  double sum = 0.0;
  for (const ParticleSize& s : sizes) {
    if (!(s.radius > 0.0) || !std::isfinite(s.radius)) return fail("every radius must be > 0 [m]");
    if (!(s.fraction > 0.0 && s.fraction <= 1.0)) return fail("every size fraction must be in (0, 1]");
    sum += s.fraction;
  }
  if (std::abs(sum - 1.0) > 1e-9) return fail("the size fractions must sum to 1");
  return true;
}

bool DemMaterial::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "material '" + name + "': " + m;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (contact == ContactLaw::kHertzMindlin) {
    if (!positive(shear_modulus)) return fail("shear_modulus must be > 0 [Pa]");
    if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) return fail("poisson_ratio must be in [0, 0.5)");
  } else if (linear_stiffness == LinearStiffness::kGiven) {
    if (!positive(normal_stiffness)) return fail("normal_stiffness must be > 0 [N/m]");
    if (!non_negative(shear_stiffness)) return fail("shear_stiffness must be >= 0 [N/m]");
  } else {
    if (!positive(effective_modulus)) return fail("effective_modulus must be > 0 [Pa]");
    if (!positive(stiffness_ratio)) return fail("stiffness_ratio must be > 0 [-]");
  }
  if (!positive(density))
    return fail(mass_model == MassModel::kAreal ? "density must be > 0 [kg/m^2]"
                                                : "density must be > 0 [kg/m^3]");
  if (!non_negative(friction)) return fail("friction must be >= 0");
  if (!(damping_coefficient >= 0.0 && damping_coefficient < 1.0))
    return fail("damping_coefficient must be in [0, 1)");
  if (!(restitution > 0.0 && restitution <= 1.0)) return fail("restitution must be in (0, 1]");
  if (!(damping_ratio >= 0.0 && damping_ratio < 1.0)) return fail("damping_ratio must be in [0, 1)");
  if (!non_negative(dashpot_coefficient)) return fail("dashpot_coefficient must be >= 0 [N s/m]");
  if ((restitution < 1.0) + (damping_ratio > 0.0) + (dashpot_coefficient > 0.0) > 1)
    return fail("at most one normal dashpot: restitution < 1, damping_ratio > 0 or "
                "dashpot_coefficient > 0");
  if (!non_negative(rolling_friction)) return fail("rolling_friction must be >= 0");
  if (!positive(rolling_stiffness_factor)) return fail("rolling_stiffness_factor must be > 0");
  if (rolling_friction > 0.0 && !rotation)
    return fail("rolling_friction needs rotating particles (rotation = false)");
  if (bond.model == BondModel::kContact && bond_thickness)
    return fail("a bond thickness belongs to the parallel bond, not the contact bond");
  if (bond_thickness && !positive(*bond_thickness)) return fail("bond thickness must be > 0 [m]");
  std::string bond_error;
  if (bonded && !bond_parameters(1.0).IsValid(&bond_error)) return fail(bond_error);
  if (!non_negative(bond_gap_tolerance)) return fail("bond gap_tolerance must be >= 0 [m]");
  std::string size_error;
  if (!sizes_valid(sizes, &size_error)) return fail(size_error);
  if (thickness_rule == ThicknessRule::kGiven && !positive(thickness))
    return fail("thickness must be > 0 [m] with thickness_rule = \"given\"");
  if (thickness_rule == ThicknessRule::kPacking && thickness != 0.0)
    return fail("thickness is computed from the packing: leave it 0, or set the rule to given");
  if (mass_model == MassModel::kDisc && thickness_rule != ThicknessRule::kGiven)
    return fail("the disc mass model needs a given thickness (it is the discs' thickness)");
  return true;
}

Material DemMaterial::contact_material(double friction_coefficient) const {
  Material m;
  m.name = name;
  m.contact = contact;
  if (contact == ContactLaw::kHertzMindlin) {
    m.shear_modulus = shear_modulus;
    m.poisson_ratio = poisson_ratio;
  } else {
    m.linear_stiffness = linear_stiffness;
    if (linear_stiffness == LinearStiffness::kGiven) {
      m.normal_stiffness = normal_stiffness;
      m.shear_stiffness = shear_stiffness;
    } else {
      m.effective_modulus = effective_modulus;
      m.stiffness_ratio = stiffness_ratio;
    }
  }
  m.density = density;
  m.friction = friction_coefficient;
  m.damping = damping;
  m.damping_coefficient = damping_coefficient;
  m.restitution = restitution;
  m.damping_ratio = damping_ratio;
  m.dashpot_coefficient = dashpot_coefficient;
  m.rolling_friction = rolling_friction;
  m.rolling_stiffness_factor = rolling_stiffness_factor;
  m.rotation = rotation;
  return m;
}

BondParameters DemMaterial::bond_parameters(double stress_thickness) const {
  BondParameters p = bond;
  if (p.model == BondModel::kParallel) p.thickness = bond_thickness ? *bond_thickness : stress_thickness;
  return p;
}

bool DemMaterial::operator==(const DemMaterial& o) const {
  bool same = name == o.name && contact == o.contact && density == o.density &&
              friction == o.friction && damping == o.damping &&
              damping_coefficient == o.damping_coefficient && restitution == o.restitution &&
              damping_ratio == o.damping_ratio && dashpot_coefficient == o.dashpot_coefficient &&
              rolling_friction == o.rolling_friction &&
              rolling_stiffness_factor == o.rolling_stiffness_factor && rotation == o.rotation &&
              bonded == o.bonded && sizes == o.sizes && laboratory == o.laboratory &&
              mass_model == o.mass_model && thickness_rule == o.thickness_rule &&
              thickness == o.thickness;
  if (contact == ContactLaw::kHertzMindlin) {
    same = same && shear_modulus == o.shear_modulus && poisson_ratio == o.poisson_ratio;
  } else {
    same = same && linear_stiffness == o.linear_stiffness;
    if (linear_stiffness == LinearStiffness::kGiven)
      same = same && normal_stiffness == o.normal_stiffness && shear_stiffness == o.shear_stiffness;
    else
      same = same && effective_modulus == o.effective_modulus &&
             stiffness_ratio == o.stiffness_ratio;
  }
  if (!bonded) return same;
  same = same && bond_gap_tolerance == o.bond_gap_tolerance;
  const BondParameters& a = bond;
  const BondParameters& b = o.bond;
  same = same && a.model == b.model && a.tensile_strength == b.tensile_strength;
  if (a.model == BondModel::kContact) {
    same = same && a.youngs_modulus == b.youngs_modulus && a.shear_modulus == b.shear_modulus &&
           a.shear_strength == b.shear_strength && a.length == b.length &&
           a.shear_criterion == b.shear_criterion && a.shear_spring == b.shear_spring &&
           a.compressive_strength == b.compressive_strength;
  } else {
    same = same && a.radius_multiplier == b.radius_multiplier &&
           a.normal_stiffness_area == b.normal_stiffness_area &&
           a.shear_stiffness_area == b.shear_stiffness_area && a.cohesion == b.cohesion &&
           a.friction_angle == b.friction_angle && bond_thickness == o.bond_thickness;
  }
  return same;
}

double DemMaterial::min_radius() const {
  double r = sizes.empty() ? 0.0 : sizes.front().radius;
  for (const ParticleSize& s : sizes) r = std::min(r, s.radius);
  return r;
}

double DemMaterial::max_radius() const {
  double r = 0.0;
  for (const ParticleSize& s : sizes) r = std::max(r, s.radius);
  return r;
}

double DemMaterial::mean_square_radius() const {
  double m = 0.0;
  for (const ParticleSize& s : sizes) m += s.fraction * s.radius * s.radius;
  return m;
}

double packing_thickness(const std::vector<double>& radii, double area_fraction) {
  double r2 = 0.0, r3 = 0.0;
  for (double r : radii) {
    r2 += r * r;
    r3 += r * r * r;
  }
  return r2 > 0.0 ? 4.0 / 3.0 * (r3 / r2) * area_fraction : 0.0;
}

}  // namespace demcal::material
