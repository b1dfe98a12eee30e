// The neighbour-list rebuild (World::rebuild(), parallel over fixed blocks of particles) gives
// the same lists at any thread count, and the lists hold every contact.
//
// The scene exercises every input of a rebuild: intact and broken bonds (bonded partners stay
// listed however far apart), line walls (a fixed floor, a moving wall, a slanted one), and
// inactive particles, both removed by the caller and removed on leaving the domain (policy
// kRemove). It has more than six blocks of particles, so blocks are split over threads in
// different ways at 1, 2 and 3 threads (3 does not divide the block count).
#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "solver/line_wall.h"

namespace demcal {
namespace {

using testing::bitwise_equal;
using testing::hertz_material;
using testing::lattice_block;
using testing::same_breaks;
using testing::step_ok;
using testing::Uniform;

constexpr int kSteps = 240;
constexpr double kDt = 2.0e-4;  // [s], about 0.2 of the critical step estimate
constexpr int kBlock = 40 * 25;  // bonded grains (ids 0 ..)
constexpr int kRain = 44 * 50;   // loose grains falling onto the block (ids after the block)
constexpr int kEscapers = 60;    // grains shot out of the domain (removed on leaving)

WorldSetup rebuild_scene(int threads) {
  WorldSetup s;
  s.options.threads = threads;
  s.options.gravity = {0.0, -9.8};
  s.options.auto_domain = false;
  s.options.domain = Box{{-3.0, -3.0}, {60.0, 80.0}};
  s.options.lost_particles = LostParticlePolicy::kRemove;
  Material rock = hertz_material(0.4, 1.0e8, 0.25, 2500.0);
  rock.name = "rock";
  rock.damping = DampingType::kLocal;
  rock.damping_coefficient = 0.2;
  Material loose = hertz_material(0.3, 1.0e8, 0.25, 2500.0);
  loose.name = "loose";
  loose.restitution = 0.7;
  s.materials = {rock, loose};
  s.groups = {testing::group("rock"), testing::group("loose")};
  Uniform u(2718);
  // Bonded block, 40 x 25 grains on a 1.0 m lattice, and loose grains falling onto it.
  s.particles = lattice_block(40, 25, 1.0, {2.0, 0.5}, 0.47, 0.5, 0.0, 0.0, u, 0, 0);
  // (The block's top row is at y = 21.3 m; the rain starts about 0.1 m above it.)
  auto rain = lattice_block(44, 50, 1.15, {1.0, 22.4}, 0.4, 0.5, 3.0, 2.0, u, 1, 1);
  for (ParticleInit& p : rain) p.velocity.y -= 5.0;
  s.particles.insert(s.particles.end(), rain.begin(), rain.end());
  // A column of grains near the left edge of the domain, shot out of it.
  for (int k = 0; k < kEscapers; ++k)
    s.particles.push_back(
        testing::particle({-2.7, 2.0 + 1.0 * k}, 0.45, {-20.0 - 0.1 * k, 0.0}, 1, 1));
  LineWall floor, right, slope;
  floor.name = "floor";
  floor.p1 = {-2.5, 0.0};
  floor.p2 = {58.0, 0.0};
  right.name = "right";
  right.p1 = {53.0, -1.0};
  right.p2 = {53.0, 70.0};
  right.velocity = {-1.5, 0.0};
  slope.name = "slope";
  slope.p1 = {44.0, 0.0};
  slope.p2 = {53.0, 9.0};
  s.walls = {floor, right, slope};
  return s;
}

BondRule block_bonds() {
  BondRule rule;
  rule.groups = {0};
  rule.gap_tolerance = 0.061;
  rule.parameters.length = BondLength::kBondingDistance;
  rule.parameters.youngs_modulus = 1.0e8;
  rule.parameters.shear_modulus = 1.0e8;
  rule.parameters.tensile_strength = 3.0e5;
  rule.parameters.shear_strength = 3.0e5;
  return rule;
}

// Ids removed by the caller at step 80: every 13th grain of the block, every 7th loose grain.
std::vector<int> removed_ids() {
  std::vector<int> ids;
  for (int id = 0; id < kBlock; id += 13) ids.push_back(id);
  for (int id = kBlock; id < kBlock + kRain; id += 7) ids.push_back(id);
  return ids;
}

// Runs the scene; at step 80 removed_ids() are removed and the friction of the loose grains
// changes (which refreshes the pair constants at the next rebuild).
World run_scene(int threads) {
  World w(rebuild_scene(threads));
  REQUIRE(w.create_bonds(block_bonds()) > 1500);
  w.set_time_step(kDt);
  for (int k = 0; k < kSteps; ++k) {
    if (k == 80) {
      const std::vector<int> ids = removed_ids();
      REQUIRE(w.remove_particles(ids) == static_cast<int>(ids.size()));
      w.set_friction(1, 0.5);
    }
    step_ok(w);
  }
  return w;
}

bool same_contacts(const std::vector<ContactView>& a, const std::vector<ContactView>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].i != b[k].i || a[k].j != b[k].j || a[k].bonded != b[k].bonded ||
        std::memcmp(&a[k].normal, &b[k].normal, sizeof(Vec2)) != 0 ||
        std::memcmp(&a[k].force_on_i, &b[k].force_on_i, sizeof(Vec2)) != 0 ||
        std::memcmp(&a[k].overlap, &b[k].overlap, sizeof(double)) != 0)
      return false;
  return true;
}

// Everything a rebuild feeds: the state, the contact list with its forces, and the measures
// computed from the list.
void require_identical(const World& a, const World& b) {
  REQUIRE(a.step_count() == b.step_count());
  CHECK(a.rebuild_count() == b.rebuild_count());
  CHECK(a.num_active() == b.num_active());
  CHECK(bitwise_equal(a.positions(), b.positions()));
  CHECK(bitwise_equal(a.velocities(), b.velocities()));
  CHECK(bitwise_equal(a.spins(), b.spins()));
  CHECK(bitwise_equal(a.contact_forces(), b.contact_forces()));
  CHECK(same_breaks(a.bond_breaks(), b.bond_breaks()));
  CHECK(a.bonds_intact() == b.bonds_intact());
  CHECK(same_contacts(a.contacts(), b.contacts()));
  const ContactStats sa = a.contact_stats(), sb = b.contact_stats();
  CHECK(sa.contacts == sb.contacts);
  CHECK(sa.wall_contacts == sb.wall_contacts);
  CHECK(std::memcmp(&sa.max_overlap, &sb.max_overlap, sizeof(double)) == 0);
  const EnergyBreakdown ea = a.energy(), eb = b.energy();
  CHECK(std::memcmp(&ea, &eb, sizeof(EnergyBreakdown)) == 0);
  for (std::size_t k = 0; k < a.walls().size(); ++k)
    CHECK(std::memcmp(&a.walls()[k].force, &b.walls()[k].force, sizeof(Vec2)) == 0);
}

}  // namespace

TEST_CASE("Rebuilds with bonds, walls and removed particles are identical at 1, 2 and 3 threads",
          "[physics]") {
  World one = run_scene(1);
  INFO("particles " << one.num_particles() << ", active " << one.num_active() << ", bonds "
                    << one.bonds().size() << " (intact " << one.bonds_intact() << "), builds "
                    << one.rebuild_count());
  REQUIRE(one.num_particles() > 6 * 512);
  // The scene did what it is meant to exercise: removed and escaped grains, bonds dropped
  // with them, several builds, wall contacts.
  const int removed = static_cast<int>(removed_ids().size());
  CHECK(one.num_active() < one.num_particles() - removed);
  CHECK(one.bonds_intact() < static_cast<int64_t>(one.bonds().size()));
  CHECK(one.rebuild_count() > 5);
  CHECK(one.contact_stats().wall_contacts > 0);
  World two = run_scene(2);
  World three = run_scene(3);
  REQUIRE(two.threads() == 2);
  REQUIRE(three.threads() == 3);
  {
    INFO("1 thread vs 2 threads");
    require_identical(one, two);
  }
  {
    INFO("1 thread vs 3 threads");
    require_identical(one, three);
  }
  // A rebuild outside step(): a friction change makes the critical step estimate build the
  // list afresh; the list and its (reset) forces are again the same.
  double dt[3];
  World* worlds[3] = {&one, &two, &three};
  for (int k = 0; k < 3; ++k) {
    const int64_t builds = worlds[k]->rebuild_count();
    worlds[k]->set_friction(0, 0.45);
    dt[k] = worlds[k]->critical_time_step();
    CHECK(worlds[k]->rebuild_count() == builds + 1);
  }
  CHECK(std::memcmp(&dt[0], &dt[1], sizeof(double)) == 0);
  CHECK(std::memcmp(&dt[0], &dt[2], sizeof(double)) == 0);
  CHECK(same_contacts(one.contacts(), two.contacts()));
  CHECK(same_contacts(one.contacts(), three.contacts()));
}

TEST_CASE("The neighbour list holds every contact, bond and wall contact", "[physics]") {
  World w = run_scene(3);
  const std::vector<Vec2>& x = w.positions();
  const std::vector<double>& r = w.radii();
  const int n = w.num_particles();
  // Brute force over all pairs of active particles: overlapping or bonded pairs, as (lower
  // id, higher id). The overlap is computed as World does (sum of radii minus distance), so
  // the comparison is exact.
  std::vector<std::pair<int, int>> expected;
  std::vector<char> bonded_pair;
  std::vector<std::pair<int, int>> bonds;
  for (const Bond& b : w.bonds())
    if (b.intact) bonds.emplace_back(std::min(b.i, b.j), std::max(b.i, b.j));
  std::sort(bonds.begin(), bonds.end());
  for (int a = 0; a < n; ++a) {
    if (!w.active(a)) continue;
    for (int b = a + 1; b < n; ++b) {
      if (!w.active(b)) continue;
      const double overlap = (r[a] + r[b]) - norm(x[b] - x[a]);
      if (overlap > 0.0 || std::binary_search(bonds.begin(), bonds.end(), std::pair{a, b}))
        expected.emplace_back(a, b);
    }
  }
  std::vector<std::pair<int, int>> listed;
  for (const ContactView& c : w.contacts())
    listed.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
  std::sort(listed.begin(), listed.end());
  INFO("expected " << expected.size() << " contacts and bonds, listed " << listed.size());
  REQUIRE(expected.size() > 1000);
  CHECK(listed == expected);
  // Wall contacts, by brute force over every active particle and wall.
  int64_t wall_contacts = 0;
  for (int a = 0; a < n; ++a) {
    if (!w.active(a)) continue;
    for (const LineWall& wall : w.walls())
      if (r[a] - norm(x[a] - closest_point_on_segment(wall.p1, wall.p2, x[a])) > 0.0)
        ++wall_contacts;
  }
  CHECK(wall_contacts > 0);
  CHECK(w.contact_stats().wall_contacts == wall_contacts);
}

}  // namespace demcal
