#include "experiments/biaxial/material_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "experiments/scene/config_error.h"
#include "experiments/scene/toml_reader.h"

namespace demcal::biaxial {

namespace {

using scene::TableReader;
using scene::TomlDocument;

DampingType damping_from(const std::string& s) {
  if (s == "local") return DampingType::kLocal;
  if (s == "viscous") return DampingType::kViscous;
  return DampingType::kNone;
}

void read_contact(TableReader t, DemMaterial& m) {
  m.shear_modulus = t.number("shear_modulus", "Pa");
  if (!(m.shear_modulus > 0.0)) t.fail("shear_modulus", "must be > 0 [Pa]");
  m.poisson_ratio = t.number("poisson_ratio", "-");
  if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5)) t.fail("poisson_ratio", "must be in [0, 0.5)");
  m.density = t.number("density", "kg/m^3");
  if (!(m.density > 0.0)) t.fail("density", "must be > 0 [kg/m^3]");
  m.friction = t.number("friction", "-");
  if (!(m.friction >= 0.0)) t.fail("friction", "must be >= 0");
  m.damping = damping_from(t.choice("damping", {"local", "viscous", "none"}));
  m.damping_coefficient = 0.0;
  if (m.damping != DampingType::kNone) {
    m.damping_coefficient = t.number("damping_coefficient", "-");
    if (!(m.damping_coefficient >= 0.0 && m.damping_coefficient < 1.0))
      t.fail("damping_coefficient", "must be in [0, 1)");
  }
}

void read_bonds(TableReader t, DemMaterial& m) {
  BondParameters& b = m.bond;
  auto positive = [&](const char* key, const char* unit) {
    const double v = t.number(key, unit);
    if (!(v > 0.0)) t.fail(key, std::string("must be > 0 [") + unit + "]");
    return v;
  };
  b.youngs_modulus = positive("youngs_modulus", "Pa");
  b.shear_modulus = positive("shear_modulus", "Pa");
  // Zero strengths are allowed (solver/bond.h): the bonds break at their first step.
  auto non_negative = [&](const char* key, const char* unit) {
    const double v = t.number(key, unit);
    if (!(v >= 0.0)) t.fail(key, std::string("must be >= 0 [") + unit + "]");
    return v;
  };
  b.tensile_strength = non_negative("tensile_strength", "Pa");
  b.shear_strength = non_negative("shear_strength", "Pa");
  b.length = t.choice_or("length", "sum_of_radii", {"sum_of_radii", "bonding_distance"}) ==
                     "sum_of_radii"
                 ? BondLength::kSumOfRadii
                 : BondLength::kBondingDistance;
  b.shear_criterion = t.choice_or("shear_criterion", "strength", {"strength", "coulomb"}) ==
                              "strength"
                          ? BondShearCriterion::kStrength
                          : BondShearCriterion::kCoulomb;
  m.bond_gap_tolerance = t.number_or("gap_tolerance", 0.0, "m");
  if (!(m.bond_gap_tolerance >= 0.0)) t.fail("gap_tolerance", "must be >= 0 [m]");
}

void read_particles(TableReader t, DemMaterial& m) {
  m.mass_model = t.choice("mass_model", {"sphere", "disc"}) == "sphere" ? MassModel::kSphere
                                                                        : MassModel::kDisc;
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

DemMaterial read(TomlDocument doc) {
  DemMaterial m;
  TableReader root = doc.root();
  m.name = root.string("name");
  if (m.name.empty()) root.fail("name", "must not be empty");
  read_contact(root.table("contact"), m);
  read_bonds(root.table("bonds"), m);
  read_particles(root.table("particles"), m);
  TableReader stress = root.table("stress");
  read_stress(stress, m);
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
  out << "\n[contact]  # particle-particle contact: Hertz-Mindlin, PFC form (docs/conventions.md)\n";
  line("shear_modulus", number(m.shear_modulus), "G [Pa]");
  line("poisson_ratio", number(m.poisson_ratio), "nu [-]");
  line("density", number(m.density), "grain density [kg/m^3]");
  line("friction", number(m.friction), "working friction mu [-] (0 while the specimen is prepared)");
  line("damping", quoted(to_string(m.damping)), "\"local\" (PFC), \"viscous\" or \"none\"");
  if (m.damping != DampingType::kNone)
    line("damping_coefficient", number(m.damping_coefficient), "alpha (local) or beta (viscous) [-]");
  out << "\n[bonds]  # created between touching particles after preparation (solver/bond.h)\n";
  line("youngs_modulus", number(m.bond.youngs_modulus), "E_b [Pa]; K_n = E_b A / L, A = pi r_min^2");
  line("shear_modulus", number(m.bond.shear_modulus), "G_b [Pa]; K_s = G_b A / L");
  line("tensile_strength", number(m.bond.tensile_strength), "T [Pa]; breaks when K_n (d - L) >= T A");
  line("shear_strength", number(m.bond.shear_strength), "C [Pa]; breaks when |F_s| >= C A");
  line("length", quoted(m.bond.length == BondLength::kSumOfRadii ? "sum_of_radii" : "bonding_distance"),
       "L = r_a + r_b, or \"bonding_distance\"");
  line("shear_criterion",
       quoted(m.bond.shear_criterion == BondShearCriterion::kStrength ? "strength" : "coulomb"),
       "\"strength\" (C A) or \"coulomb\" (C A + mu F_n)");
  line("gap_tolerance", number(m.bond_gap_tolerance), "[m] pairs with a gap up to this are bonded");
  out << "\n[particles]\n";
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

}  // namespace demcal::biaxial
