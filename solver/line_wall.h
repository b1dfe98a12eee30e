// A rigid line wall: a segment p1-p2 that moves with a prescribed velocity (which a servo may
// change between steps). Particles touch it on either side; the closest point of the segment
// (possibly an end point) defines the contact normal. The contact law is that of the wall's
// material mixed with the particle's; the wall counts as a particle of infinite radius
// (R~ = 2 r for Hertz). The resultant force that the particles exert on the wall is summed
// every step in a fixed order.
#pragma once

#include <string>

#include "solver/vec2.h"

namespace demcal {

struct LineWall {
  std::string name;
  Vec2 p1, p2;     ///< end points [m]
  Vec2 velocity;   ///< [m/s]
  int material = 0;
  Vec2 force;      ///< resultant force exerted by the particles on the wall in the last step [N]
  Vec2 displacement;  ///< total displacement since the start [m]
};

/// Closest point of segment [a, b] to point p.
inline Vec2 closest_point_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  if (len2 <= 0.0) return a;
  double s = dot(p - a, ab) / len2;
  s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  return a + s * ab;
}

}  // namespace demcal
