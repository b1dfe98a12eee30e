// An unstable run (a time step far above the critical one, allowed by a raised max_dt_ratio)
// ends with termination "unstable", writes its summary and the failing state, and leaves the
// snapshots written before the failure intact.
#include "experiments/scene/output_files.h"
#include "experiments/scene/scene_runner.h"
#include "test_scene_support.h"

using demcal::scene::parse_scene;
using demcal::scene::RunOptions;
using demcal::scene::RunTermination;
using demcal::scene::run_scene;
using demcal::testing::read_lines;
using demcal::testing::read_text;
using demcal::testing::scene_tmp_dir;

namespace {

// Two discs 8 cm apart approach at 0.1 m/s each with dt = 0.02 s (~70 x critical): they move
// 0.2 radius per step, meet after ~20 steps, and the contact force then blows them apart.
const char* kUnstable = R"([simulation]
mass_model = "disc"
thickness = 0.01
dt = 0.02
max_dt_ratio = 1000.0
steps = 200
threads = 1

[[material]]
name = "steel"
contact = "linear"
normal_stiffness = 1.0e5
shear_stiffness = 5.0e4
density = 2500.0
friction = 0.3

[[particle]]
x = -0.05
y = 0.0
r = 0.01
vx = 0.1
material = "steel"

[[particle]]
x = 0.05
y = 0.0
r = 0.01
vx = -0.1
material = "steel"

[output]
dir = "unstable_out"
every = 5
)";

}  // namespace

TEST_CASE("an unstable run reports it and keeps the earlier snapshots", "[scene]") {
  const auto dir = scene_tmp_dir("unstable");
  const auto scene = parse_scene(kUnstable, dir / "scene.toml");
  RunOptions options;
  options.quiet = true;
  const auto s = run_scene(scene, options);
  REQUIRE(s.termination == RunTermination::kUnstable);
  CHECK_FALSE(s.ok());
  CHECK(s.message.find("reduce the time step") != std::string::npos);
  CHECK(s.failed_step > 5);
  CHECK(s.failed_step < 200);
  CHECK(s.failed_particle >= 0);

  const auto out = dir / "unstable_out";
  const auto j = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(j["termination"] == "unstable");
  CHECK(j["message"] == s.message);
  CHECK(j["failed_step"] == s.failed_step);
  CHECK(j.contains("failed_position_m"));

  // The snapshots before the failure are there and complete; none is written for the failing
  // state, which goes to unstable_<step>.csv instead.
  int snapshots = 0;
  for (int64_t step = 0; step <= s.failed_step; step += 5) {
    const auto f = out / demcal::scene::step_file_name("particles", step, "csv");
    INFO(f.string());
    REQUIRE(std::filesystem::exists(f));
    const auto lines = read_lines(f);
    CHECK(lines.size() == 3);
    CHECK(lines[1].find("nan") == std::string::npos);
    ++snapshots;
  }
  CHECK(snapshots >= 2);
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    const auto step = demcal::scene::step_of_file_name(e.path().filename().string(), "particles", "csv");
    if (step) CHECK(*step <= s.failed_step);
  }
  CHECK(std::filesystem::exists(out / demcal::scene::step_file_name("unstable", s.steps, "csv")));
  // The time series ends with the last good row.
  const auto ts = read_lines(out / "timeseries.csv");
  const int64_t last_row = std::stoll(ts.back().substr(0, ts.back().find(',')));
  CHECK(last_row <= s.failed_step);
  CHECK(ts.back().find("nan") == std::string::npos);
  // No checkpoint of a failed state.
  CHECK_FALSE(std::filesystem::exists(out / "checkpoint.bin"));
}

TEST_CASE("demcal exits with 3 on an unstable run", "[scene]") {
  const auto dir = scene_tmp_dir("unstable_cli");
  demcal::testing::write_text(dir / "scene.toml", kUnstable);
  CHECK(demcal::testing::run_demcal("run '" + (dir / "scene.toml").string() + "' --quiet > '" +
                                    (dir / "stdout.txt").string() + "' 2> '" +
                                    (dir / "stderr.txt").string() + "'") == 3);
  CHECK(read_text(dir / "stdout.txt").find("termination: unstable") != std::string::npos);
  CHECK(read_text(dir / "stderr.txt").find("unstable") != std::string::npos);
}
