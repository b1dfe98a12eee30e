#include "experiments/lab/lab_world.h"

#include <algorithm>
#include <limits>

namespace demcal::lab {

World make_lab_world(const DemMaterial& material, const std::vector<biaxial::SpecimenParticle>& particles,
                     std::vector<LineWall> walls, double stress_thickness, const LabWorldOptions& o,
                     LabWorldInfo* info) {
  WorldSetup setup;
  setup.options.mass_model = material.mass_model;
  setup.options.thickness = material.mass_model == MassModel::kDisc ? material.thickness : 0.0;
  setup.options.threads = o.threads;
  setup.options.energy_growth_factor = o.energy_growth_factor;
  setup.options.lost_particles = LostParticlePolicy::kRemove;
  Material wall = material.contact_material(o.wall_friction);
  wall.name = "platen";
  setup.materials = {material.contact_material(0.0), wall};
  setup.particles.reserve(particles.size());
  for (const biaxial::SpecimenParticle& p : particles) {
    ParticleInit q;
    q.position = p.position;
    q.velocity = p.velocity;
    q.omega = p.omega;
    q.radius = p.radius;
    setup.particles.push_back(q);
  }
  setup.walls = std::move(walls);
  World world(std::move(setup));
  BondRule rule;
  rule.gap_tolerance = material.bond_gap_tolerance;
  rule.parameters = material.bond_parameters(stress_thickness);
  const int64_t bonds = material.bonded ? world.create_bonds(rule) : 0;
  world.set_friction(0, material.friction);
  const int removed = bonds > 0 ? world.remove_particles(detached_particles(world)) : 0;
  if (info) *info = LabWorldInfo{bonds, removed};
  return world;
}

std::vector<int> detached_particles(const World& world) {
  const int n = world.num_particles();
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const Bond& b : world.bonds()) {
    if (!b.intact) continue;
    const int a = root(b.i), c = root(b.j);
    if (a != c) parent[std::max(a, c)] = std::min(a, c);  // the smaller id is the root
  }
  std::vector<int> size(n, 0);
  for (int i = 0; i < n; ++i)
    if (world.active(i)) ++size[root(i)];
  int best = -1;
  for (int i = 0; i < n; ++i)
    if (size[i] > 1 && (best < 0 || size[i] > size[best])) best = i;
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (world.active(i) && (best < 0 || root(i) != best)) out.push_back(i);
  return out;
}

Extent active_extent(const World& world) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Extent e{inf, -inf, inf, -inf};
  const auto& p = world.positions();
  const auto& r = world.radii();
  for (int i = 0; i < world.num_particles(); ++i) {
    if (!world.active(i)) continue;
    e.left = std::min(e.left, p[i].x - r[i]);
    e.right = std::max(e.right, p[i].x + r[i]);
    e.bottom = std::min(e.bottom, p[i].y - r[i]);
    e.top = std::max(e.top, p[i].y + r[i]);
  }
  return e;
}

Curve breaks_table(const World& world, std::size_t from) {
  Curve c;
  c.columns = {"step[-]", "x[m]", "y[m]", "mode[-]"};
  const auto& breaks = world.bond_breaks();
  for (std::size_t k = from; k < breaks.size(); ++k) {
    const BondBreak& b = breaks[k];
    c.rows.push_back({static_cast<double>(b.step), b.position.x, b.position.y,
                      static_cast<double>(static_cast<int>(b.mode))});
  }
  return c;
}

Curve particles_table(const World& world) {
  Curve c;
  c.columns = {"x[m]", "y[m]", "radius[m]"};
  const auto& pos = world.positions();
  const auto& r = world.radii();
  for (int i = 0; i < world.num_particles(); ++i)
    if (world.active(i)) c.rows.push_back({pos[i].x, pos[i].y, r[i]});
  return c;
}

void count_breaks(const World& world, std::size_t& seen, int64_t& tension, int64_t& shear) {
  const auto& breaks = world.bond_breaks();
  // A crushed bond (compression) counts with the shear failures here (the lab tables' two columns).
  for (; seen < breaks.size(); ++seen) (breaks[seen].mode == BreakMode::kTension ? tension : shear) += 1;
}

Extent particle_extent(const std::vector<biaxial::SpecimenParticle>& particles) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Extent e{inf, -inf, inf, -inf};
  for (const biaxial::SpecimenParticle& p : particles) {
    e.left = std::min(e.left, p.position.x - p.radius);
    e.right = std::max(e.right, p.position.x + p.radius);
    e.bottom = std::min(e.bottom, p.position.y - p.radius);
    e.top = std::max(e.top, p.position.y + p.radius);
  }
  return e;
}

}  // namespace demcal::lab
