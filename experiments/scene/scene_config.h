// Reading a scene file (TOML, format in docs/scene-format.md) into a SceneDescription.
//
// Strict: an unknown or unused key anywhere, a missing required key, a wrong type, a NaN or
// infinite number, a radius <= 0, an empty or malformed particle file, an unknown material or
// group name, both or neither of dt and dt_safety, a disc mass model without thickness ... each
// throws ConfigError naming the file, the key and its line. Checks that need the World (a bond
// rule that matches nothing, dt above max_dt_ratio x the critical step) are made by
// build_world() (scene_world.h), still before any step.
//
// Particle ids follow the order in which [[particles]], [[particle]] and [[particle_row]]
// entries appear in the file (their source lines), and within a file the order of its lines.
#pragma once

#include <filesystem>
#include <string_view>

#include "experiments/scene/scene_description.h"

namespace demcal::scene {

/// Reads and checks a scene file. Relative paths inside it resolve against its folder.
SceneDescription load_scene(const std::filesystem::path& scene_file);

/// The same from text; `scene_file` names it in messages and anchors its relative paths.
SceneDescription parse_scene(std::string_view toml_text, const std::filesystem::path& scene_file);

}  // namespace demcal::scene
