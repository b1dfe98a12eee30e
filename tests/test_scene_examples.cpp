// The example scenes of data/scenes load, build and (quickly) run; the default demo reads the
// paper's published model from ../shared.
#include "experiments/scene/scene_runner.h"
#include "experiments/scene/scene_world.h"
#include "shared_data.h"
#include "test_scene_support.h"

using demcal::scene::build_world;
using demcal::scene::load_scene;
using demcal::scene::RunOptions;
using demcal::scene::run_scene;

namespace {

const std::filesystem::path kScenes = std::filesystem::path(DEMCAL_SOURCE_DIR) / "data" / "scenes";

}  // namespace

TEST_CASE("li2022_settle.toml reads the published model and builds its box", "[scene]") {
  demcal::testing::li2022_dir();  // fails clearly when ../shared is missing
  const auto d = load_scene(kScenes / "li2022_settle.toml");
  // 18,606 rock particles, a bottom row of 751 (r = 40 m) and two side rows of 94 (r = 80 m, from y = 1120 m).
  REQUIRE(d.setup.particles.size() == 18606 + 751 + 2 * 94);
  CHECK(d.setup.particles[0].position.x == 2.773743886126e+04);  // offset kept
  CHECK(d.setup.particles[0].radius == 80.0);
  CHECK(d.setup.particles[18606].position.y == 1000.0);
  CHECK(d.setup.particles[18606].radius == 40.0);
  REQUIRE(d.setup.groups.size() == 4);
  CHECK(d.setup.groups[0].name == "rock");
  CHECK(d.setup.groups[0].fix == 0);
  for (int g = 1; g < 4; ++g)
    CHECK(d.setup.groups[g].fix == (demcal::kFixX | demcal::kFixY | demcal::kFixSpin));
  CHECK(d.setup.options.mass_model == demcal::MassModel::kSphere);
  CHECK(d.time_step.dt == 0.05);
  CHECK(d.stop.steps == 500);
  const auto p = build_world(d);
  CHECK(p.dt == 0.05);
  CHECK(p.dt < d.time_step.max_dt_ratio * p.dt_critical);
}

TEST_CASE("li2022_settle.toml runs the default demo", "[scene][slow]") {
  demcal::testing::li2022_dir();
  const auto dir = demcal::testing::scene_tmp_dir("example_li2022");
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir;
  const auto s = run_scene(load_scene(kScenes / "li2022_settle.toml"), o);
  REQUIRE(s.ok());
  CHECK(s.steps == 500);
  CHECK(s.active_particles == 19545);
  CHECK(s.max_overlap_m < 40.0);  // a settled pack: overlaps of tens of metres, no blow-up
  CHECK(std::filesystem::exists(dir / "particles_0000000500.vtk"));
}

TEST_CASE("two_discs.toml: the discs collide and rebound with less energy", "[scene]") {
  const auto dir = demcal::testing::scene_tmp_dir("example_two_discs");
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir;
  const auto d = load_scene(kScenes / "two_discs.toml");
  const auto s = run_scene(d, o);
  REQUIRE(s.ok());
  CHECK(s.contacts == 0);  // apart again
  const auto lines = demcal::testing::read_lines(dir / "timeseries.csv");
  auto kinetic = [](const std::string& row) {
    const auto a = row.find(',', row.find(',') + 1) + 1;
    return std::stod(row.substr(a, row.find(',', a) - a));
  };
  const double before = kinetic(lines[1]), after = kinetic(lines.back());
  CHECK(after < 0.5 * before);
  CHECK(after > 0.1 * before);
  const auto final_state = demcal::testing::read_lines(dir / "particles_0000002000.csv");
  CHECK(final_state.at(1).find(",-0.0") != std::string::npos);  // the left disc moves left
}

TEST_CASE("every example scene passes `demcal check`", "[scene]") {
  for (const auto& e : std::filesystem::directory_iterator(kScenes)) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().string());
    CHECK(demcal::testing::run_demcal("check '" + e.path().string() + "' > /dev/null") == 0);
  }
}
