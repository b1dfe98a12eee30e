#include "calibration/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace demcal::calibration {

namespace {

using biaxial::DemMaterial;

/// Where each key lives in a DemMaterial, and the factor from the stored value to the file's
/// unit (1 but for an angle given in degrees and stored in radians).
struct Field {
  double* value = nullptr;
  double to_file = 1.0;
};

Field field(DemMaterial& m, const std::string& name) {
  // [contact]
  if (name == "contact.shear_modulus") return {&m.shear_modulus};
  if (name == "contact.poisson_ratio") return {&m.poisson_ratio};
  if (name == "contact.normal_stiffness") return {&m.normal_stiffness};
  if (name == "contact.shear_stiffness") return {&m.shear_stiffness};
  if (name == "contact.effective_modulus") return {&m.effective_modulus};
  if (name == "contact.stiffness_ratio") return {&m.stiffness_ratio};
  if (name == "contact.density") return {&m.density};
  if (name == "contact.friction") return {&m.friction};
  if (name == "contact.damping_coefficient") return {&m.damping_coefficient};
  if (name == "contact.restitution") return {&m.restitution};
  if (name == "contact.damping_ratio") return {&m.damping_ratio};
  if (name == "contact.dashpot_coefficient") return {&m.dashpot_coefficient};
  if (name == "contact.rolling_friction") return {&m.rolling_friction};
  if (name == "contact.rolling_stiffness_factor") return {&m.rolling_stiffness_factor};
  // [bonds]: contact bond, parallel bond, both
  if (name == "bonds.youngs_modulus") return {&m.bond.youngs_modulus};
  if (name == "bonds.shear_modulus") return {&m.bond.shear_modulus};
  if (name == "bonds.tensile_strength") return {&m.bond.tensile_strength};
  if (name == "bonds.shear_strength") return {&m.bond.shear_strength};
  if (name == "bonds.compressive_strength") return {&m.bond.compressive_strength};
  if (name == "bonds.radius_multiplier") return {&m.bond.radius_multiplier};
  if (name == "bonds.normal_stiffness") return {&m.bond.normal_stiffness_area};
  if (name == "bonds.shear_stiffness") return {&m.bond.shear_stiffness_area};
  if (name == "bonds.cohesion") return {&m.bond.cohesion};
  if (name == "bonds.friction_angle_deg") return {&m.bond.friction_angle, 180.0 / M_PI};
  if (name == "bonds.gap_tolerance") return {&m.bond_gap_tolerance};
  if (name == "stress.thickness") return {&m.thickness};
  return {};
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
      {"contact.shear_modulus", "Pa", "particle shear modulus G (Hertz-Mindlin)"},
      {"contact.poisson_ratio", "-", "particle Poisson ratio nu (Hertz-Mindlin)"},
      {"contact.normal_stiffness", "N/m", "normal spring k_n of a particle (linear, given)"},
      {"contact.shear_stiffness", "N/m", "shear spring k_s of a particle (linear, given)"},
      {"contact.effective_modulus", "Pa", "E* of k_n = E* A / L (linear, scale-free)"},
      {"contact.stiffness_ratio", "-", "kappa = k_n / k_s (linear, scale-free)"},
      {"contact.density", "kg/m^3", "grain density rho (kg/m^2 with the areal mass model)"},
      {"contact.friction", "-", "working friction mu"},
      {"contact.damping_coefficient", "-", "local or viscous damping coefficient"},
      {"contact.restitution", "-", "restitution e of the normal dashpot"},
      {"contact.damping_ratio", "-", "normal dashpot, fraction of critical"},
      {"contact.dashpot_coefficient", "N s/m", "constant normal dashpot c_n"},
      {"contact.rolling_friction", "-", "rolling friction mu_r: |M_r| <= mu_r R_eff F_n"},
      {"contact.rolling_stiffness_factor", "-", "k_r = factor k_s R_eff^2"},
      {"bonds.youngs_modulus", "Pa", "bond Young's modulus E_b (contact bond)"},
      {"bonds.shear_modulus", "Pa", "bond shear modulus G_b (contact bond)"},
      {"bonds.tensile_strength", "Pa", "bond tensile strength T (both bond models)"},
      {"bonds.shear_strength", "Pa", "bond shear strength C (contact bond)"},
      {"bonds.compressive_strength", "Pa", "bond compressive strength S (contact bond; 0 = never crushed)"},
      {"bonds.radius_multiplier", "-", "cement radius / smaller radius lambda (parallel bond)"},
      {"bonds.normal_stiffness", "Pa/m", "normal stiffness per area kn_bar (parallel bond)"},
      {"bonds.shear_stiffness", "Pa/m", "shear stiffness per area ks_bar (parallel bond)"},
      {"bonds.cohesion", "Pa", "cohesion c_bar (parallel bond)"},
      {"bonds.friction_angle_deg", "deg", "friction angle phi_bar (parallel bond)"},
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
  const Field f = field(copy, name);
  if (!f.value) throw std::invalid_argument("unknown material parameter '" + name + "' (known: " + known_names() + ")");
  return *f.value * f.to_file;
}

void set_material_value(DemMaterial& material, const std::string& name, double value) {
  const Field f = field(material, name);
  if (!f.value) throw std::invalid_argument("unknown material parameter '" + name + "' (known: " + known_names() + ")");
  *f.value = f.to_file == 1.0 ? value : value * (M_PI / 180.0);  // the reader's conversion
  if (name == "stress.thickness") material.thickness_rule = biaxial::ThicknessRule::kGiven;
}

bool parameter_applies(const DemMaterial& m, const std::string& name, std::string* why) {
  auto no = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const bool hertz = m.contact == ContactLaw::kHertzMindlin;
  const bool given = !hertz && m.linear_stiffness == LinearStiffness::kGiven;
  const bool parallel = m.bond.model == BondModel::kParallel;
  if ((name == "contact.shear_modulus" || name == "contact.poisson_ratio") && !hertz)
    return no("the material's contact model is linear: " + name + " is a Hertz-Mindlin constant");
  if ((name == "contact.normal_stiffness" || name == "contact.shear_stiffness") && !given)
    return no(name + " is the spring of the linear model with given stiffnesses; this material's contact is " +
              std::string(hertz ? "Hertz-Mindlin" : "linear, scale-free (contact.effective_modulus, stiffness_ratio)"));
  if ((name == "contact.effective_modulus" || name == "contact.stiffness_ratio") && (hertz || given))
    return no(name + " belongs to the scale-free linear model; this material's contact is " +
              std::string(hertz ? "Hertz-Mindlin" : "linear with given springs (contact.normal_stiffness)"));
  if (name.rfind("bonds.", 0) == 0 && !m.bonded)
    return no("the material has no bonds ([bonds] model = \"none\"): " + name + " does nothing");
  if ((name == "bonds.youngs_modulus" || name == "bonds.shear_modulus" || name == "bonds.shear_strength" ||
       name == "bonds.compressive_strength") && parallel)
    return no(name + " is a contact-bond constant; this material has parallel bonds (bonds.normal_stiffness, "
              "shear_stiffness, cohesion, friction_angle_deg, radius_multiplier)");
  if ((name == "bonds.radius_multiplier" || name == "bonds.normal_stiffness" || name == "bonds.shear_stiffness" ||
       name == "bonds.cohesion" || name == "bonds.friction_angle_deg") && !parallel)
    return no(name + " is a parallel-bond constant; this material has contact bonds (bonds.youngs_modulus, "
              "shear_modulus, tensile_strength, shear_strength)");
  return true;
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
