// RunSummary: what a run of a scene did and how it ended (after Ceres' Solver::Summary).
// run_scene() always returns one for a run that started: a run that went unstable or lost a
// particle says so in `termination` and `message`; it is not an exception.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/vec2.h"

namespace demcal::scene {

enum class RunTermination {
  kCompleted,     ///< a stop condition was reached
  kUnstable,      ///< World reported an unstable step (non-finite state, too large a step, energy growth)
  kParticleLost,  ///< a particle left the domain with lost_particles = "stop"
  kInterrupted,   ///< RunOptions::interrupt asked to stop; checkpoint.bin holds that step (--resume)
};
const char* to_string(RunTermination t);

struct RunSummary {
  RunTermination termination = RunTermination::kCompleted;
  std::string message;     ///< why the run ended (the World's status message on failure)
  std::string stop_reason; ///< "steps", "end_time" or "stop.displacement" when completed

  std::filesystem::path scene_file;
  std::filesystem::path output_dir;
  std::string version;     ///< demcal version

  int64_t start_step = 0;  ///< 0, or the checkpoint step of a resumed run
  int64_t steps = 0;       ///< step count at the end (total, including before a resume)
  int64_t steps_run = 0;   ///< steps taken by this run
  double simulated_time_s = 0.0;

  // Failure details (termination != kCompleted).
  int64_t failed_step = -1;
  int failed_particle = -1;
  Vec2 failed_position;    ///< [m]

  double wall_time_s = 0.0;      ///< from set-up to the summary
  double setup_time_s = 0.0;     ///< reading nothing, building the World, bonds, dt, resume
  double stepping_time_s = 0.0;  ///< inside the step loop, output excluded
  double output_time_s = 0.0;    ///< writing outputs and checkpoints
  double particle_steps_per_second = 0.0;  ///< active particles x steps / stepping time
  int threads = 0;

  double dt_s = 0.0;
  double dt_critical_s = 0.0;    ///< World::critical_time_step() after bonding, at the start
  int particles = 0;
  int active_particles = 0;
  int64_t contacts = 0;
  int64_t wall_contacts = 0;
  double max_overlap_m = 0.0;
  double kinetic_energy_J = 0.0;
  int64_t bonds_created = 0;
  int64_t bonds_intact = 0;
  int64_t bonds_broken = 0;
  int64_t bonds_broken_tension = 0;
  int64_t bonds_broken_shear = 0;
  int64_t bonds_broken_compression = 0;  ///< crushed (a compressive strength); in JSON when > 0
  int64_t neighbour_rebuilds = 0;   ///< by this run (a resumed run counts from its start)
  int64_t listed_pairs = 0;         ///< neighbour-list pairs at the end (World::listed_pairs())
  int64_t listed_wall_pairs = 0;    ///< line-wall candidates at the end
  /// Seconds of the step loop by part of World::step() (World::pass_seconds(); this run).
  double rebuild_time_s = 0.0, pair_forces_time_s = 0.0, integrate_time_s = 0.0,
         other_step_time_s = 0.0;
  std::vector<std::string> groups;  ///< group names in index order (the VTK group values)

  bool ok() const { return termination == RunTermination::kCompleted; }
  /// A few lines for a terminal: termination, steps, speed, dt, overlap, energy, bonds.
  std::string BriefReport() const;
  /// The content of summary.json (keys carry their units: simulated_time_s, dt_s, ...).
  nlohmann::ordered_json ToJson() const;
};

}  // namespace demcal::scene
