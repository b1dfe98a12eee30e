// The published initial model of Li et al. (2022) is in gravitational equilibrium under the
// brief's conventions (docs/li2022-model.md, sections 2, 3 and 8): PFC Hertz-Mindlin with
// G = 2.9 GPa, nu = 0.2, sphere masses with rho = 2500 kg/m^3, g = 9.8 m/s^2, friction 0,
// local damping 0.4, dt = 0.05 s.
//
// The file ../shared/data/li2022/init5km_xyr.dat holds the 18,606 rock particles (x y r in m,
// +1000 m offset); the walls are rebuilt as rows of touching fixed particles:
//   bottom: r = 40 m, centres at y = 1000 m, x = 1000, 1080, ..., 61000 m (751 particles);
//   sides:  r = 80 m, centres at x = 1000 and 61000 m, y = 1120, 1280, ..., 15840 m (94 each).
// The side rows start at y = 1120 m = 1000 + 40 + 80, i.e. they stand on the bottom row.
// Rows starting at y = 1000 m, as a literal reading of the brief suggests, are not the
// authors' geometry: they put the grooves between the side particles at the wrong heights,
// the rock overlaps the side walls by up to 36-40 m (rock-rock at most 22.6 m), and in 1000
// steps the particles next to the side walls are pushed by up to 97 m. The geometry is sharp:
// at the published state the net force (contacts + gravity) on every rock particle is below
// 0.4 % of its weight with the walls above, but reaches 186 weights with side rows from
// y = 1000 m, 28 weights with side rows shifted by 5 m either way, and 4 weights with the
// bottom row shifted by 2 m (median displacement over 1000 steps 2 m; 4.9 m for a 5 m
// shift). The first test case checks that on the file.
//
// Measured with these walls (2 threads, about 1 s on an idle machine, several seconds under
// load, hence [slow]; the first test case is the quick check of the same state):
//   overlaps of rock-rock contacts: max 22.60 m, median 6.34 m (46,890 contacts);
//   after 1000 steps: max displacement 0.93 m (4.1 % of the max overlap), median 0.060 m,
//   99th percentile 0.37 m;
//   weight balance across the cuts 1, 2, 3, 4 km above the base, contacts straddling the
//   cut (force on the upper particle) / weight of the rock above: 1.0039, 1.0014, 1.0031,
//   1.0015 initially and 1.0039, 1.0013, 1.0031, 1.0015 after 1000 steps. The residual
//   0.1-0.4 % is carried by the side-wall particles above each cut (bumpy frictionless walls
//   still take vertical load); the complete balance of the rock above each cut (all contact
//   forces on it, side walls included) closes to 0.8-1.0e-5 initially and 1.3-4.1e-7 after
//   1000 steps.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <vector>

#include <catch2/catch.hpp>

#include "physics_scenes.h"
#include "shared_data.h"

namespace demcal {
namespace {

using testing::step_ok;

constexpr double kG = 9.8;         // [m/s^2]
constexpr double kBaseY = 1000.0;  // bottom-wall centres [m]
constexpr double kLeftX = 1000.0, kRightX = 61000.0;
constexpr double kSideStartY = 1120.0;  // see the file comment

std::vector<ParticleInit> read_rock() {
  const auto path = testing::li2022_dir() / "init5km_xyr.dat";
  std::ifstream in(path);
  REQUIRE(in.good());
  std::vector<ParticleInit> rock;
  double x, y, r;
  while (in >> x >> y >> r) rock.push_back(testing::particle({x, y}, r));
  REQUIRE(rock.size() == 18606);
  return rock;
}

std::vector<ParticleInit> wall_particles(double side_start_y) {
  std::vector<ParticleInit> w;
  for (int k = 0; k <= 750; ++k)
    w.push_back(testing::particle({kLeftX + 80.0 * k, kBaseY}, 40.0, {}, 1));
  for (int k = 0; side_start_y + 160.0 * k <= 16000.0; ++k)
    for (double x : {kLeftX, kRightX}) {
      // Side rows read literally from y = 1000 m would put a particle on the bottom row's
      // corner particle (same centre, which World rejects): leave that one out.
      if (side_start_y + 160.0 * k == kBaseY) continue;
      w.push_back(testing::particle({x, side_start_y + 160.0 * k}, 80.0, {}, 1));
    }
  return w;
}

WorldSetup li2022_setup(double side_start_y, double bottom_start_x = kLeftX) {
  WorldSetup s;
  s.options.gravity = {0.0, -kG};
  s.options.mass_model = MassModel::kSphere;
  Material m = testing::hertz_material(0.0, 2.9e9, 0.2, 2500.0);
  m.name = "rock";
  m.damping = DampingType::kLocal;
  m.damping_coefficient = 0.4;
  s.materials = {m};
  s.groups = {testing::group("rock"), testing::group("wall", kFixX | kFixY | kFixSpin)};
  s.particles = read_rock();
  std::vector<ParticleInit> walls = wall_particles(side_start_y);
  for (ParticleInit& p : walls)
    if (p.radius == 40.0) p.position.x += bottom_start_x - kLeftX;
  s.particles.insert(s.particles.end(), walls.begin(), walls.end());
  return s;
}

// Largest |contact force + m g| / (m g) over the rock particles (ids 0 .. n_rock - 1), from
// the forces of the last step.
double max_residual(const World& w, int n_rock) {
  double worst = 0.0;
  for (int i = 0; i < n_rock; ++i) {
    const double weight = w.masses()[i] * kG;
    const Vec2 f = w.contact_forces()[i] + Vec2{0.0, -weight};
    worst = std::max(worst, norm(f) / weight);
  }
  return worst;
}

struct CutBalance {
  double straddling;  // sum over straddling contacts of F_y on the upper particle / weight
  double complete;    // all contact forces on the rock above the cut / weight
};

CutBalance balance(const World& w, int n_rock, double cut_y) {
  const auto& x = w.positions();
  double weight = 0.0, complete = 0.0;
  for (int i = 0; i < n_rock; ++i)
    if (x[i].y > cut_y) {
      weight += w.masses()[i] * kG;
      complete += w.contact_forces()[i].y;
    }
  double straddling = 0.0;
  for (const ContactView& c : w.contacts()) {
    const bool i_above = x[c.i].y > cut_y, j_above = x[c.j].y > cut_y;
    if (i_above == j_above) continue;
    straddling += i_above ? c.force_on_i.y : -c.force_on_i.y;
  }
  return {straddling / weight, complete / weight};
}

}  // namespace

TEST_CASE("Li 2022 initial model: every particle is balanced with the authors' walls",
          "[physics]") {
  auto residual = [](double side_start_y, double bottom_start_x) {
    World w(li2022_setup(side_start_y, bottom_start_x));
    w.set_time_step(0.05);
    step_ok(w);  // computes the forces of the published state
    return max_residual(w, 18606);
  };
  const double chosen = residual(kSideStartY, kLeftX);
  const double literal_sides = residual(1000.0, kLeftX);
  const double shifted_bottom = residual(kSideStartY, kLeftX + 2.0);
  INFO("max |F + m g| / m g: walls as built here " << chosen << ", side rows from y = 1000 m "
                                                   << literal_sides << ", bottom row 2 m to the "
                                                   << "right " << shifted_bottom);
  // Measured 0.0037: the published state is an equilibrium of exactly this model.
  CHECK(chosen < 0.01);
  // Measured 186 and 4.1: particles at the walls are pushed by several times their weight.
  CHECK(literal_sides > 10.0);
  CHECK(shifted_bottom > 1.0);
}

TEST_CASE("Li 2022 initial model is in gravitational equilibrium", "[physics][slow]") {
  WorldSetup s = li2022_setup(kSideStartY);
  const int n_rock = 18606;
  REQUIRE(s.particles.size() == n_rock + 751 + 2 * 94);
  World w(std::move(s));
  w.set_time_step(0.05);

  // One step, so that the contact forces of the published state exist.
  step_ok(w);
  CHECK(max_residual(w, n_rock) < 0.01);  // every particle, see the test case above
  std::vector<double> rock_overlaps;
  for (const ContactView& c : w.contacts())
    if (c.i < n_rock && c.j < n_rock && c.overlap > 0.0) rock_overlaps.push_back(c.overlap);
  REQUIRE(rock_overlaps.size() > 40000);
  std::sort(rock_overlaps.begin(), rock_overlaps.end());
  const double max_overlap = rock_overlaps.back();
  const double median_overlap = rock_overlaps[rock_overlaps.size() / 2];
  const std::vector<double> cuts = {1000.0, 2000.0, 3000.0, 4000.0};  // above the base [m]
  std::vector<CutBalance> initial;
  for (double h : cuts) initial.push_back(balance(w, n_rock, kBaseY + h));

  while (w.step_count() < 1000) step_ok(w);

  std::vector<double> disp;
  for (int i = 0; i < n_rock; ++i)
    disp.push_back(norm(w.positions()[i] - w.initial_positions()[i]));
  std::sort(disp.begin(), disp.end());
  const double max_disp = disp.back(), median_disp = disp[disp.size() / 2];
  INFO("rock-rock overlaps: max " << max_overlap << " m, median " << median_overlap
                                  << " m; after 1000 steps displacement max " << max_disp
                                  << " m, median " << median_disp << " m, 99th percentile "
                                  << disp[disp.size() * 99 / 100] << " m");
  // Far less motion than the overlaps that hold the model up: a model out of equilibrium
  // (wrong mass model, R* instead of R~, misplaced walls) moves by metres to tens of metres.
  CHECK(max_disp < 0.1 * max_overlap);
  CHECK(median_disp < 0.02 * median_overlap);

  for (std::size_t k = 0; k < cuts.size(); ++k) {
    const CutBalance after = balance(w, n_rock, kBaseY + cuts[k]);
    INFO(std::setprecision(8) << "cut " << cuts[k]
                              << " m above the base: straddling contacts / weight "
                              << initial[k].straddling << " initially, " << after.straddling
                              << " after 1000 steps; complete balance " << initial[k].complete
                              << ", " << after.complete);
    // The brief's balance: within 1 %.
    CHECK(initial[k].straddling == Approx(1.0).epsilon(0.01));
    CHECK(after.straddling == Approx(1.0).epsilon(0.01));
    // The complete force balance of the rock above the cut: the published state is in
    // equilibrium to 1e-5 (bound 1e-4), and after 1000 damped steps to 4e-7 (bound 1e-5).
    CHECK(initial[k].complete == Approx(1.0).epsilon(1e-4));
    CHECK(after.complete == Approx(1.0).epsilon(1e-5));
  }
}

}  // namespace demcal
