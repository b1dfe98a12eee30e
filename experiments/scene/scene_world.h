// Building the World of a scene: the World, its bonds and its time step, together with the
// input checks that need them. Used by the runner at the start and again on --resume (the same
// description always gives the same World and bonds, which a checkpoint relies on).
#pragma once

#include <cstdint>

#include "experiments/scene/scene_description.h"
#include "solver/world.h"

namespace demcal::scene {

struct PreparedWorld {
  World world;
  int64_t bonds_created = 0;
  double dt = 0.0;           ///< [s] the time step set on the world
  double dt_critical = 0.0;  ///< [s] World::critical_time_step() after bonding, before any step
};

/// Builds the World, creates the bonds and sets the time step. `threads` >= 0 overrides
/// simulation.threads (0 = the OpenMP default). Throws ConfigError, naming the scene file and
/// key, when the World rejects the set-up, when the bond rule matches no pair, or when dt is
/// above max_dt_ratio x the critical estimate (both numbers in the message).
PreparedWorld build_world(const SceneDescription& scene, int threads = -1);

}  // namespace demcal::scene
