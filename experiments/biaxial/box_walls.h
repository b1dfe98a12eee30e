// The four rigid line walls of a rectangular specimen, their stresses and their servo.
//
// Used by the specimen preparation (isotropic compaction) and by the biaxial test
// (confinement, then lateral servo while the platens load). The walls are the first four
// line walls of a World, in the order left, right, bottom, top. The inner box is the
// rectangle between the wall lines; each wall is longer than its side of the box by
// `extension` at both ends, so that the walls cross like '#' and the corners never open
// while the walls move (lateral walls move out as the specimen dilates; platens move in).
//
// Stresses are compression positive, from the force that the particles exert on the wall:
//   sigma_left = -F_x / (H t),  sigma_right = F_x / (H t),
//   sigma_bottom = -F_y / (W t), sigma_top = F_y / (W t),
// with W, H the current box width and height [m] and t the stress thickness [m].
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "experiments/biaxial/servo.h"
#include "solver/line_wall.h"

namespace demcal {
class World;
}

namespace demcal::biaxial {

enum BoxSide { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };

/// The inner box [m]: positions of the wall lines.
struct BoxGeometry {
  double left = 0.0, right = 0.0, bottom = 0.0, top = 0.0;  ///< [m]
  double width() const { return right - left; }
  double height() const { return top - bottom; }
  double area() const { return width() * height(); }
  bool operator==(const BoxGeometry&) const = default;
};

/// Four walls (left, right, bottom, top) of material `material`, each `extension` [m] longer
/// than its side at both ends.
std::vector<LineWall> make_box_walls(const BoxGeometry& box, double extension, int material);

/// The box of the first four walls of `world`.
BoxGeometry box_of(const World& world);

/// Wall stresses [Pa] from the last step's wall forces, compression positive.
struct BoxStresses {
  std::array<double, 4> side{};  ///< by BoxSide
  double sigma_x() const { return 0.5 * (side[kLeft] + side[kRight]); }
  double sigma_y() const { return 0.5 * (side[kBottom] + side[kTop]); }
};
BoxStresses box_stresses(const World& world, double thickness);
/// The same with given side lengths [m] by BoxSide instead of the box's (the membrane test:
/// the platens' loaded length is the mean width between the membranes, membrane.h).
BoxStresses box_stresses(const World& world, double thickness, const std::array<double, 4>& lengths);

/// Outward unit normal of a side.
Vec2 outward_normal(BoxSide side);

/// Servo of the walls of a box: each selected wall gets its own WallServo on its own stress.
class BoxServo {
 public:
  BoxServo() = default;
  explicit BoxServo(const ServoOptions& options);

  /// Sets the velocities of the selected walls for the next step from the last step's forces.
  /// target[side] [Pa]; thickness t [m]; the gain is refreshed every
  /// options.stiffness_update_every calls (and on the first). Unselected walls are untouched.
  void update(World& world, const std::array<bool, 4>& selected,
              const std::array<double, 4>& target, double thickness, double dt);
  /// Stops every selected wall (velocity 0).
  static void stop(World& world, const std::array<bool, 4>& selected);
  /// Forces a gain refresh at the next update (after a change of dt or of the phase).
  void refresh() { calls_ = 0; }
  /// Side lengths [m] by BoxSide for the stresses and areas of the following updates, instead
  /// of the box's (the membrane test's platens: the mean width between the membranes).
  void set_side_lengths(const std::array<double, 4>& lengths) { lengths_ = lengths; has_lengths_ = true; }
  /// The clamp in use [m/s] for a time step dt and smallest radius r_min.
  double max_velocity(double dt, double min_radius) const;
  const WallServo& servo(BoxSide side) const { return servos_[side]; }

 private:
  ServoOptions options_;
  std::array<WallServo, 4> servos_;
  std::array<double, 4> feed_forward_{};  // [m/s]
  std::array<std::vector<int>, 4> candidates_;  // particle ids near each wall
  int64_t calls_ = 0, candidates_call_ = 0;
  double min_radius_ = -1.0, max_radius_ = 0.0;
  std::array<double, 4> lengths_{};
  bool has_lengths_ = false;
};

}  // namespace demcal::biaxial
