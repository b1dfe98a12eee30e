// The flexible-membrane boundary of the biaxial test (experiments/biaxial/membrane.h) and the
// two solver features it rests on: per-particle external forces (World::set_external_force)
// and contact exclusion classes (Group::no_contact_class).
//
// Analytic checks: a free disc under an external force F gains n F dt / m in n steps (the
// leapfrog's exact velocity update); two overlapping discs of one exclusion class feel no
// force, of different classes the linear spring force k U; the pressure forces of a straight
// chain add up to exactly p t H (the chord plus the two end strips), normal to the chain.
// Test checks on a small sand specimen (the companion paper's material, 4 mm x 8 mm, about
// 100 discs): the membrane holds the measured lateral stress within 1 % of sigma_3 through the
// loading, gives a peak of the same order as rigid walls, and ends converged on 1 and 2
// threads bitwise alike.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "experiments/biaxial/biaxial_test.h"
#include "experiments/biaxial/membrane.h"
#include "experiments/biaxial/specimen.h"
#include "experiments/material/material_file.h"
#include "solver/world.h"

using namespace demcal;
using namespace demcal::biaxial;

namespace {

Material linear_material(double k) {
  Material m;
  m.name = "grain";
  m.contact = ContactLaw::kLinear;
  m.normal_stiffness = k;
  m.shear_stiffness = k;
  m.density = 1000.0;
  m.friction = 0.0;
  return m;
}

DemMaterial sand() {
  return read_material_file(DEMCAL_SOURCE_DIR "/data/materials/li2021_sand.toml");
}

const Specimen& small_sand_specimen() {
  static const Specimen s = [] {
    SpecimenOptions o;
    o.width = 0.004;
    o.height = 0.008;
    o.compaction_stress = 50.0;
    o.dt = 0.0;
    o.dt_safety = 0.4;
    return build_specimen(sand(), o);
  }();
  return s;
}

BiaxialOptions sand_test(double sigma3) {
  BiaxialOptions o;
  o.confining_pressure = sigma3;
  o.dt = 0.0;
  o.dt_safety = 0.4;
  o.strain_rate = 0.2;
  o.max_axial_strain = 0.08;
  o.averaging_steps = 500;
  o.boundary = BiaxialOptions::Boundary::kMembrane;
  return o;
}

}  // namespace

TEST_CASE("an external force accelerates a free disc at F / m", "[biaxial][membrane]") {
  WorldSetup setup;
  setup.options.mass_model = MassModel::kAreal;
  setup.options.threads = 1;
  setup.materials = {linear_material(1e4)};
  ParticleInit p;
  p.radius = 0.01;
  setup.particles = {p};
  World world(std::move(setup));
  world.set_time_step(1e-4);
  const Vec2 f{1.5, -2.0};
  world.set_external_force(0, f);
  const int n = 100;
  for (int k = 0; k < n; ++k) REQUIRE(world.step());
  const double m = world.masses()[0];
  CHECK(world.velocities()[0].x == Approx(n * f.x * 1e-4 / m).epsilon(1e-12));
  CHECK(world.velocities()[0].y == Approx(n * f.y * 1e-4 / m).epsilon(1e-12));
  world.clear_external_forces();
  const Vec2 v = world.velocities()[0];
  REQUIRE(world.step());
  CHECK(world.velocities()[0].x == v.x);
  CHECK(world.velocities()[0].y == v.y);
  CHECK_THROWS_AS(world.set_external_force(1, f), std::out_of_range);
}

TEST_CASE("particles of one no-contact class do not touch each other", "[biaxial][membrane]") {
  for (int other_class : {1, 2}) {
    WorldSetup setup;
    setup.options.mass_model = MassModel::kAreal;
    setup.options.threads = 1;
    setup.materials = {linear_material(1e4)};
    Group a, b;
    a.name = "a";
    b.name = "b";
    a.no_contact_class = 1;
    b.no_contact_class = other_class;
    setup.groups = {a, b};
    ParticleInit p, q;
    p.radius = q.radius = 0.01;
    q.position = Vec2{0.015, 0.0};  // overlap 5 mm
    q.group = 1;
    setup.particles = {p, q};
    World world(std::move(setup));
    world.set_time_step(1e-5);
    REQUIRE(world.step());
    const double fx = world.contact_forces()[1].x;
    if (other_class == 1) {
      CHECK(fx == 0.0);
    } else {
      // Two particle springs k in series: 5e3 N/m x 5 mm.
      CHECK(fx == Approx(5e3 * 0.005).epsilon(1e-9));
    }
  }
}

TEST_CASE("the pressure of a straight membrane adds up to p t H, normal to it", "[biaxial][membrane]") {
  WorldSetup setup;
  setup.options.mass_model = MassModel::kAreal;
  setup.options.threads = 1;
  setup.materials = {linear_material(1e4)};
  Group free_group, bottom, top;
  free_group.name = "membrane";
  bottom.name = "bottom";
  top.name = "top";
  free_group.no_contact_class = bottom.no_contact_class = top.no_contact_class = 1;
  setup.groups = {free_group, bottom, top};  // ends free here: the force is what is checked
  const BoxGeometry box{0.0, 0.01, 0.0, 0.02};
  MembraneOptions o;
  const Membrane m = Membrane::add_to(setup, box, 3e-4, o, 0, 0, 1, 2);
  REQUIRE(m.chain(0).size() > 10);
  World world(std::move(setup));
  const double dt = 1e-5, p = 200.0, t = 1.0;
  world.set_time_step(dt);
  m.apply(world, p, t);
  REQUIRE(world.step());
  for (int side = 0; side < 2; ++side) {
    double fx = 0.0, fy = 0.0;
    for (int id : m.chain(side)) {
      fx += world.masses()[id] * world.velocities()[id].x / dt;
      fy += world.masses()[id] * world.velocities()[id].y / dt;
    }
    const double expected = (side == 0 ? 1.0 : -1.0) * p * t * box.height();  // towards the specimen
    CHECK(fx == Approx(expected).epsilon(1e-12));
    CHECK(std::abs(fy) < 1e-12 * std::abs(expected));
  }
}

TEST_CASE("membrane options are validated", "[biaxial][membrane]") {
  MembraneOptions o;
  std::string e;
  CHECK(o.IsValid(&e));
  o.spacing_factor = 2.5;
  CHECK_FALSE(o.IsValid(&e));
  CHECK(e.find("spacing_factor") != std::string::npos);
  o = MembraneOptions{};
  o.radius_factor = 0.0;
  CHECK_FALSE(o.IsValid(&e));
  o = MembraneOptions{};
  o.stiffness_factor = -1.0;
  CHECK_FALSE(o.IsValid(&e));
  o = MembraneOptions{};
  o.clamp_ends = o.anchor_ends = true;
  CHECK_FALSE(o.IsValid(&e));
  CHECK(e.find("clamped or anchored") != std::string::npos);
  BiaxialOptions b;
  b.boundary = BiaxialOptions::Boundary::kMembrane;
  b.membrane.spacing_factor = 3.0;
  CHECK_FALSE(b.IsValid(&e));
}

TEST_CASE("a membrane biaxial test of the sand holds sigma_3 and converges", "[biaxial][membrane]") {
  const Specimen& s = small_sand_specimen();
  REQUIRE(s.ok());
  const BiaxialResult r = run_biaxial_test(sand(), s, sand_test(200.0));
  INFO(r.summary.message);
  REQUIRE(r.ok());
  CHECK(r.summary.membrane_discs > 20);
  CHECK(r.summary.bonds_created == 0);
  CHECK(r.worst_servo_deviation < 0.01);
  CHECK(r.peak_sigma3 == Approx(200.0).epsilon(0.01));
  // A frictional sand: q_peak / sigma_3 between tan^2(45 + 15/2) - 1 and tan^2(45 + 50/2) - 1.
  CHECK(r.peak_deviator > 0.7 * 200.0);
  CHECK(r.peak_deviator < 6.5 * 200.0);
  for (const BiaxialRow& row : r.rows) {
    REQUIRE(std::isfinite(row.deviator));
    REQUIRE(std::isfinite(row.width));
  }
  // Rigid walls on the same specimen: the same order of strength.
  BiaxialOptions rigid = sand_test(200.0);
  rigid.boundary = BiaxialOptions::Boundary::kRigid;
  const BiaxialResult w = run_biaxial_test(sand(), s, rigid);
  INFO(w.summary.message);
  REQUIRE(w.ok());
  CHECK(r.peak_deviator == Approx(w.peak_deviator).epsilon(0.5));
}

TEST_CASE("the membrane test is bitwise the same on 1 and 2 threads", "[biaxial][membrane]") {
  const Specimen& s = small_sand_specimen();
  REQUIRE(s.ok());
  BiaxialOptions o = sand_test(100.0);
  o.max_axial_strain = 0.02;
  o.threads = 1;
  const BiaxialResult a = run_biaxial_test(sand(), s, o);
  o.threads = 2;
  const BiaxialResult b = run_biaxial_test(sand(), s, o);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a.rows.size() == b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    CHECK(a.rows[k].deviator == b.rows[k].deviator);
    CHECK(a.rows[k].width == b.rows[k].width);
  }
}

TEST_CASE("a membrane stiffer than the time step allows is reported, not run", "[biaxial][membrane]") {
  const Specimen& s = small_sand_specimen();
  REQUIRE(s.ok());
  BiaxialOptions o = sand_test(200.0);
  o.membrane.stiffness_factor = 1e9;
  const BiaxialResult r = run_biaxial_test(sand(), s, o);
  CHECK(r.summary.termination == BiaxialSummary::kUnstable);
  CHECK(r.summary.message.find("membrane") != std::string::npos);
}

TEST_CASE("clamped or anchored membrane ends hold a sheared specimen on the platens; free ends let it drift off",
          "[biaxial][membrane][slow]") {
  // The case that ended "membrane leaked" in the sand study (reports/sand/README.md): the
  // paper-size specimen (1 cm x 2 cm) compacted to 300 Pa, seed 1, sheared at 300 Pa. With
  // free ends the whole specimen slid sideways along the frictionless platens after its shear
  // band formed (1.9 cm by 8.7 % strain) until it passed a platen's end (free ends, the
  // default); clamped to the platens from the start of the loading it stays and converges.
  SpecimenOptions so;
  so.width = 0.01;
  so.height = 0.02;
  so.compaction_stress = 300.0;
  so.dt = 0.0;
  so.dt_safety = 0.4;
  so.seed = 1;
  const Specimen s = build_specimen(sand(), so);
  REQUIRE(s.ok());
  BiaxialOptions o = sand_test(300.0);
  o.strain_rate = 0.05;
  o.max_axial_strain = 0.1;
  REQUIRE_FALSE(o.membrane.clamp_ends);
  o.membrane.clamp_ends = true;
  const BiaxialResult clamped = run_biaxial_test(sand(), s, o);
  INFO(clamped.summary.message);
  CHECK(clamped.ok());
  CHECK(clamped.final_axial_strain >= 0.0999);
  CHECK(clamped.worst_servo_deviation < 0.02);
  o.membrane.clamp_ends = false;
  o.membrane.anchor_ends = true;
  const BiaxialResult anchored = run_biaxial_test(sand(), s, o);
  INFO(anchored.summary.message);
  CHECK(anchored.ok());
  CHECK(anchored.final_axial_strain >= 0.0999);
  // The anchor's two forces on an end pair are equal and cancel in the mean sigma_3.
  CHECK(anchored.worst_servo_deviation < 0.01);
  o.membrane.anchor_ends = false;
  const BiaxialResult free_ends = run_biaxial_test(sand(), s, o);
  INFO(free_ends.summary.message);
  CHECK(free_ends.summary.termination == BiaxialSummary::kUnstable);
  CHECK(free_ends.summary.message.find("membrane leaked") != std::string::npos);
}
