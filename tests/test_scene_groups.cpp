// Groups and particle ids: file order of the particle entries, particle_row counts, groups
// created by name, selectors (ids, region, colours) and their errors.
#include "test_scene_support.h"

using demcal::scene::parse_scene;
using demcal::testing::config_error_of;
using demcal::testing::replaced;

namespace {

const std::filesystem::path kScene = "/nowhere/groups.toml";

const char* kHeader = R"([simulation]
mass_model = "sphere"
dt = 1.0e-5
steps = 1
[[material]]
name = "rock"
contact = "linear"
normal_stiffness = 1.0e6
shear_stiffness = 5.0e5
density = 2500.0
friction = 0.5
)";

std::string row(const std::string& p1, const std::string& p2, double r, const std::string& extra = "") {
  return "[[particle_row]]\np1 = " + p1 + "\np2 = " + p2 + "\nr = " + std::to_string(r) +
         "\nmaterial = \"rock\"\n" + extra;
}

std::string particle(double x, double y, const std::string& extra = "") {
  return "[[particle]]\nx = " + std::to_string(x) + "\ny = " + std::to_string(y) +
         "\nr = 0.01\nmaterial = \"rock\"\n" + extra;
}

}  // namespace

TEST_CASE("particle_row counts: floor(|p2 - p1| / 2r) + 1 centres spaced 2r", "[scene]") {
  auto count = [](const std::string& p1, const std::string& p2, double r) {
    return parse_scene(std::string(kHeader) + row(p1, p2, r), kScene).setup.particles.size();
  };
  CHECK(count("[0.0, 0.0]", "[1.0, 0.0]", 0.1) == 6);
  CHECK(count("[0.0, 0.0]", "[0.99, 0.0]", 0.1) == 5);
  CHECK(count("[0.0, 0.0]", "[0.0, 0.0]", 0.1) == 1);
  CHECK(count("[0.0, 0.0]", "[3.0, 4.0]", 0.5) == 6);
  CHECK(count("[1000.0, 1000.0]", "[61000.0, 1000.0]", 40.0) == 751);
  CHECK(count("[1000.0, 1160.0]", "[1000.0, 16000.0]", 80.0) == 93);
  const auto d = parse_scene(std::string(kHeader) + row("[0.0, 0.0]", "[3.0, 4.0]", 0.5), kScene);
  CHECK(d.setup.particles[5].position.x == Approx(3.0));
  CHECK(d.setup.particles[5].position.y == Approx(4.0));
  CHECK(d.setup.particles[1].position.x == Approx(0.6));
  const auto e = config_error_of([] {
    parse_scene(std::string(kHeader) + row("[0.0, 0.0]", "[1.0, 0.0]", -0.1), kScene);
  });
  CHECK(e.key() == "particle_row[0].r");
}

TEST_CASE("particle ids follow the order of the entries in the file", "[scene]") {
  const std::string text = std::string(kHeader) + particle(0.0, 0.0) +
                           row("[1.0, 0.0]", "[1.04, 0.0]", 0.01) + particle(2.0, 0.0) +
                           "[[particle]]\nx = 3.0\ny = 0.0\nr = 0.01\nmaterial = \"rock\"\n";
  const auto d = parse_scene(text, kScene);
  REQUIRE(d.setup.particles.size() == 6);
  const double expected_x[] = {0.0, 1.0, 1.02, 1.04, 2.0, 3.0};
  for (int i = 0; i < 6; ++i) CHECK(d.setup.particles[i].position.x == Approx(expected_x[i]));
  REQUIRE(d.sources.size() == 4);
  CHECK(d.sources[1].key == "particle_row[0]");
  CHECK(d.sources[1].first_id == 1);
  CHECK(d.sources[1].count == 3);
  CHECK(d.sources[2].key == "particle[1]");
}

TEST_CASE("groups: named by particles, declared, and moved by selectors", "[scene]") {
  const std::string particles = particle(0.0, 0.0, "colour = 1\n") +
                                particle(1.0, 0.0, "colour = 2\ngroup = \"sand\"\n") +
                                particle(2.0, 0.0, "colour = 2\n") + particle(3.0, 5.0, "colour = 3\n");
  auto groups_of = [&](const std::string& groups) {
    const auto d = parse_scene(std::string(kHeader) + particles + groups, kScene);
    std::vector<std::string> names;
    for (const auto& p : d.setup.particles) names.push_back(d.setup.groups[p.group].name);
    return names;
  };
  using V = std::vector<std::string>;
  CHECK(groups_of("") == V{"rock", "sand", "rock", "rock"});
  CHECK(groups_of("[[group]]\nname = \"lid\"\nids = [0, 3]\n") == V{"lid", "sand", "rock", "lid"});
  CHECK(groups_of("[[group]]\nname = \"top\"\nregion = { lo = [-1.0, 1.0], hi = [10.0, 10.0] }\n") ==
        V{"rock", "sand", "rock", "top"});
  CHECK(groups_of("[[group]]\nname = \"marker\"\ncolours = [2]\n") == V{"rock", "marker", "marker", "rock"});
  // Several selectors: a particle must match all; later groups override earlier ones.
  CHECK(groups_of("[[group]]\nname = \"a\"\ncolours = [2]\nregion = { lo = [1.5, -1.0], hi = [9.0, 1.0] }\n") ==
        V{"rock", "sand", "a", "rock"});
  CHECK(groups_of("[[group]]\nname = \"a\"\ncolours = [1, 2]\n[[group]]\nname = \"b\"\nids = [1]\n") ==
        V{"a", "b", "a", "rock"});

  const auto d = parse_scene(std::string(kHeader) + particles +
                                 "[[group]]\nname = \"lid\"\nids = [3]\nfix = [\"x\", \"y\", \"spin\"]\n"
                                 "velocity = [0.0, -1.0]\nspin = 2.0\ndamping = \"viscous\"\n"
                                 "damping_coefficient = 0.01\n",
                             kScene);
  const auto& lid = d.setup.groups[0];
  CHECK(lid.name == "lid");  // declared groups come first
  CHECK(lid.fix == (demcal::kFixX | demcal::kFixY | demcal::kFixSpin));
  CHECK(lid.velocity.y == -1.0);
  CHECK(lid.spin == 2.0);
  CHECK(lid.damping_override);
  CHECK(lid.damping == demcal::DampingType::kViscous);

  SECTION("selector errors") {
    const auto nothing = config_error_of([&] {
      parse_scene(std::string(kHeader) + particles + "[[group]]\nname = \"x\"\ncolours = [9]\n", kScene);
    });
    CHECK(nothing.key() == "group[0]");
    CHECK(std::string(nothing.what()).find("select no particle") != std::string::npos);
    const auto bad_id = config_error_of([&] {
      parse_scene(std::string(kHeader) + particles + "[[group]]\nname = \"x\"\nids = [4]\n", kScene);
    });
    CHECK(bad_id.key() == "group[0].ids");
    const auto empty = config_error_of([&] {
      parse_scene(std::string(kHeader) + particles + "[[group]]\nname = \"ghost\"\n", kScene);
    });
    CHECK(empty.key() == "group[0]");
    CHECK(std::string(empty.what()).find("no particle") != std::string::npos);
    const auto fix = config_error_of([&] {
      parse_scene(std::string(kHeader) + particles + "[[group]]\nname = \"rock\"\nfix = [\"z\"]\n", kScene);
    });
    CHECK(fix.key() == "group[0].fix");
    const auto twice = config_error_of([&] {
      parse_scene(std::string(kHeader) + particles +
                      "[[group]]\nname = \"rock\"\n[[group]]\nname = \"rock\"\n",
                  kScene);
    });
    CHECK(twice.key() == "group[1].name");
    const auto comma = config_error_of([&] {
      parse_scene(std::string(kHeader) + particle(0.0, 0.0, "group = \"a,b\"\n"), kScene);
    });
    CHECK(comma.key() == "particle[0].group");
  }
}

TEST_CASE("walls get default names and may not share a group's name", "[scene]") {
  const std::string walls = "[[wall]]\np1 = [0.0, -1.0]\np2 = [1.0, -1.0]\nmaterial = \"rock\"\n"
                            "[[wall]]\nname = \"lid\"\np1 = [0.0, 1.0]\np2 = [1.0, 1.0]\n"
                            "material = \"rock\"\nvelocity = [0.0, -0.5]\n";
  const auto d = parse_scene(std::string(kHeader) + particle(0.0, 0.0) + walls, kScene);
  REQUIRE(d.setup.walls.size() == 2);
  CHECK(d.setup.walls[0].name == "wall0");
  CHECK(d.setup.walls[1].name == "lid");
  CHECK(d.setup.walls[1].velocity.y == -0.5);
  const auto clash = config_error_of([&] {
    parse_scene(std::string(kHeader) + particle(0.0, 0.0) + replaced(walls, "\"lid\"", "\"rock\""), kScene);
  });
  CHECK(clash.key() == "wall[1].name");
}
