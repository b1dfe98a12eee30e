// SceneDescription: everything a scene file says, resolved and checked, ready for the runner.
// It holds the demcal::WorldSetup (particles in id order, materials, groups, walls, options),
// the optional bond rule and the run controls (time step, stop conditions, outputs).
//
// Made by load_scene() (scene_config.h); run by run_scene() (scene_runner.h). Paths are already
// resolved against the scene file's folder. A description is plain data: tests may build or
// change one directly.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/world.h"

namespace demcal::scene {

/// Where a key of the scene file is, for errors that can only be found once the World exists.
struct KeyLocation {
  std::string key;  ///< dotted key path, e.g. "simulation.dt"
  int line = 0;     ///< 1-based line in the scene file; 0 = unknown
};

struct TimeStepControl {
  double dt = 0.0;            ///< [s] fixed time step; 0 = use dt_safety
  double dt_safety = 0.0;     ///< [-] dt = dt_safety x World::critical_time_step(); 0 = use dt
  double max_dt_ratio = 2.0;  ///< [-] dt above max_dt_ratio x the critical estimate is an error
  KeyLocation location;       ///< the dt or dt_safety key
};

/// The run ends at the first step where any of the set conditions holds.
struct StopControl {
  int64_t steps = -1;         ///< total step count; -1 = no limit
  double end_time = -1.0;     ///< [s] stop at the first step with time >= end_time; < 0 = none
  std::string group;          ///< when not empty: stop when this group's mean displacement
  double displacement = 0.0;  ///<   magnitude from its initial positions reaches this [m]
  bool any() const { return steps >= 0 || end_time >= 0.0 || !group.empty(); }
};

struct OutputControl {
  std::filesystem::path dir;      ///< output folder (resolved against the scene folder)
  int64_t every = 100;            ///< steps between time-series rows [-]
  int64_t snapshot_every = 100;   ///< steps between particle snapshots; 0 = first and last only
  bool vtk = true;                ///< also write VTK snapshots and particles.pvd
  int64_t checkpoint_every = 0;   ///< steps between checkpoints; 0 = only at the end
};

/// A block of consecutive particle ids and the scene entry that made it.
struct ParticleSource {
  std::string key;   ///< e.g. "particles[0]", "particle[3]", "particle_row[1]"
  int line = 0;      ///< line of the entry in the scene file
  int first_id = 0;  ///< id of its first particle
  int count = 0;     ///< number of particles
  std::string file;  ///< particle file (resolved), for [[particles]] entries
};

struct SceneDescription {
  std::filesystem::path scene_file;  ///< the TOML file, as given
  WorldSetup setup;                  ///< particles in id order, options, materials, groups, walls
  std::optional<BondRule> bonds;     ///< bonds created once, before the first step
  KeyLocation bonds_location;        ///< the [bonds] table
  TimeStepControl time_step;
  StopControl stop;
  OutputControl output;
  std::vector<ParticleSource> sources;  ///< in id order
  nlohmann::ordered_json resolved;      ///< every key with its value used (defaults filled in)
  nlohmann::ordered_json units;         ///< unit of each numeric key ("material.density": ...)

  /// Checks what load_scene() guarantees (for descriptions built or edited by hand).
  bool IsValid(std::string* error) const;
};

}  // namespace demcal::scene
