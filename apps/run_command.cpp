#include "run_command.h"

#include <filesystem>
#include <iostream>

#include "exit_codes.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/scene_config.h"
#include "experiments/scene/scene_runner.h"
#include "experiments/scene/scene_world.h"

namespace demcal::cli {

namespace {

const char* kFormatDoc = DEMCAL_SOURCE_DIR "/docs/scene-format.md";

}  // namespace

CLI::App* add_run_command(CLI::App& app, RunArguments& args) {
  CLI::App* run = app.add_subcommand("run", "Run a scene file (TOML) and write its outputs");
  run->footer(std::string("Scene format, outputs and exit codes: docs/scene-format.md (") +
              kFormatDoc +
              ")\nExit codes: 0 completed, 2 invalid input (reported before any step), 3 the run "
              "went unstable or lost a particle, 1 other errors.");
  run->add_option("scene", args.scene, "Scene file (TOML)")->required();
  run->add_option("--out", args.out,
                  "Output folder, relative to the current directory (overrides output.dir)");
  run->add_option("--threads", args.threads,
                  "OpenMP threads (0 = OpenMP default; overrides simulation.threads)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--steps", args.steps,
                  "Total step count to stop at (overrides simulation.steps; with --resume, "
                  "continue a run to this step)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", args.quiet, "No progress line on stderr");
  run->add_flag("--resume", args.resume,
                "Continue from the checkpoint.bin in the output folder (rows and snapshots after "
                "the checkpoint are dropped and written again)");
  return run;
}

int execute_run_command(const RunArguments& args) {
  try {
    const scene::SceneDescription description = scene::load_scene(args.scene);
    scene::RunOptions options;
    if (!args.out.empty()) options.output_dir = std::filesystem::absolute(args.out);
    options.threads = args.threads;
    options.steps = args.steps;
    options.quiet = args.quiet;
    options.resume = args.resume;
    const scene::RunSummary summary = scene::run_scene(description, options);
    std::cout << summary.BriefReport() << std::flush;
    if (!summary.ok()) {
      std::cerr << "demcal run: the run failed (" << scene::to_string(summary.termination)
                << "): " << summary.message << "\n";
      return kExitRunFailed;
    }
    return kExitOk;
  } catch (const scene::ConfigError& e) {
    std::cerr << "demcal run: invalid input: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "demcal run: error: " << e.what() << "\n";
    return kExitError;
  }
}

CLI::App* add_check_command(CLI::App& app, std::string& scene) {
  CLI::App* check = app.add_subcommand(
      "check", "Check a scene file: read it, build the World and its bonds, check dt; no step");
  check->footer(std::string("Scene format: docs/scene-format.md (") + kFormatDoc + ")");
  check->add_option("scene", scene, "Scene file (TOML)")->required();
  return check;
}

int execute_check_command(const std::string& scene_file) {
  try {
    const scene::SceneDescription d = scene::load_scene(scene_file);
    const scene::PreparedWorld p = scene::build_world(d);
    std::cout << scene_file << ": valid\n"
              << "particles: " << d.setup.particles.size() << " in " << d.setup.groups.size()
              << " groups, " << d.setup.materials.size() << " materials, " << d.setup.walls.size()
              << " walls\n"
              << "bonds: " << p.bonds_created << "\n"
              << "dt: " << p.dt << " s, critical estimate " << p.dt_critical << " s\n"
              << "output: " << std::filesystem::absolute(d.output.dir).lexically_normal().string()
              << "\n";
    return kExitOk;
  } catch (const scene::ConfigError& e) {
    std::cerr << "demcal check: invalid input: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "demcal check: error: " << e.what() << "\n";
    return kExitError;
  }
}

}  // namespace demcal::cli
