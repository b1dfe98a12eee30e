// Checkpoint and --resume: a run stopped at N/2 and resumed to N ends bitwise identical to an
// uninterrupted run of N steps (particles, time series, breaks), through the library and
// through the command line.
#include "experiments/scene/scene_runner.h"
#include "solver/cancellation.h"
#include "shared_data.h"
#include "test_scene_support.h"

using demcal::scene::load_scene;
using demcal::scene::RunOptions;
using demcal::scene::run_scene;
using demcal::testing::read_text;
using demcal::testing::run_demcal;
using demcal::testing::scene_tmp_dir;

namespace {

const std::filesystem::path kBeam = std::filesystem::path(DEMCAL_SOURCE_DIR) / "data" / "scenes" / "bonded_beam.toml";

// The beam pulled 4 x faster than in the example: its bonds break near step 4,000, in the
// second half of a 4,500-step run.
demcal::scene::SceneDescription fast_beam() {
  auto scene = load_scene(kBeam);
  for (auto& g : scene.setup.groups)
    if (g.name == "puller") g.velocity.x *= 4.0;
  return scene;
}

// 4,500 steps into `dir`, quietly.
RunOptions straight_run(const std::filesystem::path& dir) {
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir;
  o.steps = 4500;
  return o;
}

}  // namespace

TEST_CASE("a resumed run finishes bitwise identical to an uninterrupted one", "[scene]") {
  const auto dir = scene_tmp_dir("restart");
  const auto scene = fast_beam();
  const RunOptions straight = straight_run(dir / "straight");
  const auto a = run_scene(scene, straight);
  REQUIRE(a.ok());
  REQUIRE(a.bonds_broken > 0);

  RunOptions first = straight;
  first.output_dir = dir / "resumed";
  first.steps = 2500;  // a multiple of output.every, so both time series have the same rows
  REQUIRE(run_scene(scene, first).ok());
  RunOptions second = first;
  second.steps = 4500;
  second.resume = true;
  const auto b = run_scene(scene, second);
  REQUIRE(b.ok());
  CHECK(b.start_step == 2500);
  CHECK(b.steps == 4500);
  CHECK(b.bonds_broken == a.bonds_broken);
  CHECK(b.bonds_broken_tension == a.bonds_broken_tension);

  for (const char* f : {"particles_0000004500.csv", "particles_0000000000.csv", "timeseries.csv",
                        "breaks.csv"}) {
    INFO(f);
    CHECK(read_text(dir / "straight" / f) == read_text(dir / "resumed" / f));
  }
  const auto j = nlohmann::json::parse(read_text(dir / "resumed" / "summary.json"));
  CHECK(j["start_step"] == 2500);
}

TEST_CASE("resume truncates the time series after the checkpoint", "[scene]") {
  const auto dir = scene_tmp_dir("restart_truncate");
  const auto scene = load_scene(kBeam);
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir;
  o.steps = 2000;
  run_scene(scene, o);
  // A crashed continuation would leave rows after the checkpoint: fake some.
  {
    std::ofstream ts(dir / "timeseries.csv", std::ios::app);
    ts << "2500,1,2,3\n3000,1,2,3\n";
  }
  o.steps = 3000;
  o.resume = true;
  run_scene(scene, o);
  const auto lines = demcal::testing::read_lines(dir / "timeseries.csv");
  std::vector<std::string> steps;
  for (std::size_t k = 1; k < lines.size(); ++k) steps.push_back(lines[k].substr(0, lines[k].find(',')));
  CHECK(steps == std::vector<std::string>{"0", "500", "1000", "1500", "2000", "2500", "3000"});
  CHECK(lines.back().size() > 20);  // a real row, not the fake one
}

TEST_CASE("resume needs the scene's own checkpoint", "[scene]") {
  const auto dir = scene_tmp_dir("restart_errors");
  const auto scene = load_scene(kBeam);
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir;
  o.resume = true;
  const auto missing = demcal::testing::config_error_of([&] { run_scene(scene, o); });
  CHECK(missing.key() == "--resume");
  CHECK(missing.file() == (dir / "checkpoint.bin").string());

  o.resume = false;
  o.steps = 10;
  run_scene(scene, o);
  auto other = scene;
  other.setup.particles[3].radius *= 1.0001;
  o.resume = true;
  const auto foreign = demcal::testing::config_error_of([&] { run_scene(other, o); });
  CHECK(std::string(foreign.what()).find("another scene") != std::string::npos);
}

TEST_CASE("demcal run --steps then --resume through the command line", "[scene]") {
  const auto dir = scene_tmp_dir("restart_cli");
  std::string scene = "'";
  scene += kBeam.string();
  scene += "'";
  REQUIRE(run_demcal("run " + scene + " --quiet --steps 2000 --out '" + (dir / "a").string() + "' > /dev/null") == 0);
  REQUIRE(run_demcal("run " + scene + " --quiet --steps 1000 --out '" + (dir / "b").string() + "' > /dev/null") == 0);
  REQUIRE(run_demcal("run " + scene + " --quiet --steps 2000 --resume --out '" + (dir / "b").string() + "' > /dev/null") == 0);
  CHECK(read_text(dir / "a" / "particles_0000002000.csv") == read_text(dir / "b" / "particles_0000002000.csv"));
}

TEST_CASE("li2022 demo: resumed on another thread count, bitwise identical", "[scene][slow]") {
  demcal::testing::li2022_dir();
  const auto dir = scene_tmp_dir("restart_li2022");
  const auto scene =
      load_scene(std::filesystem::path(DEMCAL_SOURCE_DIR) / "data" / "scenes" / "li2022_settle.toml");
  RunOptions o;
  o.quiet = true;
  o.output_dir = dir / "straight";
  o.steps = 300;
  o.threads = 2;
  REQUIRE(run_scene(scene, o).ok());
  o.output_dir = dir / "resumed";
  o.steps = 100;
  o.threads = 1;
  REQUIRE(run_scene(scene, o).ok());
  o.steps = 300;
  o.threads = 2;
  o.resume = true;
  REQUIRE(run_scene(scene, o).ok());
  for (const char* f : {"particles_0000000300.csv", "timeseries.csv"}) {
    INFO(f);
    CHECK(read_text(dir / "straight" / f) == read_text(dir / "resumed" / f));
  }
}

TEST_CASE("a run cancelled from outside stops as interrupted and resumes bitwise", "[scene]") {
  // solver/cancellation.h, as the Python module requests it for a Ctrl-C taken by another
  // call: the World's next step fails with kCancelled, the runner writes a checkpoint at that
  // whole step (termination "interrupted", not "unstable"), and a resume finishes the run as
  // if nothing had happened. The request is made from the interrupt hook at step 2,000 (which
  // itself answers "go on"), so the test does not depend on timing.
  const auto dir = scene_tmp_dir("restart_cancelled");
  const auto scene = fast_beam();
  const RunOptions straight = straight_run(dir / "straight");
  REQUIRE(run_scene(scene, straight).ok());

  RunOptions cancelled = straight;
  cancelled.output_dir = dir / "cancelled";
  int64_t asked = 0;
  cancelled.interrupt = [&asked] {
    asked += 100;
    if (asked == 2000) demcal::request_cancellation();
    return false;
  };
  const auto a = run_scene(scene, cancelled);
  demcal::clear_cancellation();
  CHECK(to_string(a.termination) == std::string("interrupted"));
  CHECK(a.steps == 2000);
  CHECK_FALSE(std::filesystem::exists(dir / "cancelled" / "unstable_0000002000.csv"));
  RunOptions resumed = straight;
  resumed.output_dir = dir / "cancelled";
  resumed.resume = true;
  const auto b = run_scene(scene, resumed);
  REQUIRE(b.ok());
  CHECK(b.start_step == 2000);
  for (const char* f : {"particles_0000004500.csv", "timeseries.csv", "breaks.csv", "checkpoint.bin"}) {
    INFO(f);
    CHECK(read_text(dir / "straight" / f) == read_text(dir / "cancelled" / f));
  }
}
