// Strict scene parsing: every kind of input error is a ConfigError that names the file, the key
// and (where toml++ gives one) the line, and is found before any step.
#include <cmath>
#include <limits>

#include "experiments/scene/scene_world.h"
#include "test_scene_support.h"

using demcal::scene::ConfigError;
using demcal::scene::parse_scene;
using demcal::testing::config_error_of;
using demcal::testing::minimal_scene;
using demcal::testing::replaced;

namespace {

const std::filesystem::path kScene = "/nowhere/scene.toml";

ConfigError error_of_scene(const std::string& text) {
  return config_error_of([&] { parse_scene(text, kScene); });
}

void check_names(const ConfigError& e, const std::string& key, int line) {
  INFO(e.what());
  CHECK(e.file() == kScene.string());
  CHECK(e.key() == key);
  CHECK(std::string(e.what()).find(kScene.string()) != std::string::npos);
  CHECK(std::string(e.what()).find(key) != std::string::npos);
  if (line > 0) {
    CHECK(e.line() == line);
    CHECK(std::string(e.what()).find(kScene.string() + ":" + std::to_string(line)) !=
          std::string::npos);
  }
}

bool mentions(const ConfigError& e, const std::string& text) {
  return std::string(e.what()).find(text) != std::string::npos;
}

}  // namespace

TEST_CASE("the minimal scene is valid and gives defaults", "[scene]") {
  const auto d = parse_scene(minimal_scene(), kScene);
  CHECK(d.setup.particles.size() == 2);
  CHECK(d.setup.groups.size() == 1);
  CHECK(d.setup.groups[0].name == "rock");  // the default group is the material's name
  CHECK(d.time_step.dt == 1e-5);
  CHECK(d.time_step.max_dt_ratio == 2.0);
  CHECK(d.stop.steps == 10);
  CHECK(d.output.every == 100);
  CHECK(d.output.snapshot_every == 100);
  CHECK(d.output.dir == std::filesystem::path("/nowhere/out/scene"));
  CHECK(d.resolved["simulation"]["max_dt_ratio"] == 2.0);
  CHECK(d.resolved["simulation"]["gravity"] == nlohmann::json::array({0.0, 0.0}));
  CHECK(d.resolved["material"][0]["restitution"] == 1.0);
  CHECK(d.units["simulation.dt"] == "s");
  CHECK(d.units["material.density"] == "kg/m^3");
}

TEST_CASE("an unknown key is an error with file, key and line", "[scene]") {
  SECTION("at the top level") {
    const auto e = error_of_scene(minimal_scene() + "\n[simulaton]\nsteps = 3\n");
    check_names(e, "simulaton", 26);
  }
  SECTION("inside a table") {
    const auto e = error_of_scene(replaced(minimal_scene(), "steps = 10\n", "steps = 10\nstpes = 3\n"));
    check_names(e, "simulation.stpes", 5);
  }
  SECTION("inside an array of tables") {
    const auto e = error_of_scene(replaced(minimal_scene(), "x = 0.03\n", "x = 0.03\ncolor = 3\n"));
    check_names(e, "particle[1].color", 22);
    CHECK(mentions(e, "did you mean 'colour'"));
  }
  SECTION("a misspelt required key names the misspelling") {
    const auto e = error_of_scene(replaced(minimal_scene(), "density = 2500.0", "densty = 2500.0"));
    check_names(e, "material[0].density", 6);
    CHECK(mentions(e, "densty"));
  }
  SECTION("a key that the other settings leave unused") {
    // shear_modulus belongs to hertz_mindlin, not to a linear material.
    const auto e = error_of_scene(
        replaced(minimal_scene(), "friction = 0.5\n", "friction = 0.5\nshear_modulus = 1e9\n"));
    check_names(e, "material[0].shear_modulus", 13);
  }
}

TEST_CASE("missing required keys are errors", "[scene]") {
  check_names(error_of_scene(replaced(minimal_scene(), "friction = 0.5\n", "")), "material[0].friction", 6);
  check_names(error_of_scene(replaced(minimal_scene(), "mass_model = \"sphere\"\n", "")),
              "simulation.mass_model", 1);
  check_names(error_of_scene(replaced(minimal_scene(), "r = 0.01\n", "")), "particle[0].r", 14);
  const auto no_stop = error_of_scene(replaced(minimal_scene(), "steps = 10\n", ""));
  check_names(no_stop, "simulation.steps", 1);
  CHECK(mentions(no_stop, "stop condition"));
}

TEST_CASE("wrong types are errors", "[scene]") {
  const auto e = error_of_scene(replaced(minimal_scene(), "steps = 10", "steps = \"10\""));
  check_names(e, "simulation.steps", 4);
  CHECK(mentions(e, "integer"));
  const auto f = error_of_scene(replaced(minimal_scene(), "steps = 10", "steps = 10.5"));
  check_names(f, "simulation.steps", 4);
  const auto g = error_of_scene(replaced(minimal_scene(), "x = 0.0", "x = [0.0]"));
  check_names(g, "particle[0].x", 15);
  const auto h = error_of_scene(replaced(minimal_scene(), "[simulation]\n", "[simulation]\ngravity = [0.0]\n"));
  check_names(h, "simulation.gravity", 2);
  const auto i = error_of_scene(replaced(minimal_scene(), "[[material]]", "[material]"));
  check_names(i, "material", 6);
  CHECK(mentions(i, "[[material]]"));
}

TEST_CASE("zero, negative, NaN and infinite values are errors", "[scene]") {
  check_names(error_of_scene(replaced(minimal_scene(), "r = 0.01", "r = -0.01")), "particle[0].r", 17);
  check_names(error_of_scene(replaced(minimal_scene(), "r = 0.01", "r = 0.0")), "particle[0].r", 17);
  const auto nan = error_of_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt = nan"));
  check_names(nan, "simulation.dt", 3);
  CHECK(mentions(nan, "finite"));
  const auto inf = error_of_scene(
      replaced(minimal_scene(), "[simulation]\n", "[simulation]\ngravity = [0.0, -inf]\n"));
  check_names(inf, "simulation.gravity", 2);
  check_names(error_of_scene(replaced(minimal_scene(), "density = 2500.0", "density = -1.0")),
              "material[0]", 6);
  check_names(error_of_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt = 0.0")), "simulation.dt", 3);
}

TEST_CASE("dt and dt_safety: exactly one", "[scene]") {
  const auto both = error_of_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt = 1.0e-5\ndt_safety = 0.2"));
  check_names(both, "simulation.dt_safety", 4);
  CHECK(mentions(both, "not both"));
  const auto none = error_of_scene(replaced(minimal_scene(), "dt = 1.0e-5\n", ""));
  check_names(none, "simulation.dt", 1);
  const auto safety = parse_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt_safety = 0.2"), kScene);
  CHECK(safety.time_step.dt_safety == 0.2);
  CHECK(safety.time_step.dt == 0.0);
}

TEST_CASE("the disc mass model needs a thickness", "[scene]") {
  const auto e = error_of_scene(replaced(minimal_scene(), "\"sphere\"", "\"disc\""));
  check_names(e, "simulation.thickness", 1);
  const auto d = parse_scene(replaced(minimal_scene(), "\"sphere\"", "\"disc\"\nthickness = 0.1"), kScene);
  CHECK(d.setup.options.mass_model == demcal::MassModel::kDisc);
  CHECK(d.setup.options.thickness == 0.1);
}

TEST_CASE("unknown material and group names are errors", "[scene]") {
  const auto m = error_of_scene(replaced(minimal_scene(), "material = \"rock\"", "material = \"granite\""));
  check_names(m, "particle[0].material", 18);
  CHECK(mentions(m, "granite"));
  const auto b = error_of_scene(minimal_scene() +
                                "[bonds]\ngroups = [\"sand\"]\nyoungs_modulus = 1e8\nshear_modulus = 1e8\n"
                                "tensile_strength = 1e6\nshear_strength = 1e6\n");
  check_names(b, "bonds.groups", 26);
  CHECK(mentions(b, "sand"));
  const auto s = error_of_scene(minimal_scene() + "[stop]\ngroup = \"piston\"\ndisplacement = 1.0\n");
  check_names(s, "stop.group", 26);
  const auto w = error_of_scene(minimal_scene() +
                                "[[wall]]\np1 = [0.0, -1.0]\np2 = [1.0, -1.0]\nmaterial = \"steel\"\n");
  check_names(w, "wall[0].material", 28);
}

TEST_CASE("input errors that need the World are found before any step", "[scene]") {
  SECTION("a bond rule that matches nothing") {
    // The two particles are 1 cm apart: no pair within gap_tolerance.
    const auto d = parse_scene(minimal_scene() +
                                   "[bonds]\ngroups = [\"rock\"]\nyoungs_modulus = 1e8\n"
                                   "shear_modulus = 1e8\ntensile_strength = 1e6\nshear_strength = 1e6\n",
                               kScene);
    const auto e = config_error_of([&] { demcal::scene::build_world(d); });
    check_names(e, "bonds", 25);
    CHECK(mentions(e, "matches no pair"));
  }
  SECTION("dt above max_dt_ratio x the critical estimate, with both numbers") {
    const auto d = parse_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt = 1.0"), kScene);
    const auto e = config_error_of([&] { demcal::scene::build_world(d); });
    check_names(e, "simulation.dt", 3);
    CHECK(mentions(e, "dt = 1 s"));
    CHECK(mentions(e, "max_dt_ratio"));
    CHECK(mentions(e, "2 x "));  // max_dt_ratio x critical estimate
    // Raising max_dt_ratio accepts it.
    const auto ok = parse_scene(replaced(minimal_scene(), "dt = 1.0e-5", "dt = 1.0\nmax_dt_ratio = 1e9"), kScene);
    CHECK(demcal::scene::build_world(ok).dt == 1.0);
  }
}

TEST_CASE("invalid TOML reports the line of the syntax error", "[scene]") {
  const auto e = error_of_scene(replaced(minimal_scene(), "steps = 10", "steps = [10,"));
  CHECK(e.file() == kScene.string());
  CHECK(e.line() >= 4);
  CHECK(mentions(e, "invalid TOML"));
}

TEST_CASE("load_scene names a missing scene file", "[scene]") {
  const auto e = config_error_of([] { demcal::scene::load_scene("/nowhere/missing.toml"); });
  CHECK(e.file() == "/nowhere/missing.toml");
  CHECK(mentions(e, "cannot open"));
}
