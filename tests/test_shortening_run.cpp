// The shortening experiment: sandbox files (strict), random fill, marker layers, bonding of the
// paper's initial model, a short run from it (outputs, resume, the paper's format read back by
// the analysis) and the reduced generated sandbox. Runs that step the full model are [slow].
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "experiments/scene/config_error.h"
#include "experiments/analysis/analysis_report.h"
#include "experiments/shortening/random_fill.h"
#include "experiments/shortening/sandbox_builder.h"
#include "experiments/shortening/sandbox_config.h"
#include "experiments/shortening/shortening_run.h"
#include "solver/cancellation.h"
#include "experiments/analysis/snapshot_series.h"
#include "shared_data.h"
#include "test_scene_support.h"

using namespace demcal;
using namespace demcal::shortening;
using namespace demcal::analysis;
using demcal::testing::config_error_of;
using demcal::testing::li2022_dir;
using demcal::testing::read_lines;
using demcal::testing::read_text;
using demcal::testing::run_demcal;
using demcal::testing::scene_tmp_dir;
using demcal::testing::write_text;

namespace {

const std::filesystem::path kSource = DEMCAL_SOURCE_DIR;

std::string paper_config_text() { return read_text(kSource / "data/shortening/li2022.toml"); }

// A copy of the paper's sandbox file in `dir` (its material path made absolute), edited.
std::filesystem::path config_copy(const std::filesystem::path& dir, std::string text) {
  text = demcal::testing::replaced(text, "material = \"../materials/li2022.toml\"",
                                   "material = \"" + (kSource / "data/materials/li2022.toml").string() + "\"");
  const auto file = dir / "sandbox.toml";
  write_text(file, text);
  return file;
}

}  // namespace

TEST_CASE("the paper's sandbox file reads with the paper's values", "[shortening]") {
  const SandboxConfig c = read_sandbox_config(kSource / "data/shortening/li2022.toml");
  CHECK(c.box.width == 60000.0);
  CHECK(c.box.height == 15000.0);
  CHECK(c.walls.kind == WallKind::kParticles);
  CHECK(c.walls.bottom_radius == 40.0);
  CHECK(c.walls.side_radius == 80.0);
  CHECK(c.walls.friction == 0.3);
  CHECK(c.material.friction == 0.3);
  CHECK(c.generation.max_failed_tries == 2000);
  REQUIRE(c.settling.stages.size() == 3);
  CHECK(*c.settling.stages[2].delete_above == 5000.0);
  REQUIRE(c.layers.layers.size() == 5);
  CHECK(c.layers.layers[4].colour == 5);
  CHECK(std::isinf(c.layers.layers[4].top));
  CHECK(c.shortening_steps() == 200000);
  CHECK(c.steps_per_output() == 10000);
  CHECK(c.shortening.from_offset.x == 1000.0);
}

TEST_CASE("sandbox files are strict: the error names the file, the key and the line", "[shortening]") {
  const auto dir = scene_tmp_dir("sandbox_strict");
  SECTION("a misspelt key") {
    const auto f = config_copy(dir, demcal::testing::replaced(paper_config_text(), "wall_speed = 2.0", "wall_sped = 2.0"));
    const scene::ConfigError e = config_error_of([&] { read_sandbox_config(f); });
    CHECK(e.key() == "shortening.wall_sped");
    CHECK(e.line() > 0);
    CHECK(std::string(e.what()).find("wall_speed") != std::string::npos);  // the suggestion
  }
  SECTION("a total shortening that is not a whole number of steps") {
    const auto f = config_copy(dir, demcal::testing::replaced(paper_config_text(), "total = 20000.0", "total = 20000.05"));
    const scene::ConfigError e = config_error_of([&] { read_sandbox_config(f); });
    CHECK(e.key() == "shortening.total");
    CHECK(e.line() > 0);
    CHECK(std::string(e.what()).find("whole number") != std::string::npos);
  }
  SECTION("a layer whose top is below its bottom") {
    const auto f = config_copy(dir, demcal::testing::replaced(paper_config_text(), "top = 1000.0", "top = 600.0"));
    const scene::ConfigError e = config_error_of([&] { read_sandbox_config(f); });
    CHECK(e.key() == "layers.layer[0].top");
  }
  SECTION("a missing material file") {
    const auto f = dir / "s.toml";
    write_text(f, demcal::testing::replaced(paper_config_text(), "../materials/li2022.toml", "nope.toml"));
    const scene::ConfigError e = config_error_of([&] { read_sandbox_config(f); });
    CHECK(std::string(e.what()).find("nope.toml") != std::string::npos);
  }
}

TEST_CASE("walls: base, backstop and far wall frictions of their own; unset, one wall material", "[shortening]") {
  const auto dir = scene_tmp_dir("sandbox_wall_friction");
  const auto f = config_copy(dir, demcal::testing::replaced(paper_config_text(), "friction = 0.3        #",
                                                           "base_friction = 0.1\nbackstop_friction = 0.5\nfriction = 0.3        #"));
  const SandboxConfig c = read_sandbox_config(f);
  CHECK(c.walls.base() == 0.1);
  CHECK(c.walls.backstop() == 0.5);
  CHECK(c.walls.far_wall() == 0.3);  // not given: walls.friction
  const SandboxConfig paper = read_sandbox_config(kSource / "data/shortening/li2022.toml");
  CHECK(paper.walls.base() == 0.3);
  CHECK(paper.walls.backstop() == 0.3);
  CHECK_FALSE(paper.walls.base_friction);
  // A small rock layer; the World's materials: rock, wall (the base), backstop.
  std::vector<scene::ParticleRecord> rock(1);
  rock[0].position = {30000.0, 200.0};
  rock[0].radius = 60.0;
  SandboxWorldOptions wo;
  wo.wall_friction = c.walls.base();
  wo.backstop_friction = c.walls.backstop();
  wo.far_wall_friction = c.walls.far_wall();
  const WorldSetup s = sandbox_world_setup(c, rock, wo);
  REQUIRE(s.materials.size() == 4);
  CHECK(s.materials[1].friction == 0.1);
  CHECK(s.materials[2].name == "backstop");
  CHECK(s.materials[2].friction == 0.5);
  CHECK(s.materials[3].name == "far_wall");
  CHECK(s.materials[3].friction == 0.3);
  for (const ParticleInit& p : s.particles) {
    if (p.group == kBottomGroup) CHECK(p.material == 1);
    if (p.group == kLeftGroup) CHECK(p.material == 2);
    if (p.group == kRightGroup) CHECK(p.material == 3);
  }
  // Unset (or equal to the base's): one wall material, as before these keys.
  SandboxWorldOptions same;
  same.wall_friction = 0.3;
  same.backstop_friction = 0.3;
  const WorldSetup p = sandbox_world_setup(paper, rock, same);
  CHECK(p.materials.size() == 2);
  for (const ParticleInit& x : p.particles)
    if (x.group != kRockGroup) CHECK(x.material == 1);
  // Strict: a negative friction names its key.
  const auto bad = config_copy(dir, demcal::testing::replaced(paper_config_text(), "friction = 0.3        #",
                                                             "far_wall_friction = -0.1\nfriction = 0.3        #"));
  const scene::ConfigError e = config_error_of([&] { read_sandbox_config(bad); });
  CHECK(e.key() == "walls.far_wall_friction");
  CHECK(e.line() > 0);
}

TEST_CASE("random fill: no overlaps, inside the region, sizes 1:1, reproducible, ends on failures", "[shortening]") {
  const std::vector<biaxial::ParticleSize> sizes = {{60.0, 0.5}, {80.0, 0.5}};
  const FillRegion region{{80.0, 40.0}, {5920.0, 3000.0}};
  const FillResult a = random_fill(region, sizes, 500, 100000, 7);
  REQUIRE(a.ok());
  REQUIRE(a.discs.size() > 100);
  CHECK_FALSE(a.hit_max_particles);
  int n60 = 0;
  for (std::size_t i = 0; i < a.discs.size(); ++i) {
    const FilledDisc& d = a.discs[i];
    n60 += d.radius == 60.0;
    CHECK(d.position.x - d.radius >= region.lo.x);
    CHECK(d.position.x + d.radius <= region.hi.x);
    CHECK(d.position.y - d.radius >= region.lo.y);
    CHECK(d.position.y + d.radius <= region.hi.y);
    for (std::size_t j = 0; j < i; ++j)
      REQUIRE(norm(d.position - a.discs[j].position) >= d.radius + a.discs[j].radius);
  }
  // Random sequential adsorption of the 1:1 mix jams near 0.4-0.55 of the area.
  double area = 0.0;
  for (const auto& d : a.discs) area += M_PI * d.radius * d.radius;
  const double phi = area / ((region.hi.x - region.lo.x) * (region.hi.y - region.lo.y));
  CHECK(phi > 0.35);
  CHECK(phi < 0.56);
  // The number fractions hold exactly: 1:1 within one disc.
  const double n = static_cast<double>(a.discs.size());
  CHECK(std::abs(n60 - 0.5 * n) <= 1.0);
  const FillResult b = random_fill(region, sizes, 500, 100000, 7);
  REQUIRE(b.discs.size() == a.discs.size());
  CHECK(b.discs.back().position.x == a.discs.back().position.x);
  CHECK(random_fill(region, sizes, 500, 10, 7).hit_max_particles);
  CHECK_FALSE(random_fill({{0, 0}, {100, 100}}, sizes, 10, 10, 1).ok());
}

TEST_CASE("walls.bottom_count, side_count: the paper's 749 and 92, spread evenly; strict checks", "[shortening]") {
  const auto dir = scene_tmp_dir("sandbox_wall_counts");
  const std::string radius = "side_radius = 80.0    #";
  const auto f = config_copy(dir, demcal::testing::replaced(paper_config_text(), radius,
                                                           "bottom_count = 749\nside_count = 92\n" + radius));
  const SandboxConfig c = read_sandbox_config(f);
  REQUIRE(c.walls.bottom_count == 749);
  REQUIRE(c.walls.side_count == 92);
  std::vector<scene::ParticleRecord> rock(1);
  rock[0].position = {30000.0, 200.0};
  rock[0].radius = 60.0;
  const WorldSetup s = sandbox_world_setup(c, rock, SandboxWorldOptions{});
  std::vector<Vec2> bottom, left, right;
  for (const ParticleInit& p : s.particles) {
    if (p.group == kBottomGroup) bottom.push_back(p.position);
    if (p.group == kLeftGroup) left.push_back(p.position);
    if (p.group == kRightGroup) right.push_back(p.position);
  }
  REQUIRE(bottom.size() == 749);
  REQUIRE(left.size() == 92);
  REQUIRE(right.size() == 92);
  // From corner to corner: the bottom row spans 0 .. 60 km (spacing 80.107 m, gaps of 0.107 m),
  // the side rows 120 m .. 15 km (spacing 162.64 m).
  CHECK(bottom.front() == Vec2{0.0, 0.0});
  CHECK(bottom.back().x == Approx(60000.0).epsilon(1e-12));
  CHECK(bottom[1].x - bottom[0].x == Approx(60000.0 / 748.0).epsilon(1e-12));
  CHECK(left.front() == Vec2{0.0, 120.0});
  CHECK(left.back().y == Approx(15000.0).epsilon(1e-12));
  CHECK(right.front() == Vec2{60000.0, 120.0});
  CHECK(left[1].y - left[0].y == Approx(14880.0 / 91.0).epsilon(1e-12));
  // Unset: the touching rows, unchanged.
  const SandboxConfig paper = read_sandbox_config(kSource / "data/shortening/li2022.toml");
  CHECK_FALSE(paper.walls.bottom_count);
  int n_bottom = 0;
  for (const ParticleInit& p : sandbox_world_setup(paper, rock, SandboxWorldOptions{}).particles)
    n_bottom += p.group == kBottomGroup ? 1 : 0;
  CHECK(n_bottom == 751);

  // Too many (the discs would overlap), too few (a 60 m grain would pass), not a count.
  struct Bad { const char* keys; const char* needle; };
  for (const Bad& b : {Bad{"bottom_count = 752", "overlap"}, Bad{"side_count = 40", "through"},
                       Bad{"bottom_count = 1", "[2, 1e8]"}}) {
    INFO(b.keys);
    const auto bad = config_copy(dir, demcal::testing::replaced(paper_config_text(), radius,
                                                               std::string(b.keys) + "\n" + radius));
    const scene::ConfigError e = config_error_of([&] { read_sandbox_config(bad); });
    CHECK(std::string(e.what()).find(b.needle) != std::string::npos);
    CHECK(std::string(e.what()).find(std::string(b.keys).substr(0, std::string(b.keys).find(' '))) !=
          std::string::npos);
  }
}

TEST_CASE("the paper's initial model: offset removed, layers as the paper's first snapshot, 46,900 bonds", "[shortening]") {
  const auto li = li2022_dir();
  const SandboxConfig c = read_sandbox_config(kSource / "data/shortening/li2022.toml");
  const InitialModelResult m = read_initial_model(c, li / "init5km_xyr.dat");
  REQUIRE(m.rock.size() == 18606);
  double min_y = 1e300, max_y = -1e300;
  for (const auto& p : m.rock) {
    min_y = std::min(min_y, p.position.y);
    max_y = std::max(max_y, p.position.y);
  }
  CHECK(min_y > 40.0);   // above the bottom row's centres (y = 0) ...
  CHECK(min_y < 120.0);  // ... resting on it
  CHECK(max_y < 5200.0);  // the published layer reaches 5.19 km (centres)
  CHECK(max_y > 4800.0);

  // Colours: our layers of the published model against the paper's own colours at step 1.
  std::map<int, int> ours, paper;
  for (const auto& p : m.rock) ++ours[p.colour];
  const Snapshot first = read_snapshot(li / "snapshots" / "all_0000000001.txt", SnapshotFormat::kPaperKm);
  for (const auto& p : first.particles) ++paper[p.colour];
  REQUIRE(ours.size() == paper.size());
  for (const auto& [colour, n] : paper) {
    INFO("colour " << colour);
    CHECK(std::abs(ours[colour] - n) <= std::max(3, n / 200));  // positions differ by cm
  }

  // Bonds between touching rock particles: about 46,900 (brief, section 4).
  SandboxWorldOptions wo;
  wo.threads = 1;
  World world(sandbox_world_setup(c, m.rock, wo));
  BondRule rule;
  rule.groups = {kRockGroup};
  rule.parameters = c.material.bond_parameters(stress_thickness(c, m.rock));
  const int64_t bonds = world.create_bonds(rule);
  CHECK(std::abs(bonds - 46900) < 235);  // 0.5 %
  // The walls: 751 bottom, 94 per side (rows of touching particles from the box corners).
  CHECK(world.num_particles() - 18606 == 751 + 94 + 94);
}

TEST_CASE("a --from file outside the box, empty or with coincident particles is refused with its line", "[shortening]") {
  const auto dir = scene_tmp_dir("sandbox_from_outside");
  const SandboxConfig c = read_sandbox_config(kSource / "data/shortening/li2022.toml");
  write_text(dir / "p.dat", "30000 3000 60\n1500 500 60\n");  // second: x = 500 - 1000 < 0
  const scene::ConfigError e = config_error_of([&] { read_initial_model(c, dir / "p.dat"); });
  CHECK(e.line() == 2);
  CHECK(std::string(e.what()).find("from_offset") != std::string::npos);
  write_text(dir / "twice.dat", "30000 3000 60\n31000 3000 80\n30010 3000 60\n");
  const scene::ConfigError t = config_error_of([&] { read_initial_model(c, dir / "twice.dat"); });
  CHECK(t.line() == 3);
  CHECK(std::string(t.what()).find("line 1") != std::string::npos);
  write_text(dir / "empty.dat", "\n");
  const scene::ConfigError z = config_error_of([&] { read_initial_model(c, dir / "empty.dat"); });
  CHECK(std::string(z.what()).find("empty.dat") != std::string::npos);
}

TEST_CASE("shortening from the paper's initial model: outputs, paper format, resume", "[shortening][slow]") {
  const auto li = li2022_dir();
  const auto dir = scene_tmp_dir("shortening_from_paper");
  const std::string base = "shortening '" + (kSource / "data/shortening/li2022.toml").string() +
                           "' --from '" + (li / "init5km_xyr.dat").string() + "' --quiet --no-figures";
  // 300 m in one go, with a snapshot every 100 m.
  const auto cfg = config_copy(dir, demcal::testing::replaced(paper_config_text(), "output_every = 1000.0", "output_every = 100.0"));
  const std::string cmd = "shortening '" + cfg.string() + "' --from '" + (li / "init5km_xyr.dat").string() +
                          "' --quiet --no-figures";
  REQUIRE(run_demcal(cmd + " --total-shortening 300 --threads 2 --out '" + (dir / "a").string() + "' > /dev/null") == 0);
  const auto a = dir / "a";
  for (const char* f : {"run.json", "summary.json", "initial_model.csv", "breaks.csv", "timeseries.csv",
                        "checkpoint.bin", "resolved_config.json", "analysis/wedge.csv"})
    CHECK(std::filesystem::exists(a / f));
  for (int step : {0, 1000, 2000, 3000}) {
    const int stress_step = step == 0 ? 1 : step;  // no forces before the first step
    char name[64];
    std::snprintf(name, sizeof name, "all_%010d.txt", step);
    CHECK(std::filesystem::exists(a / "snapshots" / name));
    std::snprintf(name, sizeof name, "stress_%010d.csv", stress_step);
    CHECK(std::filesystem::exists(a / "snapshots" / name));
    std::snprintf(name, sizeof name, "bonds_%010d.csv", step);
    CHECK(std::filesystem::exists(a / "snapshots" / name));
  }
  // The paper's format, read back by the analysis: 18,606 particles in km, layers coloured.
  const Snapshot s = read_snapshot(a / "snapshots" / "all_0000003000.txt", SnapshotFormat::kPaperKm);
  CHECK(s.particles.size() == 18606);
  std::set<int> colours;
  for (const auto& p : s.particles) colours.insert(p.colour);
  CHECK(colours == std::set<int>{1, 4, 5, 6, 7, 9});
  const auto wedge = read_lines(a / "analysis" / "wedge.csv");
  REQUIRE(wedge.size() == 5);  // header + 4 snapshots
  for (const char* col : {"snapshot,", ",crest_x[km],", ",crest_y[km],", ",toe_x[km],", ",toe_y[km],",
                          ",slope_angle[deg],"})
    CHECK(wedge[0].find(col) != std::string::npos);
  const std::string summary = read_text(a / "summary.json");
  CHECK(summary.find("\"termination\": \"completed\"") != std::string::npos);
  CHECK(summary.find("\"shortening_m\": 300.0") != std::string::npos);
  // The stress of the start (step 1) against the overburden rho g h (brief, section 2): the
  // analysis of the run's own outputs, with t = 90 m from run.json.
  const auto fields = nlohmann::json::parse(read_text(a / "analysis" / "run_fields.json"));
  const auto& ob = fields["stress"]["overburden"];
  REQUIRE(ob["ok"].get<bool>());
  CHECK(ob["file"].get<std::string>() == "stress_0000000001.csv");
  CHECK(std::abs(ob["median_syy_ratio"].get<double>() - 1.0) < 0.03);
  CHECK(ob["max_syy_deviation"].get<double>() < 0.08);

  // Side by side with the paper's snapshots: only the start matches a paper km here; the
  // paper's principal thrusts F1..F4 come from its own series.
  REQUIRE(run_demcal("shortening compare '" + a.string() + "' --paper '" + (li / "snapshots").string() +
                     "' --no-figures > /dev/null 2>&1") == 0);
  const auto cmp = read_lines(a / "compare" / "compare.csv");
  REQUIRE(cmp.size() == 2);
  CHECK(cmp[1].rfind("0,5.19", 0) == 0);  // 0 km: both layers 5.19 km high
  const std::string faults = read_text(a / "compare" / "faults.csv");
  for (const char* f : {"paper,F1,forward,1,", "paper,F2,forward,4,", "paper,F3,forward,9,", "paper,F4,forward,16,"})
    CHECK(faults.find(f) != std::string::npos);

  // 200 m, then --resume to 300 m at another thread count: bitwise the same snapshot.
  REQUIRE(run_demcal(cmd + " --total-shortening 200 --threads 1 --out '" + (dir / "b").string() + "' > /dev/null") == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "b" / "snapshots" / "all_0000003000.txt"));
  REQUIRE(run_demcal("shortening '" + cfg.string() + "' --resume --quiet --no-figures --total-shortening 300 --out '" +
                     (dir / "b").string() + "' > /dev/null") == 0);
  CHECK(read_text(dir / "b" / "snapshots" / "all_0000003000.txt") ==
        read_text(a / "snapshots" / "all_0000003000.txt"));
  CHECK(read_text(dir / "b" / "breaks.csv") == read_text(a / "breaks.csv"));
  CHECK(read_text(dir / "b" / "timeseries.csv") == read_text(a / "timeseries.csv"));
  CHECK(read_text(dir / "b" / "particles" / "particles_0000003000.csv") ==
        read_text(a / "particles" / "particles_0000003000.csv"));
  CHECK(read_text(dir / "b" / "snapshots" / "bonds_0000003000.csv") ==
        read_text(a / "snapshots" / "bonds_0000003000.csv"));

  // --resume with nothing to resume, and --from with --resume: clear errors (exit 2).
  CHECK(run_demcal("shortening '" + cfg.string() + "' --resume --quiet --out '" + (dir / "none").string() + "' 2> /dev/null") == 2);
  CHECK(run_demcal(base + " --resume --out '" + (dir / "b").string() + "' 2> /dev/null") == 2);
}

TEST_CASE("the reduced sandbox: generated, settled, layered, bonded and shortened 2 km", "[shortening][slow]") {
  const auto dir = scene_tmp_dir("shortening_reduced");
  REQUIRE(run_demcal("shortening '" + (kSource / "data/shortening/reduced.toml").string() + "' --quiet --no-figures --out '" +
                     dir.string() + "' > '" + (dir / "log.txt").string() + "'") == 0);
  const auto lines = read_lines(dir / "initial_model.csv");
  REQUIRE(lines.size() > 300);
  // The layer was cut at 1.2 km: every centre below (plus settling after the cut).
  double top = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) top = std::max(top, std::stod(lines[i].substr(lines[i].find(',') + 1)));
  // Cut at 1.2 km; the layer then rebounds elastically as its overburden is gone (the paper's
  // published layer, cut at 5 km, reaches 5.19 km the same way).
  CHECK(top < 1200.0 + 80.0);
  CHECK(top > 1000.0);
  const std::string summary = read_text(dir / "summary.json");
  CHECK(summary.find("\"termination\": \"completed\"") != std::string::npos);
  const auto wedge = read_lines(dir / "analysis" / "wedge.csv");
  CHECK(wedge.size() == 6);  // 0, 0.5, 1, 1.5, 2 km
}

TEST_CASE("a wall 10x faster: a clear result, never NaN", "[shortening][slow]") {
  const auto dir = scene_tmp_dir("shortening_fast_wall");
  const auto cfg = config_copy(dir, demcal::testing::replaced(
      read_text(kSource / "data/shortening/reduced.toml"), "wall_speed = 2.0", "wall_speed = 20.0"));
  const int code = run_demcal("shortening '" + cfg.string() + "' --quiet --no-figures --total-shortening 1000 --out '" +
                              (dir / "out").string() + "' > /dev/null 2>&1");
  const std::string summary = read_text(dir / "out" / "summary.json");
  CHECK(summary.find("NaN") == std::string::npos);
  CHECK(summary.find("nan") == std::string::npos);
  if (code == 0) {
    CHECK(summary.find("\"termination\": \"completed\"") != std::string::npos);
    CHECK(std::filesystem::exists(dir / "out" / "snapshots" / "all_0000001000.txt"));  // 1 km at 1 m a step
  } else {
    CHECK(code == 3);
    CHECK(summary.find("\"termination\": \"unstable\"") != std::string::npos);
  }
}

TEST_CASE("a particle escaping over a wall is removed and counted, the run goes on", "[shortening]") {
  SandboxConfig c = read_sandbox_config(kSource / "data/shortening/reduced.toml");
  // One grain resting on the base, one flying over the right wall's top at 50 m/s.
  std::vector<scene::ParticleRecord> rock(2);
  rock[0].position = {4000.0, 100.0};
  rock[0].radius = 60.0;
  rock[1].position = {c.box.width - 500.0, c.box.height + 1500.0};
  rock[1].velocity = {50.0, 0.0};
  rock[1].radius = 60.0;
  SandboxWorldOptions wo;
  wo.threads = 1;
  World world(sandbox_world_setup(c, rock, wo));
  world.set_time_step(0.05);
  bool ok = true;
  for (int s = 0; s < 2000 && ok; ++s) ok = world.step();
  REQUIRE(ok);
  CHECK(world.active(0));
  CHECK_FALSE(world.active(1));  // left the domain beyond the right wall: removed
  CHECK(std::isfinite(world.positions()[0].y));
  CHECK(world.positions()[0].y > 40.0);  // still on the bottom row
}

TEST_CASE("a run folder is never cleared by a bad or unasked-for run", "[shortening][slow]") {
  const auto li = li2022_dir();
  const auto dir = scene_tmp_dir("shortening_folder_safety");
  const auto cfg = kSource / "data/shortening/reduced.toml";
  const std::string base = "shortening '" + cfg.string() + "' --quiet --no-figures --no-analysis --out '" +
                           (dir / "run").string() + "'";
  REQUIRE(run_demcal(base + " --total-shortening 100 > /dev/null") == 0);
  const std::string snapshot = read_text(dir / "run" / "snapshots" / "all_0000001000.txt");
  // A fresh run into it without --overwrite: refused, nothing deleted.
  CHECK(run_demcal(base + " --total-shortening 100 2> /dev/null") == 2);
  // A bad --from with --overwrite: refused before anything is deleted.
  write_text(dir / "empty.dat", "");
  CHECK(run_demcal(base + " --overwrite --from '" + (dir / "empty.dat").string() + "' 2> /dev/null") == 2);
  CHECK(read_text(dir / "run" / "snapshots" / "all_0000001000.txt") == snapshot);
  CHECK(std::filesystem::exists(dir / "run" / "checkpoint.bin"));
  // Resuming backwards is an error; the run is kept.
  CHECK(run_demcal(base + " --resume --total-shortening 50 2> /dev/null") == 2);
  CHECK(std::filesystem::exists(dir / "run" / "snapshots" / "all_0000001000.txt"));
  // --from the run's own initial model into the same folder with --overwrite: read, then cleared.
  REQUIRE(run_demcal(base + " --overwrite --from '" + (dir / "run" / "initial_model.csv").string() +
                     "' --total-shortening 0 > /dev/null") == 0);
  CHECK(std::filesystem::exists(dir / "run" / "snapshots" / "all_0000000000.txt"));
  CHECK_FALSE(std::filesystem::exists(dir / "run" / "snapshots" / "all_0000001000.txt"));
  CHECK(std::filesystem::exists(dir / "run" / "checkpoint.bin"));  // step 0 is checkpointed
  // --material with a broken file: a clear error naming it.
  write_text(dir / "bad_material.toml", "name = \"x\"\n[contact]\nshear_modulus = -1\n");
  CHECK(run_demcal(base + " --overwrite --material '" + (dir / "bad_material.toml").string() + "' 2> '" +
                   (dir / "err.txt").string() + "'") == 2);
  CHECK(read_text(dir / "err.txt").find("bad_material.toml") != std::string::npos);
}

TEST_CASE("10 km from the paper's model: the wedge follows the paper's own run", "[shortening][slow][paper]") {
  // The published comparison (reports/shortening/README.md): height within 0.16 km at 10 km and
  // a mean |height difference| of 0.2 km over 1-10 km. The bounds below are what a user of the
  // paper's case relies on, not the run's own values: a wedge 0.5 km off the paper's on average,
  // or a height at 10 km off by more than 0.5 km, is a broken model.
  const auto li = li2022_dir();
  const auto dir = scene_tmp_dir("shortening_paper_10km");
  REQUIRE(run_demcal("shortening '" + (kSource / "data/shortening/li2022.toml").string() + "' --from '" +
                     (li / "init5km_xyr.dat").string() + "' --total-shortening 10000 --quiet --no-figures "
                     "--no-analysis --out '" + dir.string() + "' > /dev/null") == 0);
  REQUIRE(run_demcal("shortening compare '" + dir.string() + "' --paper '" + (li / "snapshots").string() +
                     "' --no-figures > /dev/null 2>&1") == 0);
  const auto j = nlohmann::json::parse(read_text(dir / "compare" / "summary.json"));
  REQUIRE(j["rows_with_both_wedges"].get<int>() == 11);  // 0, 1, ..., 10 km
  CHECK(j["mean_abs_height_diff_km"].get<double>() < 0.5);
  CHECK(j["mean_abs_slope_diff_deg"].get<double>() < 5.0);
  CHECK(std::abs(j["last_height_ours_km"].get<double>() - j["last_height_paper_km"].get<double>()) < 0.5);
  CHECK(j["last_lost_ours"].get<int>() <= 30);  // the paper lost 7 by 10 km, 25 by 20 km
}

TEST_CASE("a shortening cancelled from outside stops as interrupted and resumes bitwise", "[shortening]") {
  // solver/cancellation.h (the Python module's Ctrl-C taken by another call): the next step
  // fails with kCancelled, the run checkpoints that whole step ("interrupted", no unstable_
  // file), and a resume ends with the files of an uninterrupted run. The request comes from
  // the progress callback at step 5,000, so the test does not depend on timing.
  const auto dir = scene_tmp_dir("shortening_cancelled");
  const SandboxConfig c = read_sandbox_config(kSource / "data/shortening/reduced.toml");
  ShorteningRunOptions straight;
  straight.quiet = true;
  straight.out_dir = dir / "straight";
  straight.total_shortening = 1000.0;
  REQUIRE(run_shortening(c, straight).ok());

  ShorteningRunOptions cancelled = straight;
  cancelled.out_dir = dir / "cancelled";
  cancelled.progress = [](int64_t step, int64_t) {
    if (step == 5000) request_cancellation();
  };
  const ShorteningSummary a = run_shortening(c, cancelled);
  clear_cancellation();
  CHECK(a.termination == ShorteningSummary::Termination::kInterrupted);
  CHECK(a.steps == 5000);
  CHECK(nlohmann::json::parse(read_text(dir / "cancelled" / "summary.json"))["termination"] == "interrupted");
  CHECK_FALSE(std::filesystem::exists(dir / "cancelled" / "particles" / "unstable_0000005000.csv"));
  ShorteningRunOptions resumed = straight;
  resumed.out_dir = dir / "cancelled";
  resumed.resume = true;
  const ShorteningSummary b = run_shortening(c, resumed);
  REQUIRE(b.ok());
  CHECK(b.start_step == 5000);
  for (const char* f : {"timeseries.csv", "breaks.csv", "checkpoint.bin", "snapshots/all_0000010000.txt",
                        "snapshots/bonds_0000010000.csv", "snapshots/stress_0000010000.csv"}) {
    INFO(f);
    CHECK(read_text(dir / "straight" / f) == read_text(dir / "cancelled" / f));
  }
}
