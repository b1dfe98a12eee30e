#include "solver/material.h"

#include <algorithm>
#include <cmath>

#include "solver/contact_damping.h"
#include "solver/hertz_mindlin.h"

namespace demcal {

const char* to_string(ContactLaw law) {
  return law == ContactLaw::kHertzMindlin ? "hertz_mindlin" : "linear";
}

const char* to_string(DampingType d) {
  switch (d) {
    case DampingType::kNone: return "none";
    case DampingType::kLocal: return "local";
    case DampingType::kViscous: return "viscous";
  }
  return "?";
}

bool Material::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "material '" + name + "': " + m;
    return false;
  };
  if (!(density > 0.0) || !std::isfinite(density)) return fail("density must be > 0");
  if (!(friction >= 0.0) || !std::isfinite(friction)) return fail("friction must be >= 0");
  if (contact == ContactLaw::kHertzMindlin) {
    if (!(shear_modulus > 0.0) || !std::isfinite(shear_modulus))
      return fail("shear_modulus must be > 0");
    if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5))
      return fail("poisson_ratio must be in [0, 0.5)");
  } else {
    if (!(normal_stiffness > 0.0) || !std::isfinite(normal_stiffness))
      return fail("normal_stiffness must be > 0");
    if (!(shear_stiffness >= 0.0) || !std::isfinite(shear_stiffness))
      return fail("shear_stiffness must be >= 0");
  }
  if (!(damping_coefficient >= 0.0 && damping_coefficient < 1.0))
    return fail("damping_coefficient must be in [0, 1)");
  if (!(restitution > 0.0 && restitution <= 1.0)) return fail("restitution must be in (0, 1]");
  return true;
}

PairConstants mix_materials(const Material& a, const Material& b) {
  PairConstants c;
  c.friction = std::min(a.friction, b.friction);
  const double e = std::min(a.restitution, b.restitution);
  if (a.contact == ContactLaw::kHertzMindlin) {
    c.shear_modulus = 0.5 * (a.shear_modulus + b.shear_modulus);
    c.poisson_ratio = 0.5 * (a.poisson_ratio + b.poisson_ratio);
    c.normal_constant = hertz::normal_constant(c.shear_modulus, c.poisson_ratio);
    c.shear_constant = hertz::shear_constant(c.shear_modulus, c.poisson_ratio);
    c.dashpot = e < 1.0 ? damping::hertz_dashpot_prefactor(e) : 0.0;
  } else {
    c.normal_constant = a.normal_stiffness * b.normal_stiffness /
                        (a.normal_stiffness + b.normal_stiffness);
    const double ss = a.shear_stiffness + b.shear_stiffness;
    c.shear_constant = ss > 0.0 ? a.shear_stiffness * b.shear_stiffness / ss : 0.0;
    c.dashpot = e < 1.0 ? damping::linear_dashpot_prefactor(e) : 0.0;
  }
  return c;
}

MaterialTable::MaterialTable(std::vector<Material> materials) : materials_(std::move(materials)) {
  const int n = size();
  pairs_.resize(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) pairs_[a * n + b] = mix_materials(materials_[a], materials_[b]);
}

void MaterialTable::set_friction(int id, double friction) {
  materials_[id].friction = friction;
  const int n = size();
  for (int b = 0; b < n; ++b) {
    pairs_[id * n + b] = mix_materials(materials_[id], materials_[b]);
    pairs_[b * n + id] = mix_materials(materials_[b], materials_[id]);
  }
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  return -1;
}

}  // namespace demcal
