// Readers of particle files: one particle per line or row, in one of three formats.
//
//   csv      comma-separated with a header naming the columns x, y, r (required) and vx, vy,
//            omega, group, colour (optional). A header may carry units in brackets, so the
//            particles_<step>.csv files that a run writes can be read back ("x[m]" is "x");
//            the columns id and type are ignored; any other column is an error.
//   xyr      whitespace-separated `x y r [colour]`: the format of the Li et al. 2022 data.
//   columns  whitespace-separated, with the column names given by the scene (`columns`), from
//            x, y, r, vx, vy, omega, colour, group; "skip", "id" and "type" columns are ignored.
// In the whitespace formats blank lines and lines starting with '#' are skipped.
//
// Units: file values are converted to SI by
//   x = scale x_file + offset.x,  y = scale y_file + offset.y,  r = scale r_file,
//   (vx, vy) = scale (vx_file, vy_file),  omega = omega_file,
// so scale = 1000 reads kilometres. Failure: ConfigError naming the file and the line (an empty
// file, a missing or malformed value, a radius <= 0, a non-finite number).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/vec2.h"

namespace demcal::scene {

enum class ParticleFileFormat { kCsv, kXyr, kColumns };
const char* to_string(ParticleFileFormat f);

struct ParticleFileOptions {
  std::filesystem::path file;                      ///< path as opened (already resolved)
  ParticleFileFormat format = ParticleFileFormat::kCsv;
  std::vector<std::string> columns;                ///< column names of the "columns" format
  double scale = 1.0;                              ///< [m per file unit] of lengths and speeds
  Vec2 offset;                                     ///< [m] added to the scaled centres
  int default_colour = 0;                          ///< colour of particles without a column

  /// False with a message when the options cannot describe a file (e.g. columns without x).
  bool IsValid(std::string* error) const;
};

/// One particle as read from a file, in SI units.
struct ParticleRecord {
  Vec2 position;       ///< [m]
  Vec2 velocity;       ///< [m/s]
  double omega = 0.0;  ///< [rad/s]
  double radius = 0.0; ///< [m]
  int colour = 0;
  std::string group;   ///< from a group column; empty when the file has none
  int line = 0;        ///< line of the file it came from (1-based)
};

/// Reads every particle of the file. Throws ConfigError (file, column, line) on any problem,
/// including a file with no particle.
std::vector<ParticleRecord> read_particle_file(const ParticleFileOptions& options);

}  // namespace demcal::scene
