// checkpoint.bin of a run: a small header (magic "DEMCALRN", format version, fingerprint of the
// scene's World at step 0) followed by World::save_state(). The runner needs nothing else: its
// output schedule follows from the step count, and the breaks so far are in the World state.
//
// --resume rebuilds the World from the scene exactly as at the start (same bonds), checks the
// fingerprint, and loads the state; the run then continues bitwise identically.
#pragma once

#include <cstdint>
#include <filesystem>

#include "solver/world.h"

namespace demcal::scene {

/// Hash (FNV-1a) of what makes a World at step 0: particles, materials, groups, walls, options
/// that change the physics, bonds and dt. Not the thread count, stop conditions or outputs.
uint64_t world_fingerprint(const World& world);

/// Writes the checkpoint atomically. Throws std::runtime_error on I/O failure.
void write_checkpoint(const std::filesystem::path& file, const World& world, uint64_t fingerprint);

/// Loads a checkpoint into a freshly built world. Throws ConfigError when the file is missing,
/// is not a checkpoint, or belongs to another scene (fingerprint mismatch).
void read_checkpoint(const std::filesystem::path& file, World& world, uint64_t fingerprint);

}  // namespace demcal::scene
