#include "experiments/biaxial/dem_material.h"

#include <algorithm>
#include <cmath>

namespace demcal::biaxial {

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
  if (!positive(shear_modulus)) return fail("shear_modulus must be > 0 [Pa]");
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5)) return fail("poisson_ratio must be in [0, 0.5)");
  if (!positive(density)) return fail("density must be > 0 [kg/m^3]");
  if (!(friction >= 0.0) || !std::isfinite(friction)) return fail("friction must be >= 0");
  if (!(damping_coefficient >= 0.0 && damping_coefficient < 1.0))
    return fail("damping_coefficient must be in [0, 1)");
  std::string bond_error;
  if (!bond.IsValid(&bond_error)) return fail(bond_error);
  if (!(bond_gap_tolerance >= 0.0) || !std::isfinite(bond_gap_tolerance))
    return fail("bond gap_tolerance must be >= 0 [m]");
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
  m.contact = ContactLaw::kHertzMindlin;
  m.shear_modulus = shear_modulus;
  m.poisson_ratio = poisson_ratio;
  m.density = density;
  m.friction = friction_coefficient;
  m.damping = damping;
  m.damping_coefficient = damping_coefficient;
  return m;
}

bool DemMaterial::operator==(const DemMaterial& o) const {
  const BondParameters& a = bond;
  const BondParameters& b = o.bond;
  return name == o.name && shear_modulus == o.shear_modulus && poisson_ratio == o.poisson_ratio &&
         density == o.density && friction == o.friction && damping == o.damping &&
         damping_coefficient == o.damping_coefficient && a.youngs_modulus == b.youngs_modulus &&
         a.shear_modulus == b.shear_modulus && a.tensile_strength == b.tensile_strength &&
         a.shear_strength == b.shear_strength && a.length == b.length &&
         a.shear_criterion == b.shear_criterion && bond_gap_tolerance == o.bond_gap_tolerance &&
         sizes == o.sizes && mass_model == o.mass_model && thickness_rule == o.thickness_rule &&
         thickness == o.thickness;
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

}  // namespace demcal::biaxial
