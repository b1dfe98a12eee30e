#include "experiments/biaxial/membrane.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "solver/group.h"
#include "solver/world.h"

namespace demcal::biaxial {

bool MembraneOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(radius_factor > 0.0 && std::isfinite(radius_factor)))
    return fail("membrane radius_factor must be > 0 [-]");
  if (!(spacing_factor > 0.0 && spacing_factor <= 2.0))
    return fail("membrane spacing_factor must be in (0, 2] [-] (2: touching discs; beyond, "
                "specimen discs pass through the gaps)");
  if (!(stiffness_factor >= 0.0 && std::isfinite(stiffness_factor)))
    return fail("membrane stiffness_factor must be >= 0 [-]");
  if (clamp_ends && anchor_ends)
    return fail("membrane ends are either clamped or anchored, not both (clamp_ends, anchor_ends)");
  return true;
}

Membrane Membrane::add_to(WorldSetup& setup, const BoxGeometry& box, double max_radius,
                          const MembraneOptions& o, int material, int group_free, int group_bottom,
                          int group_top) {
  std::string problem;
  if (!o.IsValid(&problem)) throw std::invalid_argument(problem);
  Membrane m;
  m.radius_ = o.radius_factor * max_radius;
  m.stiffness_factor_ = o.stiffness_factor;
  m.group_bottom_ = group_bottom;
  m.group_top_ = group_top;
  const double r = m.radius_;
  const double span = box.height() - 2.0 * r;  // between the end centres
  const int segments = static_cast<int>(std::lround(span / (o.spacing_factor * r)));
  if (!(span > 0.0) || segments < 2)
    throw std::invalid_argument("the specimen is too short for a membrane of discs of radius " +
                                std::to_string(r) + " m");
  const double spacing = span / segments;
  const std::array<double, 2> x = {box.left - r, box.right + r};
  for (int side = 0; side < 2; ++side) {
    for (int k = 0; k <= segments; ++k) {
      ParticleInit q;
      q.position = Vec2{x[side], box.bottom + r + k * spacing};
      q.radius = r;
      q.material = material;
      q.group = k == 0 ? group_bottom : (k == segments ? group_top : group_free);
      m.chain_[side].push_back(static_cast<int>(setup.particles.size()));
      setup.particles.push_back(q);
    }
  }
  return m;
}

void Membrane::apply(World& world, double pressure, double thickness) const {
  const std::vector<Vec2>& pos = world.positions();
  const double pt = pressure * thickness;          // [N/m]
  const double k = stiffness_factor_ * pt;          // [N/m]
  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& c = chain_[side];
    const int n = static_cast<int>(c.size());
    // Inward normal of a chord d (bottom to top): left side (d.y, -d.x), right (-d.y, d.x).
    const double turn = side == 0 ? 1.0 : -1.0;
    auto inward = [&](const Vec2& d) { return Vec2{turn * d.y, -turn * d.x}; };
    // Rest length: the chord over the links (free ends), or with clamped ends the chain's own
    // length over the links: the chain bulges between fixed ends, and springs at the chord's
    // rest length would add a membrane tension, a confinement of their own at the clamps.
    double length = 0.0;
    if (clamped_) {
      for (int i = 1; i < n; ++i) {
        const Vec2 d = pos[c[i]] - pos[c[i - 1]];
        length += std::sqrt(dot(d, d));
      }
    } else {
      const Vec2 chord = pos[c.back()] - pos[c.front()];
      length = std::sqrt(dot(chord, chord));
    }
    const double rest = length / (n - 1);
    for (int i = 0; i < n; ++i) {
      const Vec2 before = pos[c[std::max(i - 1, 0)]];
      const Vec2 after = pos[c[std::min(i + 1, n - 1)]];
      Vec2 f = inward(after - before) * (0.5 * pt);
      if (i == 0 || i == n - 1) {
        const Vec2 d = after - before;
        const double len = std::sqrt(dot(d, d));
        if (len > 0.0) f += inward(d) * (pt * radius_ / len);
      }
      // Chain springs to both neighbours (tension positive pulls i towards the neighbour).
      for (int j : {i - 1, i + 1}) {
        if (j < 0 || j >= n) continue;
        const Vec2 d = pos[c[j]] - pos[c[i]];
        const double len = std::sqrt(dot(d, d));
        if (len > 0.0) f += d * (k * (len - rest) / len);
      }
      // Anchored ends: the mean x of each platen's two end discs is tied to where it was at the
      // start of the loading by a spring of stiffness k, half of its force on each disc.
      if (anchored_ && (i == 0 || i == n - 1)) {
        const int end = i == 0 ? 0 : 1;
        const int l = end == 0 ? chain_[0].front() : chain_[0].back();
        const int r = end == 0 ? chain_[1].front() : chain_[1].back();
        f.x -= 0.5 * k * (0.5 * (pos[l].x + pos[r].x) - anchor_x_[end]);
      }
      world.set_external_force(c[i], f);
    }
  }
}

double Membrane::spring_critical_time_step(const World& world, double pressure, double thickness) const {
  const double k = stiffness_factor_ * pressure * thickness;
  if (!(k > 0.0)) return std::numeric_limits<double>::infinity();
  double m = std::numeric_limits<double>::infinity();
  for (const auto& c : chain_)
    for (int id : c) m = std::min(m, world.masses()[id]);
  return std::sqrt(m / (2.0 * k));
}

void Membrane::follow_platens(World& world, double bottom_velocity, double top_velocity) const {
  world.groups()[group_bottom_].velocity = Vec2{0.0, bottom_velocity};
  world.groups()[group_top_].velocity = Vec2{0.0, top_velocity};
}

void Membrane::anchor_ends(const World& world) {
  const std::vector<Vec2>& pos = world.positions();
  anchor_x_ = {0.5 * (pos[chain_[0].front()].x + pos[chain_[1].front()].x),
               0.5 * (pos[chain_[0].back()].x + pos[chain_[1].back()].x)};
  anchored_ = true;
}

void Membrane::clamp_ends(World& world) {
  world.set_group_fix(group_bottom_, kFixX | kFixY);
  world.set_group_fix(group_top_, kFixX | kFixY);
  world.groups()[group_bottom_].velocity.x = 0.0;
  world.groups()[group_top_].velocity.x = 0.0;
  clamped_ = true;
}

Membrane::Measure Membrane::measure(const World& world, double platen_gap, double thickness) const {
  const std::vector<Vec2>& pos = world.positions();
  const std::vector<Vec2>& force = world.contact_forces();
  Measure m;
  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& c = chain_[side];
    const int n = static_cast<int>(c.size());
    double fx = 0.0;
    double height = platen_gap;
    if (!clamped_) {
      for (int id : c) fx += force[id].x;
    } else {
      // Inner discs 1 .. n-2; their pressure's x-resultant is p t sum (y_{i+1} - y_{i-1}) / 2.
      for (int i = 1; i + 1 < n; ++i) fx += force[c[i]].x;
      height = 0.5 * (pos[c[n - 1]].y + pos[c[n - 2]].y - pos[c[1]].y - pos[c[0]].y);
    }
    // The specimen pushes the left chain towards -x, the right one towards +x.
    m.sigma[side] = (side == 0 ? -fx : fx) / (height * thickness);
  }
  // Shoelace over left chain bottom to top, then right chain top to bottom.
  double twice_area = 0.0;
  std::vector<Vec2> ring;
  for (int id : chain_[0]) ring.push_back(pos[id]);
  for (auto it = chain_[1].rbegin(); it != chain_[1].rend(); ++it) ring.push_back(pos[*it]);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    twice_area += a.x * b.y - b.x * a.y;
  }
  const double area = 0.5 * std::abs(twice_area);
  const double h = 0.5 * (pos[chain_[0].back()].y + pos[chain_[1].back()].y) -
                   0.5 * (pos[chain_[0].front()].y + pos[chain_[1].front()].y);
  m.width = h > 0.0 ? area / h - 2.0 * radius_ : 0.0;
  m.bottom_width = pos[chain_[1].front()].x - pos[chain_[0].front()].x - 2.0 * radius_;
  m.top_width = pos[chain_[1].back()].x - pos[chain_[0].back()].x - 2.0 * radius_;
  return m;
}

bool Membrane::contains(const World& world, int specimen_particles, double bottom, double top,
                        std::string* message) const {
  const std::vector<Vec2>& pos = world.positions();
  // x of a chain at height y: linear between the two discs around y (the chains stay
  // monotonic in y: the ends are pinned to the platens, the springs keep the order).
  auto chain_x = [&](int side, double y) {
    const std::vector<int>& c = chain_[side];
    if (y <= pos[c.front()].y) return pos[c.front()].x;
    for (std::size_t k = 1; k < c.size(); ++k) {
      const Vec2 a = pos[c[k - 1]], b = pos[c[k]];
      if (y <= b.y) return b.y > a.y ? a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y) : b.x;
    }
    return pos[c.back()].x;
  };
  for (int id = 0; id < specimen_particles; ++id) {
    if (!world.active(id)) continue;
    const Vec2 p = pos[id];
    // The platens are one-sided walls (box_walls.cpp): a centre pressed up to one radius
    // beyond a platen is still held, and pushed back.
    const double r = world.radii()[id];
    const bool inside =
        p.y > bottom - r && p.y < top + r && p.x > chain_x(0, p.y) && p.x < chain_x(1, p.y);
    if (!inside) {
      if (message) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "specimen particle %d at (%.6g, %.6g) m is outside the membrane: the "
                      "membrane leaked (%s)",
                      id, p.x, p.y,
                      clamped_ || anchored_
                          ? "try a larger radius_factor"
                          : "with free ends the specimen can drift sideways along the platens "
                            "after a shear band, docs/biaxial.md; try --membrane-ends anchored");
        *message = buf;
      }
      return false;
    }
  }
  return true;
}

}  // namespace demcal::biaxial
