// Options of one run of a scene (the command line's flags), apart from the scene itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace demcal::scene {

struct RunOptions {
  /// Output folder; empty = the scene's output.dir. (The command line resolves --out against
  /// the current directory before it gets here.)
  std::filesystem::path output_dir;
  /// OpenMP threads; -1 = the scene's simulation.threads, 0 = the OpenMP default. Results are
  /// bitwise identical for any thread count.
  int threads = -1;
  /// Total step count at which to stop; -1 = the scene's simulation.steps. The scene's other
  /// stop conditions (end_time, [stop]) still apply. Used to stop a run early and --resume it.
  int64_t steps = -1;
  /// Continue from output_dir/checkpoint.bin instead of starting at step 0.
  bool resume = false;
  /// No progress line on stderr.
  bool quiet = false;
  /// Minimum seconds between two progress lines (a terminal gets \r updates at this rate;
  /// anything else a plain line every 10 x this).
  double progress_interval_s = 1.0;
  /// Asked every interrupt_every steps (when set): true stops the run at that whole step with
  /// termination "interrupted", after writing checkpoint.bin there (and summary.json), so that
  /// a resume continues it bitwise as if it had never stopped. The rows and snapshots of the
  /// output intervals are written as usual, none at the stop. E.g. Ctrl-C from Python.
  std::function<bool()> interrupt;
  int64_t interrupt_every = 100;  ///< [steps], > 0

  bool IsValid(std::string* error) const;
};

}  // namespace demcal::scene
