// A group of particles: the unit of fixities, prescribed velocities and damping. Every
// particle belongs to exactly one group. A group whose particles are fixed in x and y and move
// with a prescribed velocity is a particle wall (as in the paper).
#pragma once

#include <cstdint>
#include <string>

#include "solver/material.h"
#include "solver/vec2.h"

namespace demcal {

enum FixFlags : uint8_t {
  kFixX = 1,
  kFixY = 2,
  kFixSpin = 4,
};

struct Group {
  std::string name;
  uint8_t fix = 0;          ///< FixFlags
  Vec2 velocity;            ///< prescribed velocity [m/s] of the fixed components
  double spin = 0.0;        ///< prescribed angular velocity [rad/s] when spin is fixed
  bool damping_override = false;  ///< true: use the damping below instead of the materials'
  DampingType damping = DampingType::kNone;
  double damping_coefficient = 0.0;  ///< [-]
  /// > 0: particles of groups with the same class never touch each other (the overlapping
  /// discs of a membrane); their contacts with other particles and walls are unaffected.
  /// 0 (default): no exclusion. Applied when the neighbour list is built (no cost per step).
  int no_contact_class = 0;
};

}  // namespace demcal
