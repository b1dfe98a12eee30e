// A rigid line wall: a segment p1-p2 that moves with a prescribed velocity (which a servo may
// change between steps). Particles touch it on either side (side = 0, the default); the
// closest point of the segment (possibly an end point) defines the contact normal.
// A one-sided wall (side = +1 or -1) keeps its particles on one side: a particle whose centre
// has crossed the line within the segment's span (a small, soft disc pressed through it by a
// force chain) is pushed back along the wall's normal with overlap r + its distance beyond the
// line, instead of being pushed out on the far side. On the allowed side the contact is
// computed exactly as for a two-sided wall (same arithmetic, so results are bitwise those of
// a two-sided wall until a centre crosses). The contact law is that of the wall's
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
  /// 0: two-sided; +1: the particles belong where cross(p2 - p1, x - p1) > 0 (left of p1->p2),
  /// -1: where it is < 0 (see the file comment).
  int side = 0;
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

/// The side (+1 or -1) of the line through w's end points on which `x` lies (0 on the line).
inline int side_of(const LineWall& w, const Vec2& x) {
  const double c = cross(w.p2 - w.p1, x - w.p1);
  return c > 0.0 ? 1 : (c < 0.0 ? -1 : 0);
}

/// For a one-sided wall: whether the centre `x` lies on the line or beyond it (on the side
/// opposite to w.side) within the segment's span; false for a two-sided wall.
inline bool crossed_wall(const LineWall& w, const Vec2& x) {
  if (w.side == 0) return false;
  const Vec2 ab = w.p2 - w.p1;
  const double c = cross(ab, x - w.p1);
  if (w.side > 0 ? c > 0.0 : c < 0.0) return false;
  const double s = dot(x - w.p1, ab);
  return s > 0.0 && s < dot(ab, ab);
}

/// The unit normal of a one-sided wall, pointing to its particles' side.
inline Vec2 allowed_normal(const LineWall& w) {
  const Vec2 ab = w.p2 - w.p1;
  const Vec2 n = perp(ab) * (1.0 / norm(ab));  // left of p1->p2
  return w.side > 0 ? n : -1.0 * n;
}

}  // namespace demcal
