// The demcal command line: help texts, exit codes, error messages and path resolution.
#include "test_scene_support.h"

using demcal::testing::minimal_scene;
using demcal::testing::read_text;
using demcal::testing::replaced;
using demcal::testing::run_demcal;
using demcal::testing::scene_tmp_dir;
using demcal::testing::write_text;

namespace {

std::string quoted(const std::filesystem::path& p) {
  std::string s = "'";
  s += p.string();
  return s += "'";
}

}  // namespace

TEST_CASE("demcal --help lists the subcommands; run --help points to the format", "[scene]") {
  const auto dir = scene_tmp_dir("cli_help");
  CHECK(run_demcal("--help > " + quoted(dir / "help.txt")) == 0);
  CHECK(read_text(dir / "help.txt").find("run") != std::string::npos);
  CHECK(run_demcal("run --help > " + quoted(dir / "run_help.txt")) == 0);
  const std::string help = read_text(dir / "run_help.txt");
  CHECK(help.find("docs/scene-format.md") != std::string::npos);
  for (const char* flag : {"--out", "--threads", "--quiet", "--resume", "--steps"})
    CHECK(help.find(flag) != std::string::npos);
  CHECK(run_demcal("--version > " + quoted(dir / "version.txt")) == 0);
  CHECK(read_text(dir / "version.txt").find("demcal ") == 0);
  CHECK(run_demcal("run --no-such-flag x.toml 2> /dev/null") == 2);
}

TEST_CASE("demcal exits with 2 on invalid input and names file and key", "[scene]") {
  const auto dir = scene_tmp_dir("cli_invalid");
  const auto scene = dir / "bad.toml";
  write_text(scene, replaced(minimal_scene(), "friction = 0.5", "friction = 0.5\nfrction = 0.2"));
  CHECK(run_demcal("run " + quoted(scene) + " --quiet 2> " + quoted(dir / "err.txt")) == 2);
  const std::string err = read_text(dir / "err.txt");
  CHECK(err.find(scene.string() + ":13") != std::string::npos);
  CHECK(err.find("material[0].frction") != std::string::npos);
  // Nothing ran: no output folder was made.
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
  CHECK(run_demcal("run " + quoted(dir / "missing.toml") + " 2> /dev/null") == 2);
  CHECK(run_demcal("check " + quoted(scene) + " 2> /dev/null") == 2);
}

TEST_CASE("--out is relative to the current directory, output.dir to the scene", "[scene]") {
  const auto dir = scene_tmp_dir("cli_paths");
  write_text(dir / "scenes" / "s.toml", minimal_scene() + "[output]\ndir = \"results\"\nevery = 5\n");
  CHECK(run_demcal("run " + quoted(dir / "scenes" / "s.toml") + " --quiet > /dev/null") == 0);
  CHECK(std::filesystem::exists(dir / "scenes" / "results" / "summary.json"));
  const std::string cd = "cd " + quoted(dir) + " && ";
  const int rc = std::system((cd + "'" + DEMCAL_BINARY + "' run scenes/s.toml --quiet --out here > out.txt").c_str());
  CHECK(WEXITSTATUS(rc) == 0);
  CHECK(std::filesystem::exists(dir / "here" / "particles_0000000010.csv"));
  const std::string report = read_text(dir / "out.txt");
  for (const char* word : {"termination: completed", "particle-steps/s", "critical", "max overlap",
                           "kinetic energy"})
    CHECK(report.find(word) != std::string::npos);
  CHECK(run_demcal("check " + quoted(dir / "scenes" / "s.toml") + " > /dev/null") == 0);
}
