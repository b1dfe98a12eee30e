// resolved_scene.json: the scene as the run understood it, written at the start of every run
// beside its results. Holds every key of the scene with the value used (defaults filled in),
// the unit of every numeric key, the particle id ranges of each particle entry, the groups in
// index order, and the derived time step.
#pragma once

#include <nlohmann/json.hpp>

#include "experiments/scene/scene_description.h"
#include "experiments/scene/scene_world.h"

namespace demcal::scene {

nlohmann::ordered_json resolved_scene_json(const SceneDescription& scene,
                                           const PreparedWorld& prepared);

}  // namespace demcal::scene
