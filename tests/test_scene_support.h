// Helpers of the scene tests (tests/test_scene_*.cpp): scratch folders under the build folder,
// small files, running the built `demcal` binary, and catching the ConfigError of a bad scene.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "experiments/scene/config_error.h"
#include "experiments/scene/scene_config.h"

namespace demcal::testing {

/// An empty folder build/test_scene_tmp/<name> (next to build/apps/demcal).
inline std::filesystem::path scene_tmp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::path(DEMCAL_BINARY).parent_path().parent_path() / "test_scene_tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  INFO("reading " << file.string());
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::istringstream in(read_text(file));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

/// Runs `demcal <args>` through the shell (args may redirect); returns its exit code.
inline int run_demcal(const std::string& args) {
  INFO("the scene tests need the demcal binary at " << DEMCAL_BINARY);
  REQUIRE(std::filesystem::exists(DEMCAL_BINARY));
  const std::string cmd = std::string("'") + DEMCAL_BINARY + "' " + args;
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

/// The ConfigError that `f` throws; FAILs the test when it throws none.
inline scene::ConfigError config_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const scene::ConfigError& e) {
    return e;
  }
  FAIL("expected a ConfigError, but none was thrown");
  throw std::logic_error("unreachable");
}

/// A minimal valid scene: two touching-free linear discs (sphere mass), 10 steps.
inline std::string minimal_scene() {
  return R"([simulation]
mass_model = "sphere"
dt = 1.0e-5
steps = 10

[[material]]
name = "rock"
contact = "linear"
normal_stiffness = 1.0e6
shear_stiffness = 5.0e5
density = 2500.0
friction = 0.5

[[particle]]
x = 0.0
y = 0.0
r = 0.01
material = "rock"

[[particle]]
x = 0.03
y = 0.0
r = 0.01
material = "rock"
)";
}

/// Replaces the first occurrence of `from` (which must be there) by `to`.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks: " + from);
  return text.replace(at, from.size(), to);
}

}  // namespace demcal::testing
