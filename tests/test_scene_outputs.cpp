// The output folder of a run: files, CSV headers with units, summary.json keys,
// resolved_scene.json, stop conditions and the particle-lost termination.
#include <nlohmann/json.hpp>

#include "experiments/scene/scene_runner.h"
#include "test_scene_support.h"

using demcal::scene::parse_scene;
using demcal::scene::RunOptions;
using demcal::scene::RunTermination;
using demcal::scene::run_scene;
using demcal::testing::read_lines;
using demcal::testing::read_text;
using demcal::testing::replaced;
using demcal::testing::scene_tmp_dir;

namespace {

// Two discs meeting on a line wall, a fixed "lid" particle, gravity; 40 steps.
const char* kScene = R"([simulation]
mass_model = "disc"
thickness = 0.01
dt = 2.0e-5
steps = 40
gravity = [0.0, -9.8]
threads = 1

[[material]]
name = "rock"
contact = "linear"
normal_stiffness = 1.0e5
shear_stiffness = 5.0e4
density = 2500.0
friction = 0.3

[[particle]]
x = -0.0101
y = 0.0099
r = 0.01
vx = 0.5
material = "rock"

[[particle]]
x = 0.0101
y = 0.0099
r = 0.01
vx = -0.5
material = "rock"
colour = 3

[[particle]]
x = 0.0
y = 0.05
r = 0.01
material = "rock"
group = "lid"

[[group]]
name = "lid"
fix = ["x", "y", "spin"]

[[wall]]
name = "floor"
p1 = [-1.0, 0.0]
p2 = [1.0, 0.0]
material = "rock"

[output]
every = 10
snapshot_every = 20
)";

std::string header_of(const std::filesystem::path& file) { return read_lines(file).at(0); }

}  // namespace

TEST_CASE("a run writes every output file with unit-carrying headers", "[scene]") {
  const auto dir = scene_tmp_dir("outputs");
  const auto scene = parse_scene(kScene, dir / "scene.toml");
  RunOptions options;
  options.quiet = true;
  const auto summary = run_scene(scene, options);
  REQUIRE(summary.ok());
  CHECK(summary.steps == 40);
  CHECK(summary.stop_reason == "steps");
  const auto out = dir / "out" / "scene";  // the default output.dir, beside the scene file
  CHECK(summary.output_dir == out);

  for (const char* f : {"timeseries.csv", "breaks.csv", "summary.json", "resolved_scene.json",
                        "checkpoint.bin", "particles.pvd", "particles_0000000000.csv",
                        "particles_0000000020.csv", "particles_0000000040.csv",
                        "particles_0000000000.vtk", "particles_0000000040.vtk"})
    CHECK(std::filesystem::exists(out / f));
  CHECK_FALSE(std::filesystem::exists(out / "particles_0000000010.csv"));
  for (const auto& e : std::filesystem::directory_iterator(out))
    CHECK(e.path().extension() != ".tmp");

  const auto ts = read_lines(out / "timeseries.csv");
  CHECK(ts.at(0) ==
        "step,time[s],kinetic_energy[J],contacts,wall_contacts,max_overlap[m],bonds_intact,"
        "bonds_broken,bonds_broken_tension,bonds_broken_shear,active_particles,floor_fx[N],"
        "floor_fy[N],lid_fx[N],lid_fy[N]");
  REQUIRE(ts.size() == 6);  // header + steps 0, 10, 20, 30, 40
  CHECK(ts[1].rfind("0,0,", 0) == 0);
  CHECK(ts[5].rfind("40,", 0) == 0);

  CHECK(header_of(out / "particles_0000000040.csv") ==
        "id,x[m],y[m],r[m],vx[m/s],vy[m/s],omega[rad/s],group,colour");
  const auto last = read_lines(out / "particles_0000000040.csv");
  REQUIRE(last.size() == 4);
  CHECK(last[2].rfind("1,", 0) == 0);
  CHECK(last[2].substr(last[2].size() - 7) == ",rock,3");
  CHECK(last[3].substr(last[3].size() - 6) == ",lid,0");
  CHECK(header_of(out / "breaks.csv") == "step,time[s],bond,i,j,x[m],y[m],mode");

  const auto vtk = read_lines(out / "particles_0000000040.vtk");
  CHECK(vtk.at(0) == "# vtk DataFile Version 3.0");
  CHECK(vtk.at(3) == "DATASET POLYDATA");
  CHECK(vtk.at(4) == "POINTS 3 double");
  const std::string vtk_text = read_text(out / "particles_0000000040.vtk");
  for (const char* field : {"SCALARS radius double", "VECTORS velocity double", "SCALARS omega double",
                            "SCALARS id int", "SCALARS group int", "SCALARS colour int"})
    CHECK(vtk_text.find(field) != std::string::npos);
  const std::string pvd = read_text(out / "particles.pvd");
  CHECK(pvd.find("particles_0000000000.vtk") != std::string::npos);
  CHECK(pvd.find("particles_0000000020.vtk") != std::string::npos);
  CHECK(pvd.find("particles_0000000040.vtk") != std::string::npos);

  const auto j = nlohmann::json::parse(read_text(out / "summary.json"));
  for (const char* key :
       {"termination", "message", "steps", "simulated_time_s", "wall_time_s", "setup_time_s",
        "stepping_time_s", "output_time_s", "particle_steps_per_second", "threads", "dt_s",
        "dt_critical_s", "dt_over_dt_critical", "particles", "active_particles", "contacts",
        "bonds_created", "bonds_intact", "bonds_broken", "bonds_broken_tension",
        "bonds_broken_shear", "neighbour_rebuilds", "demcal_version", "scene", "start_step"})
    CHECK(j.contains(key));
  CHECK(j["termination"] == "completed");
  CHECK(j["steps"] == 40);
  CHECK(j["particles"] == 3);
  CHECK(j["dt_s"] == 2.0e-5);
  CHECK(j["simulated_time_s"].get<double>() == Approx(40 * 2.0e-5));

  const auto r = nlohmann::json::parse(read_text(out / "resolved_scene.json"));
  CHECK(r["scene"]["simulation"]["max_dt_ratio"] == 2.0);
  CHECK(r["scene"]["simulation"]["rotation"] == true);
  CHECK(r["scene"]["output"]["vtk"] == true);
  CHECK(r["scene"]["particle"][2]["group"] == "lid");
  CHECK(r["units"]["simulation.gravity"] == "m/s^2");
  CHECK(r["derived"]["dt_s"] == 2.0e-5);
  CHECK(r["particle_sources"].size() == 3);
}

TEST_CASE("a fresh run replaces the outputs an earlier run left", "[scene]") {
  const auto dir = scene_tmp_dir("outputs_fresh");
  RunOptions options;
  options.quiet = true;
  options.output_dir = dir / "out";
  run_scene(parse_scene(kScene, dir / "scene.toml"), options);
  REQUIRE(std::filesystem::exists(dir / "out" / "particles_0000000040.csv"));
  demcal::testing::write_text(dir / "out" / "notes.txt", "mine");
  run_scene(parse_scene(replaced(kScene, "steps = 40", "steps = 20"), dir / "scene.toml"), options);
  CHECK_FALSE(std::filesystem::exists(dir / "out" / "particles_0000000040.csv"));
  CHECK(std::filesystem::exists(dir / "out" / "particles_0000000020.csv"));
  CHECK(std::filesystem::exists(dir / "out" / "notes.txt"));  // not a run output: kept
}

TEST_CASE("stop conditions: end_time and a group's displacement", "[scene]") {
  const auto dir = scene_tmp_dir("outputs_stop");
  RunOptions options;
  options.quiet = true;
  SECTION("end_time") {
    // 15 x dt: the first step with time >= end_time is 15.
    const auto d = parse_scene(replaced(kScene, "steps = 40", "steps = 40\nend_time = 3.0e-4"),
                               dir / "scene.toml");
    const auto s = run_scene(d, options);
    CHECK(s.steps == 15);
    CHECK(s.stop_reason == "end_time");
    CHECK(std::filesystem::exists(dir / "out" / "scene" / "particles_0000000015.csv"));
  }
  SECTION("[stop] displacement of a moving group") {
    // The lid moves at 1 m/s: 1e-4 m after 5 steps of 2e-5 s.
    const auto d = parse_scene(replaced(kScene, "fix = [\"x\", \"y\", \"spin\"]",
                                        "fix = [\"x\", \"y\", \"spin\"]\nvelocity = [0.0, 1.0]") +
                                   "[stop]\ngroup = \"lid\"\ndisplacement = 0.99e-4\n",
                               dir / "scene.toml");
    const auto s = run_scene(d, options);
    CHECK(s.steps == 5);
    CHECK(s.stop_reason == "stop.displacement");
  }
}

TEST_CASE("a particle leaving the domain ends the run as particle_lost", "[scene]") {
  const auto dir = scene_tmp_dir("outputs_lost");
  const auto d = parse_scene(
      replaced(replaced(kScene, "threads = 1", "threads = 1\ndomain = { lo = [-1.0, -1.0], hi = [1.0, 0.0512] }"),
               "y = 0.05\nr = 0.01\nmaterial = \"rock\"\ngroup = \"lid\"",
               "y = 0.05\nr = 0.01\nvy = 50.0\nmaterial = \"rock\"\ngroup = \"lid\""),
      dir / "scene.toml");
  RunOptions options;
  options.quiet = true;
  // The lid is fixed but its prescribed velocity is 0, so make it free: remove the fixity.
  auto scene = d;
  scene.setup.groups[0].fix = 0;
  const auto s = run_scene(scene, options);
  CHECK(s.termination == RunTermination::kParticleLost);
  CHECK(s.failed_particle == 2);
  CHECK(s.message.find("left the domain") != std::string::npos);
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "scene" / "summary.json"));
  CHECK(j["termination"] == "particle_lost");
}
