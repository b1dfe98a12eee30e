// Specimen preparation: the same options and seed give a bitwise identical specimen (at any
// thread count), another seed a different one, no particle leaks through the walls, the
// compaction reaches its stress, and bad options come back as a status, not an exception.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "experiments/biaxial/specimen.h"

using demcal::biaxial::build_specimen;
using demcal::biaxial::DemMaterial;
using demcal::biaxial::Specimen;
using demcal::biaxial::SpecimenOptions;

namespace {

DemMaterial paper_material() {
  DemMaterial m;
  m.name = "li2022";
  m.thickness_rule = demcal::biaxial::ThicknessRule::kGiven;
  m.thickness = 90.0;
  return m;
}

SpecimenOptions small_options(uint64_t seed) {
  SpecimenOptions o;
  o.width = 1000.0;
  o.height = 2000.0;
  o.seed = seed;
  o.threads = 1;
  return o;
}

}  // namespace

TEST_CASE("uniform01 maps raw 64-bit outputs to [0, 1) portably", "[biaxial]") {
  CHECK(demcal::biaxial::uniform01(0) == 0.0);
  CHECK(demcal::biaxial::uniform01(~uint64_t{0}) == 1.0 - 0x1.0p-53);
  CHECK(demcal::biaxial::uniform01(uint64_t{1} << 63) == 0.5);
  // std::mt19937_64's 10000th output is fixed by the C++ standard.
  std::mt19937_64 rng;
  rng.discard(9999);
  CHECK(rng() == 9981545732273789042ull);
}

TEST_CASE("a specimen is determined by its options and seed", "[biaxial]") {
  const DemMaterial m = paper_material();
  const Specimen a = build_specimen(m, small_options(1));
  INFO(a.BriefReport());
  REQUIRE(a.ok());
  const Specimen b = build_specimen(m, small_options(1));
  CHECK(b.particles == a.particles);  // bitwise: every position, velocity and spin
  CHECK(b.box == a.box);
  SpecimenOptions two_threads = small_options(1);
  two_threads.threads = 2;
  const Specimen c = build_specimen(m, two_threads);
  CHECK(c.particles == a.particles);
  const Specimen d = build_specimen(m, small_options(2));
  REQUIRE(d.ok());
  CHECK(d.particles != a.particles);
  CHECK_FALSE(d.box == a.box);
}

TEST_CASE("the compacted specimen is dense, at its stress and inside its walls", "[biaxial]") {
  const Specimen s = build_specimen(paper_material(), small_options(3));
  INFO(s.BriefReport());
  REQUIRE(s.ok());
  // N = round(0.82 x 1000 x 2000 / (pi (60^2 + 80^2) / 2)) = 104, half of each size.
  CHECK(s.size() == 104);
  int small = 0;
  for (const auto& p : s.particles) small += p.radius == 60.0 ? 1 : 0;
  CHECK(small == 52);
  CHECK(s.box.width() == Approx(1000.0).epsilon(0.1));
  CHECK(s.box.height() == Approx(2000.0).epsilon(0.1));
  CHECK(s.packing > 0.78);
  CHECK(s.packing < 0.9);
  CHECK(s.packing_thickness == Approx(4.0 / 3.0 * (60.0 * 60.0 * 60.0 + 80.0 * 80.0 * 80.0) /
                                      (60.0 * 60.0 + 80.0 * 80.0) * s.packing));
  CHECK(s.thickness == 90.0);
  for (double side : s.stresses.side) CHECK(side == Approx(2.0e6).epsilon(0.01));
  CHECK(s.unbalanced_force_ratio <= 1e-3);
  CHECK(s.coordination_number > 3.0);
  for (const auto& p : s.particles) {
    // Centres inside the box, overlaps with the walls small (2 MPa: well under 1 m).
    CHECK(p.position.x - s.box.left > p.radius - 2.0);
    CHECK(s.box.right - p.position.x > p.radius - 2.0);
    CHECK(p.position.y - s.box.bottom > p.radius - 2.0);
    CHECK(s.box.top - p.position.y > p.radius - 2.0);
  }
  CHECK(s.steps > 0);
  CHECK(s.build_time_s > 0.0);
}

TEST_CASE("the packing thickness rule servoes with the specimen's own thickness", "[biaxial]") {
  DemMaterial m;  // thickness_rule = packing (the default)
  const Specimen s = build_specimen(m, small_options(1));
  REQUIRE(s.ok());
  CHECK(s.thickness == Approx(s.packing_thickness));
  for (double side : s.stresses.side) CHECK(side == Approx(2.0e6).epsilon(0.01));
}

TEST_CASE("friction during the preparation gives a looser specimen", "[biaxial]") {
  SpecimenOptions o = small_options(2);
  const Specimen dense = build_specimen(paper_material(), o);
  o.friction = 0.5;
  const Specimen loose = build_specimen(paper_material(), o);
  INFO(dense.BriefReport() << "\n" << loose.BriefReport());
  REQUIRE(dense.ok());
  REQUIRE(loose.ok());
  CHECK(loose.packing < dense.packing - 0.01);
  CHECK(loose.coordination_number < dense.coordination_number);
  o.friction = -0.1;
  const Specimen bad = build_specimen(paper_material(), o);
  CHECK(bad.status == Specimen::kInvalidInput);
  CHECK(bad.message.find("friction") != std::string::npos);
}

TEST_CASE("bad specimen options are reported, not thrown", "[biaxial]") {
  const DemMaterial m = paper_material();
  SpecimenOptions o = small_options(1);
  o.width = -1.0;
  Specimen s;
  REQUIRE_NOTHROW(s = build_specimen(m, o));
  CHECK(s.status == Specimen::kInvalidInput);
  CHECK(s.message.find("width") != std::string::npos);

  o = small_options(1);
  o.sizes = {{60.0, 0.3}, {80.0, 0.3}};
  CHECK(build_specimen(m, o).status == Specimen::kInvalidInput);

  DemMaterial bad = m;
  bad.shear_modulus = 0.0;
  CHECK(build_specimen(bad, small_options(1)).status == Specimen::kInvalidInput);

  o = small_options(1);  // discs at full size, packed beyond random sequential addition
  o.initial_radius_scale = 1.0;
  o.max_placement_tries = 100;
  const Specimen p = build_specimen(m, o);
  CHECK(p.status == Specimen::kPlacementFailed);
  CHECK_FALSE(p.message.empty());

  o = small_options(1);
  o.max_steps = 10;
  CHECK(build_specimen(m, o).status == Specimen::kNotSettled);
}
