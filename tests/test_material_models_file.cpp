// The material models of a material file (experiments/material/material_file.h,
// docs/materials.md): the paper's file reads and writes exactly as before the linear, dashpot,
// rolling, areal-mass and parallel-bond models existed; each new model round-trips bit for bit;
// every misuse (keys of a model not chosen, two dashpots, both spring forms, ranges, NaN) names
// the file, the key and its line. Also the same keys in a scene file.
#include <cmath>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "experiments/material/dem_material.h"
#include "experiments/material/material_file.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/scene_config.h"
#include "experiments/scene/toml_reader.h"
#include "solver/mass_model.h"

using demcal::BondModel;
using demcal::ContactLaw;
using demcal::LinearStiffness;
using demcal::MassModel;
using demcal::material::DemMaterial;
using demcal::material::parse_material;
using demcal::material::read_material_file;
using demcal::material::ThicknessRule;
using demcal::material::write_material;
using demcal::scene::ConfigError;

namespace {

const char* kFile = "models.toml";

// What write_material wrote for data/materials/li2022.toml before the new models existed
// (captured from that code). A paper-style material must keep being written exactly so: the
// calibration writes calibrated_material.toml in this format.
const char* kLi2022Written = R"__(name = "li2022"                  # label written into every output

[contact]  # particle-particle contact: Hertz-Mindlin, PFC form (docs/conventions.md)
shear_modulus = 2.9e+09          # G [Pa]
poisson_ratio = 0.2              # nu [-]
density = 2500.0                 # grain density [kg/m^3]
friction = 0.3                   # working friction mu [-] (0 while the specimen is prepared)
damping = "local"                # "local" (PFC), "viscous" or "none"
damping_coefficient = 0.4        # alpha (local) or beta (viscous) [-]

[bonds]  # created between touching particles after preparation (solver/bond.h)
youngs_modulus = 2e+08           # E_b [Pa]; K_n = E_b A / L, A = pi r_min^2
shear_modulus = 2e+08            # G_b [Pa]; K_s = G_b A / L
tensile_strength = 1e+07         # T [Pa]; breaks when K_n (d - L) >= T A
shear_strength = 2e+07           # C [Pa]; breaks when |F_s| >= C A
length = "sum_of_radii"          # L = r_a + r_b, or "bonding_distance"
shear_criterion = "strength"     # "strength" (C A) or "coulomb" (C A + mu F_n)
gap_tolerance = 0.0              # [m] pairs with a gap up to this are bonded

[particles]
mass_model = "sphere"            # "sphere": m = rho 4/3 pi r^3 (the paper), "disc": m = rho pi r^2 t
sizes = [  # radius [m], number fraction [-]
  { radius = 60.0, fraction = 0.5 },
  { radius = 80.0, fraction = 0.5 },
]

[stress]  # out-of-plane thickness t that turns 2D forces into stresses
thickness_rule = "given"         # "given", or "packing": t = (4/3) (sum r^3 / sum r^2) phi_2D of the specimen
thickness = 90.0                 # t [m]
)__";

// A valid file; the tests below edit it line by line (line numbers in the comments).
const std::string kBase = R"(name = "m"
[contact]
shear_modulus = 2.9e9
poisson_ratio = 0.2
density = 2500.0
friction = 0.3
damping = "local"
damping_coefficient = 0.4
[bonds]
youngs_modulus = 2.0e8
shear_modulus = 2.0e8
tensile_strength = 1.0e7
shear_strength = 2.0e7
[particles]
mass_model = "sphere"
sizes = [{ radius = 60.0, fraction = 0.5 }, { radius = 80.0, fraction = 0.5 }]
[stress]
thickness_rule = "given"
thickness = 90.0
)";

// kBase with a linear contact (lines 3, 4 replaced) and a parallel bond (lines 10-13 replaced).
const std::string kLinearHertzLines = "shear_modulus = 2.9e9\npoisson_ratio = 0.2\n";
const std::string kContactBondLines =
    "youngs_modulus = 2.0e8\nshear_modulus = 2.0e8\ntensile_strength = 1.0e7\nshear_strength = 2.0e7\n";
const std::string kParallelBondLines =
    "model = \"parallel\"\nnormal_stiffness = 1.0e6\nshear_stiffness = 4.0e5\n"
    "tensile_strength = 1.0e7\ncohesion = 2.0e7\nfriction_angle_deg = 30.0\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string written(const DemMaterial& m) {
  std::ostringstream out;
  write_material(m, out);
  return out.str();
}

ConfigError error_of(const std::string& text) {
  try {
    parse_material(text, kFile);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("the material was accepted:\n" << text);
  throw;  // not reached
}

// The error names the file, the key and the line (in the message too).
void check_error(const std::string& text, const std::string& key, int line) {
  const ConfigError e = error_of(text);
  INFO(e.what());
  CHECK(e.file() == kFile);
  CHECK(e.key() == key);
  CHECK(e.line() == line);
  CHECK(std::string(e.what()).find(key) != std::string::npos);
  CHECK(std::string(e.what()).find(std::string(kFile) + ":" + std::to_string(line)) !=
        std::string::npos);
}

// The paper's material, field by field, as the file gives it.
DemMaterial li2022_by_hand() {
  DemMaterial m;
  m.name = "li2022";
  m.thickness_rule = ThicknessRule::kGiven;
  m.thickness = 90.0;
  return m;  // every other field: DemMaterial's defaults are the paper's
}

}  // namespace

TEST_CASE("li2022.toml reads to the paper's material with every new model off", "[material]") {
  const DemMaterial m = read_material_file(DEMCAL_SOURCE_DIR "/data/materials/li2022.toml");
  CHECK(m == li2022_by_hand());
  CHECK(m.contact == ContactLaw::kHertzMindlin);
  CHECK(m.restitution == 1.0);
  CHECK(m.damping_ratio == 0.0);
  CHECK(m.dashpot_coefficient == 0.0);
  CHECK(m.rolling_friction == 0.0);
  CHECK(m.rolling_stiffness_factor == 1.0);
  CHECK(m.rotation);
  CHECK(m.bond.model == BondModel::kContact);
  CHECK_FALSE(m.bond_thickness.has_value());
  // The contact bond's parameters do not depend on the stress thickness.
  const demcal::BondParameters p = m.bond_parameters(90.0);
  CHECK(p.model == BondModel::kContact);
  CHECK(p.youngs_modulus == m.bond.youngs_modulus);
  CHECK(p.thickness == m.bond.thickness);
  // The solver material is the Hertz material it always was.
  const demcal::Material c = m.contact_material(0.3);
  CHECK(c.contact == ContactLaw::kHertzMindlin);
  CHECK(c.shear_modulus == 2.9e9);
  CHECK(c.poisson_ratio == 0.2);
  CHECK(c.normal_stiffness == 0.0);
  CHECK(c.restitution == 1.0);
  CHECK(c.damping_ratio == 0.0);
  CHECK(c.rolling_friction == 0.0);
  CHECK(c.rotation);
}

TEST_CASE("a paper-style material is written byte for byte as before", "[material]") {
  const DemMaterial m = read_material_file(DEMCAL_SOURCE_DIR "/data/materials/li2022.toml");
  CHECK(written(m) == kLi2022Written);
  CHECK(written(li2022_by_hand()) == kLi2022Written);
  CHECK(parse_material(kLi2022Written, kFile) == m);
}

TEST_CASE("linear contacts round-trip: given springs and the scale-free form", "[material]") {
  SECTION("given k_n, k_s with a restitution dashpot") {
    const DemMaterial m = parse_material(
        replaced(replaced(kBase, kLinearHertzLines,
                          "model = \"linear\"\nnormal_stiffness = 1.0e8\nshear_stiffness = 2.5e7\n"),
                 "damping_coefficient = 0.4\n", "damping_coefficient = 0.4\nrestitution = 0.5\n"),
        kFile);
    CHECK(m.contact == ContactLaw::kLinear);
    CHECK(m.linear_stiffness == LinearStiffness::kGiven);
    CHECK(m.normal_stiffness == 1.0e8);
    CHECK(m.shear_stiffness == 2.5e7);
    CHECK(m.restitution == 0.5);
    const demcal::Material c = m.contact_material(0.3);
    CHECK(c.contact == ContactLaw::kLinear);
    CHECK(c.linear_stiffness == LinearStiffness::kGiven);
    CHECK(c.normal_stiffness == 1.0e8);
    CHECK(c.shear_stiffness == 2.5e7);
    CHECK(c.restitution == 0.5);
    const std::string text = written(m);
    CHECK(text.find("model = \"linear\"") != std::string::npos);
    CHECK(text.find("shear_modulus = 2.9") == std::string::npos);
    CHECK(parse_material(text, kFile) == m);
    CHECK(written(parse_material(text, kFile)) == text);
  }
  SECTION("scale-free E*, kappa with every optional sub-model, from a DemMaterial") {
    DemMaterial m;
    m.name = "scale-free";
    m.contact = ContactLaw::kLinear;
    m.linear_stiffness = LinearStiffness::kScaleFree;
    m.effective_modulus = 1.0e9 / 3.0;
    m.stiffness_ratio = 2.0 / 3.0 + 1.0;
    m.damping_ratio = 0.1 + 0.2;
    m.rolling_friction = 0.05 / 3.0;
    m.rolling_stiffness_factor = 0.7;
    const DemMaterial back = parse_material(written(m), kFile);
    CHECK(back == m);
    CHECK(back.effective_modulus == m.effective_modulus);
    CHECK(back.damping_ratio == m.damping_ratio);
    CHECK(back.rolling_stiffness_factor == 0.7);
    const demcal::Material c = back.contact_material(0.0);
    CHECK(c.linear_stiffness == LinearStiffness::kScaleFree);
    CHECK(c.effective_modulus == m.effective_modulus);
    CHECK(c.stiffness_ratio == m.stiffness_ratio);
    CHECK(c.damping_ratio == m.damping_ratio);
    CHECK(c.rolling_friction == m.rolling_friction);
    CHECK(c.rolling_stiffness_factor == 0.7);

    DemMaterial d = m;  // a constant dashpot, particles that never spin
    d.damping_ratio = 0.0;
    d.rolling_friction = 0.0;
    d.rolling_stiffness_factor = 1.0;
    d.dashpot_coefficient = 12.5;
    d.rotation = false;
    const std::string text = written(d);
    CHECK(text.find("rolling") == std::string::npos);
    CHECK(text.find("rotation = false") != std::string::npos);
    CHECK(parse_material(text, kFile) == d);
    CHECK_FALSE(parse_material(text, kFile).contact_material(0.0).rotation);
  }
}

TEST_CASE("parallel bonds round-trip; the cement is as thick as the slice unless given", "[material]") {
  const DemMaterial m = parse_material(replaced(kBase, kContactBondLines, kParallelBondLines), kFile);
  CHECK(m.bond.model == BondModel::kParallel);
  CHECK(m.bond.radius_multiplier == 1.0);
  CHECK(m.bond.normal_stiffness_area == 1.0e6);
  CHECK(m.bond.shear_stiffness_area == 4.0e5);
  CHECK(m.bond.tensile_strength == 1.0e7);
  CHECK(m.bond.cohesion == 2.0e7);
  CHECK(m.bond.friction_angle == Approx(M_PI / 6.0).epsilon(1e-15));
  CHECK_FALSE(m.bond_thickness.has_value());
  CHECK(m.bond_parameters(90.0).thickness == 90.0);  // the stress thickness
  CHECK(m.bond_parameters(42.0).thickness == 42.0);
  const std::string text = written(m);
  CHECK(text.find("friction_angle_deg = 30.0 ") != std::string::npos);
  CHECK(text.find("youngs_modulus") == std::string::npos);
  CHECK(parse_material(text, kFile) == m);

  DemMaterial t = m;  // an explicit cement thickness and awkward numbers
  t.bond_thickness = 1.0 / 3.0;
  t.bond.radius_multiplier = 0.5 + 1e-12;
  for (double deg : {0.0, 12.345678901234567, 100.0 / 3.0, 89.99}) {
    t.bond.friction_angle = demcal::scene::radians_from_degrees(deg);
    const DemMaterial back = parse_material(written(t), kFile);
    CHECK(back == t);
    CHECK(back.bond.friction_angle == t.bond.friction_angle);
  }
  CHECK(t.bond_parameters(90.0).thickness == 1.0 / 3.0);
  std::string err;
  DemMaterial c = li2022_by_hand();  // a cement thickness with the contact bond is invalid
  c.bond_thickness = 1.0;
  CHECK_FALSE(c.IsValid(&err));
}

TEST_CASE("the areal mass model: density per unit area, no thickness needed", "[material]") {
  const DemMaterial m = parse_material(
      replaced(replaced(replaced(kBase, "mass_model = \"sphere\"", "mass_model = \"areal\""),
                        "thickness_rule = \"given\"", "thickness_rule = \"packing\""),
               "thickness = 90.0\n", ""),
      kFile);
  CHECK(m.mass_model == MassModel::kAreal);
  CHECK(m.density == 2500.0);  // [kg/m^2]
  CHECK(demcal::particle_mass(m.mass_model, 60.0, m.density, 0.0) == Approx(2500.0 * M_PI * 3600.0));
  const std::string text = written(m);
  CHECK(text.find("mass_model = \"areal\"") != std::string::npos);
  CHECK(text.find("[kg/m^2]") != std::string::npos);
  CHECK(parse_material(text, kFile) == m);
}

TEST_CASE("misused model keys, two dashpots and bad numbers name the file, key and line", "[material]") {
  const std::string linear = replaced(kBase, kLinearHertzLines,
                                      "model = \"linear\"\nnormal_stiffness = 1.0e8\nshear_stiffness = 2.5e7\n");
  // Both spring forms (effective_modulus on line 6).
  check_error(replaced(linear, "shear_stiffness = 2.5e7\n",
                       "shear_stiffness = 2.5e7\neffective_modulus = 1.0e9\n"),
              "contact.effective_modulus", 6);
  // A Hertz key with the linear law, a linear key with Hertz.
  check_error(replaced(linear, "density = 2500.0\n", "poisson_ratio = 0.2\ndensity = 2500.0\n"),
              "contact.poisson_ratio", 6);
  check_error(replaced(kBase, "density = 2500.0\n", "normal_stiffness = 1.0e8\ndensity = 2500.0\n"),
              "contact.normal_stiffness", 5);
  check_error(replaced(kBase, "density = 2500.0\n", "stiffness_ratio = 2.0\ndensity = 2500.0\n"),
              "contact.stiffness_ratio", 5);
  // The linear law without springs (reported at the table), or with half a form.
  check_error(replaced(kBase, kLinearHertzLines, "model = \"linear\"\n"), "contact.normal_stiffness", 2);
  check_error(replaced(kBase, kLinearHertzLines, "model = \"linear\"\neffective_modulus = 1.0e9\n"),
              "contact.stiffness_ratio", 2);
  // Bad numbers.
  check_error(replaced(linear, "normal_stiffness = 1.0e8", "normal_stiffness = -1.0e8"),
              "contact.normal_stiffness", 4);
  check_error(replaced(linear, "shear_stiffness = 2.5e7", "shear_stiffness = nan"),
              "contact.shear_stiffness", 5);
  check_error(replaced(kBase, kLinearHertzLines,
                       "model = \"linear\"\neffective_modulus = inf\nstiffness_ratio = 2.0\n"),
              "contact.effective_modulus", 4);
  check_error(replaced(kBase, kLinearHertzLines,
                       "model = \"linear\"\neffective_modulus = 1.0e9\nstiffness_ratio = 0.0\n"),
              "contact.stiffness_ratio", 5);
}

TEST_CASE("dashpot, rolling and rotation keys are checked with their lines", "[material]") {
  const std::string after = "damping_coefficient = 0.4\n";  // line 8; new keys from line 9
  check_error(replaced(kBase, after, after + "restitution = 0.5\ndamping_ratio = 0.1\n"),
              "contact.damping_ratio", 10);
  check_error(replaced(kBase, after, after + "dashpot_coefficient = 1.0\nrestitution = 0.5\n"),
              "contact.restitution", 10);
  check_error(replaced(kBase, after, after + "damping_ratio = 1.0\n"), "contact.damping_ratio", 9);
  check_error(replaced(kBase, after, after + "dashpot_coefficient = -1.0\n"),
              "contact.dashpot_coefficient", 9);
  check_error(replaced(kBase, after, after + "restitution = 0.0\n"), "contact.restitution", 9);
  check_error(replaced(kBase, after, after + "rolling_stiffness_factor = 0.5\n"),
              "contact.rolling_stiffness_factor", 9);
  check_error(replaced(kBase, after, after + "rolling_friction = 0.0\nrolling_stiffness_factor = 0.5\n"),
              "contact.rolling_stiffness_factor", 10);
  check_error(replaced(kBase, after, after + "rolling_friction = 0.1\nrolling_stiffness_factor = 0.0\n"),
              "contact.rolling_stiffness_factor", 10);
  check_error(replaced(kBase, after, after + "rolling_friction = -0.1\n"), "contact.rolling_friction", 9);
  check_error(replaced(kBase, after, after + "rolling_friction = 0.1\nrotation = false\n"),
              "contact.rotation", 10);
  check_error(replaced(kBase, after, after + "rotation = 0\n"), "contact.rotation", 9);
  check_error(replaced(kBase, after, after + "model = \"hooke\"\n"), "contact.model", 9);
  // Each alone is accepted.
  for (const char* keys : {"restitution = 0.5\n", "damping_ratio = 0.1\n", "dashpot_coefficient = 1.0\n",
                           "rolling_friction = 0.1\nrolling_stiffness_factor = 0.5\n", "rotation = false\n"}) {
    INFO(keys);
    const DemMaterial m = parse_material(replaced(kBase, after, after + keys), kFile);
    CHECK(parse_material(written(m), kFile) == m);
  }
}

TEST_CASE("bond keys of the other bond model, and bad parallel-bond numbers, are errors", "[material]") {
  const std::string parallel = replaced(kBase, kContactBondLines, kParallelBondLines);
  // Parallel lines: 10 model, 11 normal_stiffness, 12 shear_stiffness, 13 tensile_strength,
  // 14 cohesion, 15 friction_angle_deg; an added key is on line 16.
  const std::string last = "friction_angle_deg = 30.0\n";
  for (const char* key : {"youngs_modulus = 2.0e8", "shear_modulus = 2.0e8", "shear_strength = 2.0e7",
                          "length = \"sum_of_radii\"", "shear_criterion = \"coulomb\"",
                          "shear_spring = \"bond\""}) {
    const std::string k(key);
    check_error(replaced(parallel, last, last + k + "\n"), "bonds." + k.substr(0, k.find(' ')), 16);
    CHECK(std::string(error_of(replaced(parallel, last, last + k + "\n")).what()).find("contact bond") !=
          std::string::npos);
  }
  const std::string strength = "shear_strength = 2.0e7\n";  // line 13 of kBase
  for (const char* key : {"radius_multiplier = 1.0", "normal_stiffness = 1.0e6", "shear_stiffness = 1.0e6",
                          "cohesion = 1.0e6", "friction_angle_deg = 30.0", "thickness = 1.0"}) {
    const std::string k(key);
    check_error(replaced(kBase, strength, strength + k + "\n"), "bonds." + k.substr(0, k.find(' ')), 14);
    CHECK(std::string(error_of(replaced(kBase, strength, strength + k + "\n")).what()).find("parallel") !=
          std::string::npos);
  }
  check_error(replaced(parallel, "friction_angle_deg = 30.0", "friction_angle_deg = 90.0"),
              "bonds.friction_angle_deg", 15);
  check_error(replaced(parallel, "friction_angle_deg = 30.0", "friction_angle_deg = -1.0"),
              "bonds.friction_angle_deg", 15);
  check_error(replaced(parallel, last, last + "thickness = 0.0\n"), "bonds.thickness", 16);
  check_error(replaced(parallel, last, last + "radius_multiplier = 0.0\n"), "bonds.radius_multiplier", 16);
  check_error(replaced(parallel, "shear_stiffness = 4.0e5", "shear_stiffness = -4.0e5"),
              "bonds.shear_stiffness", 12);
  check_error(replaced(parallel, "normal_stiffness = 1.0e6", "normal_stiffness = nan"),
              "bonds.normal_stiffness", 11);
  check_error(replaced(parallel, "cohesion = 2.0e7", "cohesion = -1.0"), "bonds.cohesion", 14);
  check_error(replaced(parallel, "cohesion = 2.0e7\n", ""), "bonds.cohesion", 9);
  check_error(replaced(parallel, "model = \"parallel\"", "model = \"beam\""), "bonds.model", 10);
  check_error(replaced(kBase, "mass_model = \"sphere\"", "mass_model = \"cylinder\""),
              "particles.mass_model", 15);
}

TEST_CASE("the contact bond's shear spring: bond (default, not written) or bond_and_contact", "[material]") {
  const std::string strength = "shear_strength = 2.0e7\n";  // line 13 of kBase
  const DemMaterial plain = parse_material(kBase, kFile);
  CHECK(plain.bond.shear_spring == demcal::BondShearSpring::kBond);
  CHECK(written(plain).find("shear_spring") == std::string::npos);
  const std::string both = replaced(kBase, strength, strength + "shear_spring = \"bond_and_contact\"\n");
  const DemMaterial m = parse_material(both, kFile);
  CHECK(m.bond.shear_spring == demcal::BondShearSpring::kBondAndContact);
  CHECK(m.bond_parameters(90.0).shear_spring == demcal::BondShearSpring::kBondAndContact);
  CHECK(written(m).find("shear_spring = \"bond_and_contact\"") != std::string::npos);
  CHECK(parse_material(written(m), kFile) == m);
  check_error(replaced(kBase, strength, strength + "shear_spring = \"contact\"\n"), "bonds.shear_spring", 14);
}

TEST_CASE("the contact bond's compressive strength: absent (never crushed, not written) or > 0", "[material]") {
  const std::string strength = "shear_strength = 2.0e7\n";  // line 13 of kBase
  const DemMaterial plain = parse_material(kBase, kFile);
  CHECK(plain.bond.compressive_strength == 0.0);
  CHECK(written(plain).find("compressive_strength") == std::string::npos);
  const DemMaterial m = parse_material(replaced(kBase, strength, strength + "compressive_strength = 5.0e7\n"), kFile);
  CHECK(m.bond.compressive_strength == 5.0e7);
  CHECK(m.bond_parameters(90.0).compressive_strength == 5.0e7);
  CHECK_FALSE(m == plain);
  CHECK(written(m).find("compressive_strength = 5e+07") != std::string::npos);
  CHECK(parse_material(written(m), kFile) == m);
  check_error(replaced(kBase, strength, strength + "compressive_strength = 0.0\n"), "bonds.compressive_strength", 14);
  check_error(replaced(kBase, strength, strength + "compressive_strength = -1.0\n"), "bonds.compressive_strength", 14);
  // Not a key of the parallel bond.
  const std::string parallel = replaced(kBase, kContactBondLines, kParallelBondLines);
  const std::string last = "friction_angle_deg = 30.0\n";
  check_error(replaced(parallel, last, last + "compressive_strength = 5.0e7\n"), "bonds.compressive_strength", 16);
}

TEST_CASE("scene files take the new material, mass and bond keys", "[material][scene]") {
  const std::string scene = R"([simulation]
mass_model = "areal"
thickness = 0.5
dt = 1.0e-6
steps = 10

[[material]]
name = "rock"
contact = "linear"
effective_modulus = 1.0e8
stiffness_ratio = 2.0
density = 20.0
friction = 0.5
damping_ratio = 0.1
rolling_friction = 0.2
rolling_stiffness_factor = 0.5

[[material]]
name = "wall"
contact = "linear"
effective_modulus = 2.0e8
stiffness_ratio = 1.5
density = 30.0
friction = 0.1
dashpot_coefficient = 3.0
rotation = false

[[particle]]
x = 0.0
y = 0.0
r = 0.01
material = "rock"

[[particle]]
x = 0.02
y = 0.0
r = 0.01
material = "wall"

[bonds]
groups = ["rock", "wall"]
model = "parallel"
radius_multiplier = 0.8
normal_stiffness = 1.0e9
shear_stiffness = 5.0e8
tensile_strength = 1.0e6
cohesion = 2.0e6
friction_angle_deg = 30.0
)";
  const std::filesystem::path file = "/nowhere/models.toml";
  const auto d = demcal::scene::parse_scene(scene, file);
  CHECK(d.setup.options.mass_model == MassModel::kAreal);
  REQUIRE(d.setup.materials.size() == 2);
  const demcal::Material& rock = d.setup.materials[0];
  CHECK(rock.linear_stiffness == LinearStiffness::kScaleFree);
  CHECK(rock.effective_modulus == 1.0e8);
  CHECK(rock.stiffness_ratio == 2.0);
  CHECK(rock.damping_ratio == 0.1);
  CHECK(rock.rolling_friction == 0.2);
  CHECK(rock.rolling_stiffness_factor == 0.5);
  CHECK(rock.rotation);
  const demcal::Material& wall = d.setup.materials[1];
  CHECK(wall.dashpot_coefficient == 3.0);
  CHECK(wall.rolling_friction == 0.0);
  CHECK_FALSE(wall.rotation);
  CHECK(d.units["material.density"] == "kg/m^2");
  REQUIRE(d.bonds.has_value());
  const demcal::BondParameters& b = d.bonds->parameters;
  CHECK(b.model == BondModel::kParallel);
  CHECK(b.radius_multiplier == 0.8);
  CHECK(b.normal_stiffness_area == 1.0e9);
  CHECK(b.shear_stiffness_area == 5.0e8);
  CHECK(b.tensile_strength == 1.0e6);
  CHECK(b.cohesion == 2.0e6);
  CHECK(b.friction_angle == demcal::scene::radians_from_degrees(30.0));
  CHECK(b.thickness == 0.5);  // simulation.thickness
  CHECK(d.resolved["bonds"]["thickness"] == 0.5);

  auto error = [&](const std::string& text) {
    try {
      demcal::scene::parse_scene(text, file);
    } catch (const ConfigError& e) {
      return e;
    }
    FAIL("the scene was accepted");
    throw;
  };
  CHECK(demcal::scene::parse_scene(replaced(scene, "thickness = 0.5\n", ""), file).bonds->parameters.thickness ==
        1.0);  // no slice thickness: 1 m
  CHECK(demcal::scene::parse_scene(replaced(scene, "friction_angle_deg = 30.0\n",
                                            "friction_angle_deg = 30.0\nthickness = 2.0\n"),
                                   file)
            .bonds->parameters.thickness == 2.0);
  {
    const ConfigError e = error(replaced(scene, "rolling_friction = 0.2\n", ""));
    CHECK(e.key() == "material[0].rolling_stiffness_factor");
    CHECK(e.line() == 15);
  }
  {
    const ConfigError e = error(replaced(scene, "dashpot_coefficient = 3.0\n",
                                         "dashpot_coefficient = 3.0\nrestitution = 0.5\n"));
    CHECK(e.key() == "material[1].restitution");
    CHECK(e.line() == 26);
  }
  {
    const ConfigError e = error(replaced(scene, "stiffness_ratio = 2.0\n",
                                         "stiffness_ratio = 2.0\nnormal_stiffness = 1.0e6\n"));
    CHECK(e.key() == "material[0].effective_modulus");
    CHECK(e.line() == 10);
  }
  {
    const ConfigError e = error(replaced(scene, "stiffness_ratio = 2.0\n", "stiffness_ratio = -2.0\n"));
    CHECK(e.key() == "material[0].stiffness_ratio");
    CHECK(e.line() == 11);
  }
  {
    const ConfigError e = error(replaced(scene, "cohesion = 2.0e6\n", "cohesion = 2.0e6\nyoungs_modulus = 1.0e9\n"));
    CHECK(e.key() == "bonds.youngs_modulus");
    CHECK(e.line() == 48);
  }
  {
    const ConfigError e = error(replaced(scene, "rotation = false\n", "rotation = false\nrolling_friction = 0.1\n"));
    CHECK(e.key() == "material[1].rotation");
    CHECK(e.line() == 26);
  }
}

TEST_CASE("an unbonded material: [bonds] model = \"none\" takes no other key", "[material]") {
  const std::string text = replaced(kBase, kContactBondLines, "model = \"none\"\n");
  const DemMaterial m = parse_material(text, kFile);
  CHECK_FALSE(m.bonded);
  CHECK(parse_material(written(m), kFile) == m);
  CHECK(written(m).find("model = \"none\"") != std::string::npos);
  CHECK_FALSE(m == parse_material(kBase, kFile));
  // Any bond key beside it (line 11), the gap tolerance included.
  check_error(replaced(kBase, kContactBondLines, "model = \"none\"\ntensile_strength = 1.0\n"),
              "bonds.tensile_strength", 11);
  check_error(replaced(kBase, kContactBondLines, "model = \"none\"\ngap_tolerance = 1.0\n"),
              "bonds.gap_tolerance", 11);
}

TEST_CASE("the [laboratory] defaults read, round-trip and are checked", "[material]") {
  const std::string lab =
      "[laboratory]\nspecimen_width = 0.01\nspecimen_height = 0.02\ncompaction_stress = 50.0\n"
      "time_step_safety = 0.4\nstrain_rate = 0.05\naveraging_steps = 500\nseating_stress = 2.0\n";
  const DemMaterial m = parse_material(kBase + lab, kFile);
  REQUIRE(m.laboratory.specimen_width);
  CHECK(*m.laboratory.specimen_width == 0.01);
  CHECK(*m.laboratory.specimen_height == 0.02);
  CHECK(*m.laboratory.compaction_stress == 50.0);
  CHECK(*m.laboratory.time_step_safety == 0.4);
  CHECK_FALSE(m.laboratory.time_step);
  CHECK(*m.laboratory.strain_rate == 0.05);
  CHECK(*m.laboratory.averaging_steps == 500);
  CHECK(*m.laboratory.seating_stress == 2.0);
  CHECK(parse_material(written(m), kFile) == m);
  // Without the table nothing is set and nothing is written.
  CHECK(parse_material(kBase, kFile).laboratory.empty());
  CHECK(written(parse_material(kBase, kFile)).find("[laboratory]") == std::string::npos);
  // Lines: the table starts on line 20.
  check_error(kBase + "[laboratory]\nspecimen_width = -1.0\n", "laboratory.specimen_width", 21);
  check_error(kBase + "[laboratory]\ntime_step = 1e-5\ntime_step_safety = 0.4\n",
              "laboratory.time_step_safety", 22);
  check_error(kBase + "[laboratory]\ntime_step_safety = 2.0\n", "laboratory.time_step_safety", 21);
  check_error(kBase + "[laboratory]\naveraging_steps = 0\n", "laboratory.averaging_steps", 21);
  check_error(kBase + "[laboratory]\nseating_stress = 0.0\n", "laboratory.seating_stress", 21);
  check_error(kBase + "[laboratory]\nspecimen_widht = 0.01\n", "laboratory.specimen_widht", 21);
}

TEST_CASE("data/materials/li2021_sand.toml is the companion paper's sand", "[material]") {
  const DemMaterial m = read_material_file(DEMCAL_SOURCE_DIR "/data/materials/li2021_sand.toml");
  CHECK(m.contact == ContactLaw::kLinear);
  CHECK(m.normal_stiffness == 1.5e4);
  CHECK(m.mass_model == MassModel::kAreal);
  CHECK_FALSE(m.rotation);
  CHECK_FALSE(m.bonded);
  CHECK(m.friction == 0.3);
  REQUIRE(m.sizes.size() == 4);
  CHECK(2.0 * m.min_radius() == Approx(0.2e-3));
  CHECK(2.0 * m.max_radius() == Approx(0.6e-3));
  CHECK(*m.laboratory.specimen_width == 0.01);
}
