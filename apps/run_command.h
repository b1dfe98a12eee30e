// `demcal run SCENE.toml [--out DIR] [--threads N] [--steps N] [--quiet] [--resume]` and
// `demcal check SCENE.toml`: the subcommands that run a scene file or only check it.
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace demcal::cli {

struct RunArguments {
  std::string scene;
  std::string out;      ///< empty = the scene's output.dir
  int threads = -1;     ///< -1 = the scene's simulation.threads
  int64_t steps = -1;   ///< -1 = the scene's simulation.steps
  bool quiet = false;
  bool resume = false;
};

/// Registers `run` on the app; the arguments land in `args`.
CLI::App* add_run_command(CLI::App& app, RunArguments& args);
/// Runs the scene and prints the summary to stdout. Returns the exit code.
int execute_run_command(const RunArguments& args);

/// Registers `check` (read the scene, build the World and its bonds, check dt; no step).
CLI::App* add_check_command(CLI::App& app, std::string& scene);
int execute_check_command(const std::string& scene);

}  // namespace demcal::cli
