// Running a scene: build the World, step it until a stop condition, write the outputs at their
// intervals, and return a RunSummary. The runner only calls World::step() and, at intervals,
// the writers; every per-particle loop lives in the World or in the writers.
//
// Usage:
//   const SceneDescription scene = load_scene("data/scenes/two_discs.toml");  // ConfigError
//   RunOptions options;
//   options.output_dir = "/tmp/two_discs";
//   const RunSummary summary = run_scene(scene, options);
//   std::cout << summary.BriefReport();
//   if (!summary.ok()) ...  // "unstable" or "particle_lost": the run failed, not the input
//
// Output folder (docs/scene-format.md lists the columns): resolved_scene.json, timeseries.csv,
// breaks.csv, particles_<step>.csv (+ .vtk and particles.pvd), checkpoint.bin, summary.json,
// and on failure unstable_<step>.csv. A fresh run first deletes the files of these names that
// an earlier run left in the folder; a failed run never overwrites what it wrote before.
//
// Failure modes: ConfigError for input found wrong before the first step (including a missing
// or foreign checkpoint on resume); std::runtime_error when an output cannot be written. A run
// that goes unstable or loses a particle returns normally with that termination.
#pragma once

#include "experiments/scene/run_options.h"
#include "experiments/scene/run_summary.h"
#include "experiments/scene/scene_description.h"

namespace demcal::scene {

class SceneRunner {
 public:
  /// Throws ConfigError when the options are invalid.
  SceneRunner(const SceneDescription& scene, RunOptions options);

  /// Runs the scene once (or resumes it) and writes summary.json.
  RunSummary Run();

 private:
  const SceneDescription& scene_;
  RunOptions options_;
};

/// SceneRunner(scene, options).Run().
RunSummary run_scene(const SceneDescription& scene, const RunOptions& options);

}  // namespace demcal::scene
