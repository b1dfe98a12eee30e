// A row of touching discs (a particle wall), the rule of the scene's [[particle_row]] entries and
// of the sandbox walls (experiments/shortening/sandbox_builder.h): centres p1 + k 2r u for
// k = 0 .. floor(|p2 - p1| / 2r), u the unit vector from p1 to p2 (p2 itself when the distance is
// a multiple of 2r; a relative 1e-9 forgives rounding). Lengths in m.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/vec2.h"

namespace demcal::scene {

/// Number of discs of the row (>= 1; 1 when p1 == p2). r must be > 0.
inline int64_t particle_row_count(const Vec2& p1, const Vec2& p2, double r) {
  return static_cast<int64_t>(std::floor(norm(p2 - p1) / (2.0 * r) * (1.0 + 1e-9))) + 1;
}

/// `count` centres p1 + k spacing u, k = 0 .. count - 1, u the unit vector from p1 to p2.
inline std::vector<Vec2> row_centres(const Vec2& p1, const Vec2& p2, double spacing, int64_t count) {
  const double length = norm(p2 - p1);
  const Vec2 u = length > 0.0 ? (p2 - p1) * (1.0 / length) : Vec2{};
  std::vector<Vec2> centres;
  centres.reserve(static_cast<std::size_t>(count));
  for (int64_t k = 0; k < count; ++k) centres.push_back(p1 + u * (spacing * static_cast<double>(k)));
  return centres;
}

/// The centres of the touching row, from p1 (spacing 2r). r must be > 0.
inline std::vector<Vec2> particle_row_centres(const Vec2& p1, const Vec2& p2, double r) {
  return row_centres(p1, p2, 2.0 * r, particle_row_count(p1, p2, r));
}

/// A row of `count` (>= 2) discs spread evenly from p1 to p2 (both ends included): spacing
/// |p2 - p1| / (count - 1), which may exceed 2r (a row with gaps, e.g. the paper's own 749 bottom
/// and 92 side particles over the sandbox's spans).
inline std::vector<Vec2> particle_row_centres_count(const Vec2& p1, const Vec2& p2, int64_t count) {
  return row_centres(p1, p2, count > 1 ? norm(p2 - p1) / static_cast<double>(count - 1) : 0.0, count);
}

}  // namespace demcal::scene
