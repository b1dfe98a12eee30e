#include "experiments/biaxial/box_walls.h"

#include <algorithm>

#include "solver/world.h"

namespace demcal::biaxial {

namespace {
constexpr int64_t kCandidateRefresh = 20;
}

std::vector<LineWall> make_box_walls(const BoxGeometry& b, double extension, int material) {
  const double e = extension;
  std::vector<LineWall> w(4);
  w[kLeft].name = "left";
  w[kLeft].p1 = {b.left, b.bottom - e};
  w[kLeft].p2 = {b.left, b.top + e};
  w[kRight].name = "right";
  w[kRight].p1 = {b.right, b.bottom - e};
  w[kRight].p2 = {b.right, b.top + e};
  w[kBottom].name = "bottom";
  w[kBottom].p1 = {b.left - e, b.bottom};
  w[kBottom].p2 = {b.right + e, b.bottom};
  w[kTop].name = "top";
  w[kTop].p1 = {b.left - e, b.top};
  w[kTop].p2 = {b.right + e, b.top};
  // One-sided, towards the box (line_wall.h): a small disc pressed through a wall by a force
  // chain is pushed back in, not out (seen with the sand paper's soft linear contacts at
  // 300 Pa, reports/sand). Until a centre crosses, the forces are bitwise a two-sided wall's.
  const Vec2 centre{0.5 * (b.left + b.right), 0.5 * (b.bottom + b.top)};
  for (LineWall& x : w) {
    x.material = material;
    x.side = side_of(x, centre);
  }
  return w;
}

BoxGeometry box_of(const World& world) {
  const auto& w = world.walls();
  return BoxGeometry{w[kLeft].p1.x, w[kRight].p1.x, w[kBottom].p1.y, w[kTop].p1.y};
}

Vec2 outward_normal(BoxSide side) {
  switch (side) {
    case kLeft: return {-1.0, 0.0};
    case kRight: return {1.0, 0.0};
    case kBottom: return {0.0, -1.0};
    case kTop: return {0.0, 1.0};
  }
  return {};
}

BoxStresses box_stresses(const World& world, double thickness, const std::array<double, 4>& lengths) {
  const auto& w = world.walls();
  BoxStresses s;
  for (int k = 0; k < 4; ++k)
    s.side[k] = dot(w[k].force, outward_normal(static_cast<BoxSide>(k))) / (lengths[k] * thickness);
  return s;
}

BoxStresses box_stresses(const World& world, double thickness) {
  const BoxGeometry b = box_of(world);
  return box_stresses(world, thickness, {b.height(), b.height(), b.width(), b.width()});
}

BoxServo::BoxServo(const ServoOptions& options)
    : options_(options),
      servos_{WallServo(options), WallServo(options), WallServo(options), WallServo(options)} {}

double BoxServo::max_velocity(double dt, double min_radius) const {
  return options_.max_velocity > 0.0 ? options_.max_velocity
                                     : options_.max_step_fraction * min_radius / dt;
}

void BoxServo::update(World& world, const std::array<bool, 4>& selected,
                      const std::array<double, 4>& target, double thickness, double dt) {
  if (min_radius_ < 0.0) {
    const auto& r = world.radii();
    min_radius_ = *std::min_element(r.begin(), r.end());
    max_radius_ = *std::max_element(r.begin(), r.end());
  }
  const BoxGeometry b = box_of(world);
  const std::array<double, 4> lengths =
      has_lengths_ ? lengths_ : std::array<double, 4>{b.height(), b.height(), b.width(), b.width()};
  const BoxStresses s = box_stresses(world, thickness, lengths);
  const bool refresh = calls_ % options_.stiffness_update_every == 0;
  // Candidates for the wall contacts: particles within one largest radius of the wall,
  // refreshed every kCandidateRefresh calls (a particle moves far less than that in between).
  const bool new_candidates = refresh && (calls_ == 0 || calls_ - candidates_call_ >= kCandidateRefresh);
  if (new_candidates) candidates_call_ = calls_;
  ++calls_;
  const double v_max = max_velocity(dt, min_radius_);
  for (int k = 0; k < 4; ++k) {
    if (!selected[k]) continue;
    const double area = lengths[k] * thickness;
    const Vec2 n = outward_normal(static_cast<BoxSide>(k));
    if (refresh) {
      if (new_candidates) candidates_[k] = particles_near_wall(world, k, max_radius_);
      const WallContacts c = wall_contacts(world, k, n, &candidates_[k]);
      servos_[k].set_stiffness(c.stiffness, area, dt);
      feed_forward_[k] = options_.velocity_feed_forward ? c.particle_velocity : 0.0;
    }
    double v = feed_forward_[k] + servos_[k].velocity(s.side[k], target[k], v_max);
    v = std::clamp(v, -v_max, v_max);
    world.walls()[k].velocity = n * v;
  }
}

void BoxServo::stop(World& world, const std::array<bool, 4>& selected) {
  for (int k = 0; k < 4; ++k)
    if (selected[k]) world.walls()[k].velocity = Vec2{};
}

}  // namespace demcal::biaxial
