#include "calibration/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace demcal::calibration {

namespace {

using biaxial::DemMaterial;

/// Where each key lives in a DemMaterial.
double* field(DemMaterial& m, const std::string& name) {
  if (name == "contact.shear_modulus") return &m.shear_modulus;
  if (name == "contact.poisson_ratio") return &m.poisson_ratio;
  if (name == "contact.density") return &m.density;
  if (name == "contact.friction") return &m.friction;
  if (name == "contact.damping_coefficient") return &m.damping_coefficient;
  if (name == "bonds.youngs_modulus") return &m.bond.youngs_modulus;
  if (name == "bonds.shear_modulus") return &m.bond.shear_modulus;
  if (name == "bonds.tensile_strength") return &m.bond.tensile_strength;
  if (name == "bonds.shear_strength") return &m.bond.shear_strength;
  if (name == "bonds.gap_tolerance") return &m.bond_gap_tolerance;
  if (name == "stress.thickness") return &m.thickness;
  return nullptr;
}

std::string known_names() {
  std::string s;
  for (const auto& p : material_parameter_names()) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

}  // namespace

const char* to_string(Scaling scaling) { return scaling == Scaling::kLog ? "log" : "linear"; }

const std::vector<MaterialParameterInfo>& material_parameter_names() {
  static const std::vector<MaterialParameterInfo> names = {
      {"contact.shear_modulus", "Pa", "particle shear modulus G"},
      {"contact.poisson_ratio", "-", "particle Poisson ratio nu"},
      {"contact.density", "kg/m^3", "grain density rho"},
      {"contact.friction", "-", "working friction mu"},
      {"contact.damping_coefficient", "-", "local or viscous damping coefficient"},
      {"bonds.youngs_modulus", "Pa", "bond Young's modulus E_b"},
      {"bonds.shear_modulus", "Pa", "bond shear modulus G_b"},
      {"bonds.tensile_strength", "Pa", "bond tensile strength T"},
      {"bonds.shear_strength", "Pa", "bond shear strength C"},
      {"bonds.gap_tolerance", "m", "largest gap bonded"},
      {"stress.thickness", "m", "stress thickness t (makes the rule \"given\")"},
  };
  return names;
}

const MaterialParameterInfo* find_material_parameter(const std::string& name) {
  for (const auto& p : material_parameter_names())
    if (name == p.name) return &p;
  return nullptr;
}

double material_value(const DemMaterial& material, const std::string& name) {
  DemMaterial copy = material;
  const double* f = field(copy, name);
  if (!f) throw std::invalid_argument("unknown material parameter '" + name + "' (known: " + known_names() + ")");
  return *f;
}

void set_material_value(DemMaterial& material, const std::string& name, double value) {
  double* f = field(material, name);
  if (!f) throw std::invalid_argument("unknown material parameter '" + name + "' (known: " + known_names() + ")");
  *f = value;
  if (name == "stress.thickness") material.thickness_rule = biaxial::ThicknessRule::kGiven;
}

bool ParameterSpace::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (parameters.empty()) return fail("parameters: at least one parameter is needed");
  std::set<std::string> seen;
  for (const Parameter& p : parameters) {
    if (!find_material_parameter(p.name))
      return fail("parameter '" + p.name + "': not a material key (known: " + known_names() + ")");
    if (!seen.insert(p.name).second) return fail("parameter '" + p.name + "': listed twice");
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper))
      return fail("parameter '" + p.name + "': bounds must be finite");
    if (!(p.lower < p.upper)) return fail("parameter '" + p.name + "': lower must be < upper");
    if (p.scaling == Scaling::kLog && !(p.lower > 0.0))
      return fail("parameter '" + p.name + "': log scaling needs lower > 0");
  }
  return true;
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& values) const {
  if (values.size() != parameters.size()) throw std::invalid_argument("to_unit: wrong number of values");
  std::vector<double> u(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Parameter& p = parameters[k];
    u[k] = p.scaling == Scaling::kLog ? std::log(values[k] / p.lower) / std::log(p.upper / p.lower)
                                      : (values[k] - p.lower) / (p.upper - p.lower);
  }
  return u;
}

std::vector<double> ParameterSpace::from_unit(const std::vector<double>& unit) const {
  if (unit.size() != parameters.size()) throw std::invalid_argument("from_unit: wrong number of values");
  std::vector<double> x(unit.size());
  for (std::size_t k = 0; k < unit.size(); ++k) {
    const Parameter& p = parameters[k];
    const double u = std::clamp(unit[k], 0.0, 1.0);
    if (p.scaling == Scaling::kLog) {
      x[k] = p.lower * std::exp(u * std::log(p.upper / p.lower));
      if (u == 1.0) x[k] = p.upper;  // exact end points
    } else {
      x[k] = u == 1.0 ? p.upper : p.lower + u * (p.upper - p.lower);
    }
    if (u == 0.0) x[k] = p.lower;
  }
  return x;
}

std::vector<double> ParameterSpace::values_of(const DemMaterial& material) const {
  std::vector<double> v;
  for (const Parameter& p : parameters) v.push_back(material_value(material, p.name));
  return v;
}

DemMaterial ParameterSpace::apply(const DemMaterial& material, const std::vector<double>& values) const {
  if (values.size() != parameters.size()) throw std::invalid_argument("apply: wrong number of values");
  DemMaterial m = material;
  for (std::size_t k = 0; k < values.size(); ++k) set_material_value(m, parameters[k].name, values[k]);
  return m;
}

}  // namespace demcal::calibration
