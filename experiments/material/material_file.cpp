#include "experiments/material/material_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "experiments/scene/config_error.h"
#include "experiments/scene/contact_keys.h"
#include "experiments/scene/toml_reader.h"

namespace demcal::material {

namespace {

using scene::TableReader;
using scene::TomlDocument;

DampingType damping_from(const std::string& s) {
  if (s == "local") return DampingType::kLocal;
  if (s == "viscous") return DampingType::kViscous;
  return DampingType::kNone;
}

// Rejects every key of `keys` present in `t`: they belong to another model.
void reject_keys(TableReader& t, std::initializer_list<const char*> keys, const std::string& why) {
  for (const char* key : keys)
    if (t.has(key)) t.fail(key, why);
}

double positive(TableReader& t, const char* key, const char* unit) {
  const double v = t.number(key, unit);
  if (!(v > 0.0)) t.fail(key, std::string("must be > 0 [") + unit + "]");
  return v;
}

double non_negative(TableReader& t, const char* key, const char* unit) {
  const double v = t.number(key, unit);
  if (!(v >= 0.0)) t.fail(key, std::string("must be >= 0 [") + unit + "]");
  return v;
}

void read_normal_law(TableReader& t, DemMaterial& m) {
  const std::string law = t.choice_or("model", "hertz_mindlin", {"hertz_mindlin", "linear"});
  if (law == "hertz_mindlin") {
    m.contact = ContactLaw::kHertzMindlin;
    reject_keys(t, {"normal_stiffness", "shear_stiffness", "effective_modulus", "stiffness_ratio"},
                "is a key of the linear contact (model = \"linear\"); this contact is "
                "Hertz-Mindlin (shear_modulus, poisson_ratio)");
    m.shear_modulus = t.number("shear_modulus", "Pa");
    if (!(m.shear_modulus > 0.0)) t.fail("shear_modulus", "must be > 0 [Pa]");
    m.poisson_ratio = t.number("poisson_ratio", "-");
    if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5)) t.fail("poisson_ratio", "must be in [0, 0.5)");
    return;
  }
  m.contact = ContactLaw::kLinear;
  m.shear_modulus = m.poisson_ratio = 0.0;
  const char* forms = "give normal_stiffness and shear_stiffness [N/m], or effective_modulus "
                      "[Pa] and stiffness_ratio [-] (the scale-free form)";
  reject_keys(t, {"shear_modulus", "poisson_ratio"},
              std::string("is a Hertz-Mindlin key; with model = \"linear\" ") + forms);
  const bool given = t.has("normal_stiffness") || t.has("shear_stiffness");
  const bool scale_free = t.has("effective_modulus") || t.has("stiffness_ratio");
  if (given && scale_free)
    reject_keys(t, {"effective_modulus", "stiffness_ratio"}, std::string("either, not both: ") + forms);
  if (!given && !scale_free)
    t.fail("normal_stiffness", std::string("missing required key: the linear contact needs its "
                                           "springs: ") + forms);
  if (given) {
    m.linear_stiffness = LinearStiffness::kGiven;
    m.normal_stiffness = positive(t, "normal_stiffness", "N/m");
    m.shear_stiffness = non_negative(t, "shear_stiffness", "N/m");
  } else {
    m.linear_stiffness = LinearStiffness::kScaleFree;
    m.effective_modulus = positive(t, "effective_modulus", "Pa");
    m.stiffness_ratio = positive(t, "stiffness_ratio", "-");
  }
}

void read_contact(TableReader t, DemMaterial& m) {
  read_normal_law(t, m);
  const bool areal = m.mass_model == MassModel::kAreal;
  m.density = t.number("density", areal ? "kg/m^2" : "kg/m^3");
  if (!(m.density > 0.0)) t.fail("density", areal ? "must be > 0 [kg/m^2] (areal density)" : "must be > 0 [kg/m^3]");
  m.friction = t.number("friction", "-");
  if (!(m.friction >= 0.0)) t.fail("friction", "must be >= 0");
  m.damping = damping_from(t.choice("damping", {"local", "viscous", "none"}));
  m.damping_coefficient = 0.0;
  if (m.damping != DampingType::kNone) {
    m.damping_coefficient = t.number("damping_coefficient", "-");
    if (!(m.damping_coefficient >= 0.0 && m.damping_coefficient < 1.0))
      t.fail("damping_coefficient", "must be in [0, 1)");
  }
  scene::read_dashpot_rolling_rotation(t, m);
}

void read_bonds(TableReader t, DemMaterial& m) {
  BondParameters& b = m.bond;
  const std::string model = t.choice_or("model", "contact", {"contact", "parallel", "none"});
  if (model == "none") {
    reject_keys(t, {"youngs_modulus", "shear_modulus", "tensile_strength", "shear_strength", "length",
                    "shear_criterion", "shear_spring", "compressive_strength", "radius_multiplier",
                    "normal_stiffness", "shear_stiffness", "cohesion", "friction_angle_deg", "thickness",
                    "gap_tolerance"},
                "is a bond key; model = \"none\" (an unbonded granular material) takes no other key");
    m.bonded = false;
    return;
  }
  const bool parallel = model == "parallel";
  if (!parallel) {
    b.model = BondModel::kContact;
    reject_keys(t, {"radius_multiplier", "normal_stiffness", "shear_stiffness", "cohesion",
                    "friction_angle_deg", "thickness"},
                "is a key of the parallel bond (model = \"parallel\"); this is the contact "
                "bond (youngs_modulus, shear_modulus, tensile_strength, shear_strength)");
    b.youngs_modulus = positive(t, "youngs_modulus", "Pa");
    b.shear_modulus = positive(t, "shear_modulus", "Pa");
    // Zero strengths are allowed (solver/bond.h): the bonds break at their first step.
    b.tensile_strength = non_negative(t, "tensile_strength", "Pa");
    b.shear_strength = non_negative(t, "shear_strength", "Pa");
    b.length = t.choice_or("length", "sum_of_radii", {"sum_of_radii", "bonding_distance"}) ==
                       "sum_of_radii"
                   ? BondLength::kSumOfRadii
                   : BondLength::kBondingDistance;
    b.shear_criterion = t.choice_or("shear_criterion", "strength", {"strength", "coulomb"}) ==
                                "strength"
                            ? BondShearCriterion::kStrength
                            : BondShearCriterion::kCoulomb;
    b.shear_spring = t.choice_or("shear_spring", "bond", {"bond", "bond_and_contact"}) == "bond"
                         ? BondShearSpring::kBond
                         : BondShearSpring::kBondAndContact;
    // Absent: never crushed (the paper). Given: > 0, the bond breaks when F_n >= S A.
    b.compressive_strength = 0.0;
    if (t.has("compressive_strength")) b.compressive_strength = positive(t, "compressive_strength", "Pa");
  } else {
    b.model = BondModel::kParallel;
    reject_keys(t, {"youngs_modulus", "shear_modulus", "shear_strength", "length", "shear_criterion",
                    "shear_spring", "compressive_strength"},
                "is a key of the contact bond; the parallel bond takes radius_multiplier, "
                "normal_stiffness, shear_stiffness [Pa/m], tensile_strength, cohesion [Pa], "
                "friction_angle_deg [deg] and thickness [m]");
    b.youngs_modulus = b.shear_modulus = b.shear_strength = 0.0;
    b.radius_multiplier = t.number_or("radius_multiplier", 1.0, "-");
    if (!(b.radius_multiplier > 0.0)) t.fail("radius_multiplier", "must be > 0 [-]");
    b.normal_stiffness_area = positive(t, "normal_stiffness", "Pa/m");
    b.shear_stiffness_area = positive(t, "shear_stiffness", "Pa/m");
    b.tensile_strength = non_negative(t, "tensile_strength", "Pa");
    b.cohesion = non_negative(t, "cohesion", "Pa");
    const double angle_deg = t.number_or("friction_angle_deg", 0.0, "deg");
    if (!(angle_deg >= 0.0 && angle_deg < 90.0)) t.fail("friction_angle_deg", "must be in [0, 90) [deg]");
    b.friction_angle = scene::radians_from_degrees(angle_deg);
    m.bond_thickness.reset();
    if (t.has("thickness")) m.bond_thickness = positive(t, "thickness", "m");
  }
  m.bond_gap_tolerance = t.number_or("gap_tolerance", 0.0, "m");
  if (!(m.bond_gap_tolerance >= 0.0)) t.fail("gap_tolerance", "must be >= 0 [m]");
}

MassModel mass_model_from(const std::string& s) {
  if (s == "sphere") return MassModel::kSphere;
  if (s == "disc") return MassModel::kDisc;
  return MassModel::kAreal;
}

void read_particles(TableReader t, DemMaterial& m) {
  if (!t.has("sizes"))
    t.fail("sizes", "missing required key: sizes = [{ radius = 60.0, fraction = 0.5 }, ...] "
                    "(radius [m], number fraction [-])");
  m.sizes.clear();
  double sum = 0.0;
  for (TableReader s : t.tables("sizes")) {
    ParticleSize p;
    p.radius = s.number("radius", "m");
    if (!(p.radius > 0.0)) s.fail("radius", "must be > 0 [m]");
    p.fraction = s.number("fraction", "-");
    if (!(p.fraction > 0.0 && p.fraction <= 1.0)) s.fail("fraction", "must be in (0, 1]");
    sum += p.fraction;
    m.sizes.push_back(p);
  }
  if (m.sizes.empty()) t.fail("sizes", "must list at least one size");
  if (std::abs(sum - 1.0) > 1e-9)
    t.fail("sizes", "the number fractions sum to " + std::to_string(sum) + ", not 1");
}

void read_stress(TableReader t, DemMaterial& m) {
  m.thickness_rule = t.choice("thickness_rule", {"given", "packing"}) == "given"
                         ? ThicknessRule::kGiven
                         : ThicknessRule::kPacking;
  m.thickness = 0.0;
  if (m.thickness_rule == ThicknessRule::kGiven) {
    m.thickness = t.number("thickness", "m");
    if (!(m.thickness > 0.0)) t.fail("thickness", "must be > 0 [m]");
  }
}

void read_laboratory(TableReader t, DemMaterial& m) {
  LaboratoryDefaults& l = m.laboratory;
  auto positive_or_unset = [&](const char* key, const char* unit) -> std::optional<double> {
    const std::optional<double> v = t.maybe_number(key, unit);
    if (v && !(*v > 0.0)) t.fail(key, std::string("must be > 0 [") + unit + "]");
    return v;
  };
  l.specimen_width = positive_or_unset("specimen_width", "m");
  l.specimen_height = positive_or_unset("specimen_height", "m");
  l.compaction_stress = positive_or_unset("compaction_stress", "Pa");
  l.time_step = positive_or_unset("time_step", "s");
  l.time_step_safety = positive_or_unset("time_step_safety", "-");
  if (l.time_step_safety && *l.time_step_safety > 1.3)
    t.fail("time_step_safety", "must be in (0, 1.3] [-] (beyond 1.3 x the critical step the tests are wrong)");
  if (l.time_step && l.time_step_safety)
    t.fail("time_step_safety", "give time_step [s] or time_step_safety [-], not both");
  l.strain_rate = positive_or_unset("strain_rate", "1/s");
  l.seating_stress = positive_or_unset("seating_stress", "Pa");
  l.averaging_steps = t.maybe_integer("averaging_steps", "steps");
  if (l.averaging_steps && !(*l.averaging_steps >= 1 && *l.averaging_steps <= 1000000))
    t.fail("averaging_steps", "must be in [1, 1e6] [steps]");
}

DemMaterial read(TomlDocument doc) {
  DemMaterial m;
  TableReader root = doc.root();
  m.name = root.string("name");
  if (m.name.empty()) root.fail("name", "must not be empty");
  TableReader contact = root.table("contact");
  TableReader bonds = root.table("bonds");
  TableReader particles = root.table("particles");
  // The mass model first: it says what the density is (per volume or per area).
  m.mass_model = mass_model_from(particles.choice("mass_model", {"sphere", "disc", "areal"}));
  read_contact(contact, m);
  read_bonds(bonds, m);
  read_particles(particles, m);
  TableReader stress = root.table("stress");
  read_stress(stress, m);
  if (std::optional<TableReader> lab = root.maybe_table("laboratory")) read_laboratory(*lab, m);
  doc.check_all_read();
  std::string err;
  if (!m.IsValid(&err)) stress.fail_table(err);  // combinations (e.g. disc mass, packing rule)
  return m;
}

// Shortest representation that reads back to the same double, always with a '.' or an
// exponent so that TOML reads a float.
std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// An angle [rad] as the degrees of a file: the shortest decimal whose conversion
// (scene::radians_from_degrees) gives back exactly `radians`, so that the file reads back to
// the same number. Every angle read from a file has one; a neighbour of rad x 180 / pi is it.
std::string degrees(double radians) {
  double d = radians / scene::radians_from_degrees(1.0);
  for (int k = 0; k < 8; ++k) d = std::nextafter(d, -INFINITY);
  std::string best;
  for (int k = 0; k < 17; ++k, d = std::nextafter(d, INFINITY)) {
    if (scene::radians_from_degrees(d) != radians) continue;
    const std::string s = number(d);
    if (best.empty() || s.size() < best.size()) best = s;
  }
  return best.empty() ? number(radians / scene::radians_from_degrees(1.0)) : best;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

DemMaterial parse_material(std::string_view toml_text, const std::string& file_name) {
  return read(TomlDocument::parse_string(toml_text, file_name));
}

DemMaterial read_material_file(const std::filesystem::path& file) {
  return read(TomlDocument::parse_file(file));
}

void write_material(const DemMaterial& m, std::ostream& out, const std::string& header) {
  std::string err;
  if (!m.IsValid(&err)) throw std::invalid_argument(err);
  if (!header.empty()) {
    std::istringstream lines(header);
    for (std::string line; std::getline(lines, line);) out << (line.empty() ? "#" : "# " + line) << "\n";
    out << "\n";
  }
  auto line = [&](const std::string& key, const std::string& value, const std::string& comment) {
    std::string l = key + " = " + value;
    if (l.size() < 32) l.resize(32, ' ');
    out << l << " # " << comment << "\n";
  };
  line("name", quoted(m.name), "label written into every output");
  // [contact]: the paper's Hertz-Mindlin lines exactly as they always were; the other models
  // and the optional sub-models add their keys only when they are in use.
  if (m.contact == ContactLaw::kHertzMindlin) {
    out << "\n[contact]  # particle-particle contact: Hertz-Mindlin, PFC form (docs/conventions.md)\n";
    line("shear_modulus", number(m.shear_modulus), "G [Pa]");
    line("poisson_ratio", number(m.poisson_ratio), "nu [-]");
  } else {
    out << "\n[contact]  # particle-particle contact: linear springs (docs/materials.md)\n";
    line("model", quoted("linear"), "F_n = k_n U_n, dF_s = k_s v_t dt");
    if (m.linear_stiffness == LinearStiffness::kGiven) {
      line("normal_stiffness", number(m.normal_stiffness), "k_n [N/m]; springs in series");
      line("shear_stiffness", number(m.shear_stiffness), "k_s [N/m]");
    } else {
      line("effective_modulus", number(m.effective_modulus),
           "E* [Pa]; k_n = E* A / L, A = 2 r_min x 1 m, L = r_a + r_b");
      line("stiffness_ratio", number(m.stiffness_ratio), "kappa = k_n / k_s [-]");
    }
  }
  if (m.mass_model == MassModel::kAreal)
    line("density", number(m.density), "areal density [kg/m^2]");
  else
    line("density", number(m.density), "grain density [kg/m^3]");
  line("friction", number(m.friction), "working friction mu [-] (0 while the specimen is prepared)");
  line("damping", quoted(to_string(m.damping)), "\"local\" (PFC), \"viscous\" or \"none\"");
  if (m.damping != DampingType::kNone)
    line("damping_coefficient", number(m.damping_coefficient), "alpha (local) or beta (viscous) [-]");
  if (m.restitution != 1.0)
    line("restitution", number(m.restitution), "e [-] of the normal dashpot");
  if (m.damping_ratio != 0.0)
    line("damping_ratio", number(m.damping_ratio), "zeta [-]: normal dashpot, fraction of critical");
  if (m.dashpot_coefficient != 0.0)
    line("dashpot_coefficient", number(m.dashpot_coefficient), "c_n [N s/m]: constant normal dashpot");
  if (m.rolling_friction != 0.0) {
    line("rolling_friction", number(m.rolling_friction), "mu_r [-]: |M_r| <= mu_r R_eff F_n");
    line("rolling_stiffness_factor", number(m.rolling_stiffness_factor), "k_r = factor k_s R_eff^2 [-]");
  }
  if (!m.rotation) line("rotation", "false", "the particles never spin");
  // [bonds]
  const BondParameters& b = m.bond;
  if (!m.bonded) {
    out << "\n[bonds]\n";
    line("model", quoted("none"), "an unbonded granular material: no bonds are made");
  } else if (b.model == BondModel::kContact) {
    out << "\n[bonds]  # created between touching particles after preparation (solver/bond.h)\n";
    line("youngs_modulus", number(b.youngs_modulus), "E_b [Pa]; K_n = E_b A / L, A = pi r_min^2");
    line("shear_modulus", number(b.shear_modulus), "G_b [Pa]; K_s = G_b A / L");
    line("tensile_strength", number(b.tensile_strength), "T [Pa]; breaks when K_n (d - L) >= T A");
    line("shear_strength", number(b.shear_strength), "C [Pa]; breaks when |F_s| >= C A");
    line("length", quoted(b.length == BondLength::kSumOfRadii ? "sum_of_radii" : "bonding_distance"),
         "L = r_a + r_b, or \"bonding_distance\"");
    line("shear_criterion",
         quoted(b.shear_criterion == BondShearCriterion::kStrength ? "strength" : "coulomb"),
         "\"strength\" (C A) or \"coulomb\" (C A + mu F_n)");
    // Written only when not the default, so that the material files of existing runs stay
    // byte for byte what they were.
    if (b.shear_spring == BondShearSpring::kBondAndContact)
      line("shear_spring", quoted("bond_and_contact"), "K_s + k_t of the contact law in compression");
    if (b.compressive_strength > 0.0)
      line("compressive_strength", number(b.compressive_strength), "S [Pa]; crushed when F_n >= S A");
  } else {
    out << "\n[bonds]  # parallel bonds, created after preparation (solver/bond.h, docs/materials.md)\n";
    line("model", quoted("parallel"), "cement of radius R = lambda r_min beside the contact");
    line("radius_multiplier", number(b.radius_multiplier), "lambda [-]");
    line("normal_stiffness", number(b.normal_stiffness_area), "kn_bar [Pa/m]; A = 2 R t, I = 2 R^3 t / 3");
    line("shear_stiffness", number(b.shear_stiffness_area), "ks_bar [Pa/m]");
    line("tensile_strength", number(b.tensile_strength), "T [Pa]; breaks when -F_n / A + |M| R / I >= T");
    line("cohesion", number(b.cohesion), "c [Pa]; breaks when |F_s| / A >= c + (F_n / A) tan(phi)");
    line("friction_angle_deg", degrees(b.friction_angle), "phi [deg]");
    if (m.bond_thickness) line("thickness", number(*m.bond_thickness), "t [m] of the cement");
  }
  if (m.bonded) line("gap_tolerance", number(m.bond_gap_tolerance), "[m] pairs with a gap up to this are bonded");
  out << "\n[particles]\n";
  if (m.mass_model == MassModel::kAreal)
    line("mass_model", quoted(to_string(m.mass_model)), "m = rho_A pi r^2, I = m r^2 / 2 (rho_A [kg/m^2])");
  else
    line("mass_model", quoted(to_string(m.mass_model)),
         "\"sphere\": m = rho 4/3 pi r^3 (the paper), \"disc\": m = rho pi r^2 t");
  out << "sizes = [  # radius [m], number fraction [-]\n";
  for (const ParticleSize& s : m.sizes)
    out << "  { radius = " << number(s.radius) << ", fraction = " << number(s.fraction) << " },\n";
  out << "]\n";
  out << "\n[stress]  # out-of-plane thickness t that turns 2D forces into stresses\n";
  line("thickness_rule", quoted(to_string(m.thickness_rule)),
       "\"given\", or \"packing\": t = (4/3) (sum r^3 / sum r^2) phi_2D of the specimen");
  if (m.thickness_rule == ThicknessRule::kGiven) line("thickness", number(m.thickness), "t [m]");
  const LaboratoryDefaults& l = m.laboratory;
  if (!l.empty()) {
    out << "\n[laboratory]  # defaults of the laboratory tests (command-line options override)\n";
    if (l.specimen_width) line("specimen_width", number(*l.specimen_width), "[m]");
    if (l.specimen_height) line("specimen_height", number(*l.specimen_height), "[m]");
    if (l.compaction_stress) line("compaction_stress", number(*l.compaction_stress), "[Pa]");
    if (l.time_step) line("time_step", number(*l.time_step), "dt [s]");
    if (l.time_step_safety) line("time_step_safety", number(*l.time_step_safety), "dt / critical step [-]");
    if (l.strain_rate) line("strain_rate", number(*l.strain_rate), "[1/s]");
    if (l.seating_stress) line("seating_stress", number(*l.seating_stress), "platens while relaxing [Pa]");
    if (l.averaging_steps)
      line("averaging_steps", std::to_string(*l.averaging_steps), "window of the peak and servo means [steps]");
  }
}

void write_material_file(const DemMaterial& material, const std::filesystem::path& file,
                         const std::string& header) {
  std::ostringstream text;
  write_material(material, text, header);
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write the material file " + file.string());
  out << text.str();
  if (!out) throw std::runtime_error("error while writing the material file " + file.string());
}

}  // namespace demcal::material
