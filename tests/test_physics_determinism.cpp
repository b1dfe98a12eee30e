// Determinism: the same scene gives bitwise the same result at any thread count, run after
// run, and across a checkpoint restart (world.h: forces are gathered in a fixed order, no
// floating-point atomics, no thread-dependent reductions).
//
// The scene uses every feature that touches the stepping: a bonded block (local damping) hit
// by a rain of loose grains (viscous damping, contact dashpot e = 0.7), friction, gravity, a
// particle wall (fixed group with a prescribed velocity) pushing from the left, a moving line
// wall on the right and a fixed floor. In the 300 steps bonds break in tension and shear and
// the neighbour list is rebuilt several times (measured: 3045 particles, 4341 bonds, 54
// breaks - 19 in tension, 35 in shear - and 6 list builds).
// The same scene with the models beyond the paper's (Models::kExtended): rolling resistance
// on the block, a damping ratio, rotation-free loose grains and parallel bonds in the block;
// and with the linear contact law and a constant dashpot (Models::kLinear).
// The four-lane pair kernel (solver/pair_simd.h) is compared with the scalar one on all three.
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"

namespace demcal {
namespace {

using testing::bitwise_equal;
using testing::hertz_material;
using testing::lattice_block;
using testing::same_breaks;
using testing::step_ok;
using testing::Uniform;

constexpr int kSteps = 300;
constexpr double kDt = 2.0e-4;  // [s], 0.2 of the critical step estimate (1.0e-3 s)

enum class Models { kPaper, kExtended, kLinear };

WorldSetup busy_scene(int threads, Models models = Models::kPaper, bool vector_pairs = true) {
  WorldSetup s;
  s.options.threads = threads;
  s.options.vector_pairs = vector_pairs;
  s.options.gravity = {0.0, -9.8};
  Material rock = hertz_material(0.4, 1.0e8, 0.25, 2500.0);
  rock.name = "rock";
  rock.damping = DampingType::kLocal;
  rock.damping_coefficient = 0.2;
  Material loose = hertz_material(0.3, 1.0e8, 0.25, 2500.0);
  loose.name = "loose";
  loose.damping = DampingType::kViscous;
  loose.damping_coefficient = 0.002;
  loose.restitution = 0.7;
  Material steel = hertz_material(0.2, 3.0e9, 0.3, 7800.0);
  steel.name = "steel";
  if (models == Models::kExtended) {
    rock.rolling_friction = 0.1;
    loose.restitution = 1.0;
    loose.damping_ratio = 0.1;
    loose.rotation = false;
  }
  if (models == Models::kLinear) {
    // k ~ E r of the Hertz materials; c_n = 0.1 of critical for the loose grains' mass.
    for (Material* m : {&rock, &loose, &steel}) {
      m->contact = ContactLaw::kLinear;
      m->normal_stiffness = m == &steel ? 1.0e9 : 1.0e8;  // [N/m]
      m->shear_stiffness = 0.5 * m->normal_stiffness;
    }
    loose.restitution = 1.0;
    loose.dashpot_coefficient = 7.0e4;  // [N s/m]
  }
  s.materials = {rock, loose, steel};
  s.groups = {testing::group("rock"), testing::group("loose"),
              testing::group("piston", kFixX | kFixY | kFixSpin, {2.0, 0.0})};
  Uniform u(31415);
  // Bonded block, 50 x 30 grains of radius 0.47-0.5 m on a 1.0 m lattice (gaps <= 6 cm).
  auto block = lattice_block(50, 30, 1.0, {1.0, 0.5}, 0.47, 0.5, 0.0, 0.0, u, 0, 0);
  // Loose grains falling onto it at up to 6 m/s.
  auto rain = lattice_block(43, 35, 1.15, {1.0, 26.7}, 0.4, 0.5, 3.0, 2.0, u, 1, 1);
  for (ParticleInit& p : rain) p.velocity.y -= 3.0;
  s.particles = block;
  s.particles.insert(s.particles.end(), rain.begin(), rain.end());
  // Particle wall on the left, a column of touching fixed discs.
  for (int k = 0; k < 40; ++k) {
    ParticleInit p;
    p.position = {0.0, 0.5 + 1.0 * k};
    p.radius = 0.5;
    p.group = 2;
    p.material = 2;
    s.particles.push_back(p);
  }
  LineWall floor, right;
  floor.name = "floor";
  floor.p1 = {-5.0, 0.0};
  floor.p2 = {60.0, 0.0};
  floor.material = 2;
  right.name = "right";
  right.p1 = {52.0, -1.0};
  right.p2 = {52.0, 60.0};
  right.velocity = {-1.5, 0.0};
  right.material = 2;
  s.walls = {floor, right};
  return s;
}

BondRule block_bonds(Models models = Models::kPaper) {
  BondRule rule;
  rule.groups = {0};
  rule.gap_tolerance = 0.061;                             // all lattice neighbours,
  rule.parameters.length = BondLength::kBondingDistance;  // unstressed at the start
  rule.parameters.youngs_modulus = 1.0e8;
  rule.parameters.shear_modulus = 1.0e8;
  rule.parameters.tensile_strength = 3.0e5;
  rule.parameters.shear_strength = 3.0e5;
  if (models == Models::kExtended) {
    rule.parameters.model = BondModel::kParallel;
    rule.parameters.normal_stiffness_area = 2.0e8;  // [Pa/m]
    rule.parameters.shear_stiffness_area = 1.0e8;
    rule.parameters.tensile_strength = 1.5e5;
    rule.parameters.cohesion = 1.5e5;
    rule.parameters.friction_angle = 0.5;
    rule.parameters.thickness = 1.0;
  }
  return rule;
}

World make_world(int threads, Models models = Models::kPaper, bool vector_pairs = true) {
  World w(busy_scene(threads, models, vector_pairs));
  REQUIRE(w.create_bonds(block_bonds(models)) > 3000);
  w.set_time_step(kDt);
  return w;
}

void run(World& w, int steps) {
  for (int k = 0; k < steps; ++k) step_ok(w);
}

// Bitwise comparison of everything a run produces.
void require_identical(const World& a, const World& b) {
  REQUIRE(a.step_count() == b.step_count());
  CHECK(bitwise_equal(a.positions(), b.positions()));
  CHECK(bitwise_equal(a.velocities(), b.velocities()));
  CHECK(bitwise_equal(a.spins(), b.spins()));
  CHECK(bitwise_equal(a.contact_forces(), b.contact_forces()));
  CHECK(same_breaks(a.bond_breaks(), b.bond_breaks()));
  CHECK(a.bonds_intact() == b.bonds_intact());
  REQUIRE(a.bonds().size() == b.bonds().size());
  bool same_bonds = true;
  for (std::size_t k = 0; k < a.bonds().size(); ++k)
    same_bonds = same_bonds && a.bonds()[k].intact == b.bonds()[k].intact &&
                 a.bonds()[k].i == b.bonds()[k].i && a.bonds()[k].j == b.bonds()[k].j;
  CHECK(same_bonds);
  REQUIRE(a.walls().size() == b.walls().size());
  for (std::size_t k = 0; k < a.walls().size(); ++k) {
    CHECK(std::memcmp(&a.walls()[k].force, &b.walls()[k].force, sizeof(Vec2)) == 0);
    CHECK(std::memcmp(&a.walls()[k].p1, &b.walls()[k].p1, sizeof(Vec2)) == 0);
  }
  CHECK(a.num_active() == b.num_active());
}

}  // namespace

TEST_CASE("Results are bitwise identical for 1, 2 and 4 threads and from run to run", "[physics]") {
  World one = make_world(1);
  run(one, kSteps);
  // The scene did what it is meant to exercise.
  int tension = 0, shear = 0;
  for (const BondBreak& b : one.bond_breaks()) (b.mode == BreakMode::kTension ? tension : shear)++;
  INFO("particles " << one.num_particles() << ", bonds " << one.bonds().size() << ", broken "
                    << one.bond_breaks().size() << " (tension " << tension << ", shear " << shear
                    << "), neighbour-list builds " << one.rebuild_count());
  REQUIRE(one.num_particles() > 3000);
  CHECK(tension > 0);
  CHECK(shear > 0);
  CHECK(one.rebuild_count() > 2);
  CHECK(one.contact_stats().wall_contacts > 0);

  // Each comparison runs the whole scene again (4 runs of 300 steps in all).
  World two = make_world(2);
  REQUIRE(two.threads() == 2);
  run(two, kSteps);
  {
    INFO("1 thread vs 2 threads");
    require_identical(one, two);
  }
  World four = make_world(4);
  REQUIRE(four.threads() == 4);
  run(four, kSteps);
  {
    INFO("1 thread vs 4 threads");
    require_identical(one, four);
  }
  World two_again = make_world(2);
  run(two_again, kSteps);
  {
    INFO("2 threads, run twice");
    require_identical(two, two_again);
  }
}

TEST_CASE("A checkpoint restart continues bitwise identically", "[physics]") {
  World straight = make_world(2);
  run(straight, kSteps);
  REQUIRE(straight.bond_breaks().size() > 0);

  World first_half = make_world(2);
  run(first_half, kSteps / 2);
  const std::size_t breaks_at_save = first_half.bond_breaks().size();
  std::stringstream checkpoint;
  first_half.save_state(checkpoint);

  // A fresh world from the same setup and bond rule, then the saved state.
  World restarted(busy_scene(2));
  restarted.create_bonds(block_bonds());
  checkpoint.seekg(0);
  restarted.load_state(checkpoint);
  REQUIRE(restarted.step_count() == kSteps / 2);
  REQUIRE(restarted.time_step() == kDt);
  REQUIRE(restarted.bond_breaks().size() == breaks_at_save);
  run(restarted, kSteps - kSteps / 2);
  INFO("breaks before the checkpoint " << breaks_at_save << ", after "
                                       << straight.bond_breaks().size() - breaks_at_save);
  CHECK(straight.bond_breaks().size() > breaks_at_save);  // bonds also broke after the restart
  require_identical(straight, restarted);

  // The restart also works at another thread count.
  World restarted4(busy_scene(4));
  restarted4.create_bonds(block_bonds());
  checkpoint.clear();
  checkpoint.seekg(0);
  restarted4.load_state(checkpoint);
  run(restarted4, kSteps - kSteps / 2);
  require_identical(straight, restarted4);

  // A checkpoint of another scene is refused.
  WorldSetup small;
  small.materials = {hertz_material()};
  small.particles = {testing::particle({0.0, 0.0}, 1.0)};
  World other(std::move(small));
  checkpoint.clear();
  checkpoint.seekg(0);
  CHECK_THROWS_AS(other.load_state(checkpoint), std::runtime_error);
}

TEST_CASE("Rolling resistance, parallel bonds and rotation-free grains: identical at any thread "
          "count and across a restart", "[physics]") {
  World one = make_world(1, Models::kExtended);
  run(one, kSteps);
  int tension = 0, shear = 0;
  for (const BondBreak& b : one.bond_breaks()) (b.mode == BreakMode::kTension ? tension : shear)++;
  INFO("parallel bonds " << one.bonds().size() << ", broken " << one.bond_breaks().size()
                         << " (tension " << tension << ", shear " << shear << ")");
  REQUIRE(one.bond_model() == BondModel::kParallel);
  CHECK(one.contact_model().rolling);
  CHECK(tension > 0);
  CHECK(shear > 0);
  World two = make_world(2, Models::kExtended);
  run(two, kSteps);
  {
    INFO("1 thread vs 2 threads");
    require_identical(one, two);
  }
  World first_half = make_world(2, Models::kExtended);
  run(first_half, kSteps / 2);
  std::stringstream checkpoint;
  first_half.save_state(checkpoint);
  World restarted(busy_scene(1, Models::kExtended));
  restarted.create_bonds(block_bonds(Models::kExtended));
  checkpoint.seekg(0);
  restarted.load_state(checkpoint);
  run(restarted, kSteps - kSteps / 2);
  {
    INFO("restart at step " << kSteps / 2);
    require_identical(one, restarted);
  }
  // The loose grains never spun.
  bool still = true;
  for (int i = 0; i < one.num_particles(); ++i)
    if (one.particle_materials()[i] == 1) still = still && one.spins()[i] == 0.0;
  CHECK(still);
  // A checkpoint of this scene does not load into the paper's.
  World paper(busy_scene(1));
  paper.create_bonds(block_bonds());
  checkpoint.clear();
  checkpoint.seekg(0);
  CHECK_THROWS_WITH(paper.load_state(checkpoint), Catch::Contains("does not match"));
}

}  // namespace demcal

namespace demcal {

TEST_CASE("The four-lane pair kernel gives bitwise the results of the scalar kernel", "[physics]") {
  if (!World::vector_pairs_compiled())
    WARN("the DEM core was built without AVX2: both runs use the scalar kernel");
  for (const Models models : {Models::kPaper, Models::kExtended, Models::kLinear}) {
    for (const int threads : {1, 2}) {
      INFO("models " << static_cast<int>(models) << ", threads " << threads);
      World vec = make_world(threads, models, true);
      World sca = make_world(threads, models, false);
      run(vec, kSteps);
      run(sca, kSteps);
      CHECK(vec.bond_breaks().size() > 0);
      require_identical(vec, sca);
      // The whole state, shear and rolling histories of every pair included.
      std::stringstream a, b;
      vec.save_state(a);
      sca.save_state(b);
      CHECK(a.str() == b.str());
    }
  }
}

}  // namespace demcal
