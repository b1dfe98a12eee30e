// The Brazilian test of the lab family (experiments/lab/brazilian_test.h): the disc cut, the
// tensile strength of the paper's material and its central vertical crack, determinism, the
// hard cases, and `demcal brazilian` with its --ucs ratio.
//
// Discs: the crack check needs a disc of some 650 particles (D = 4 km, the default: about
// 3 s); smaller discs (D = 1.6 km, about 100 particles, under 1 s) serve the other checks.
// On D = 4 km the central band (half width 0.1 D) holds 69-84 % of the breaks over seeds 1-4,
// against about 25 % for breaks spread over the disc (docs/lab-tests.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lab_support.h"
#include "biaxial_support.h"
#include "experiments/lab/brazilian_test.h"
#include "experiments/lab/lab_test.h"
#include "experiments/lab/ucs_test.h"
#include "test_scene_support.h"

using demcal::biaxial::DemMaterial;
using demcal::lab::BrazilianOptions;
using demcal::lab::LabResult;
using demcal::lab::run_brazilian_test;
using demcal::testing::paper_material;

namespace {

BrazilianOptions small_disc() {
  BrazilianOptions o;
  o.diameter = 1600.0;
  return o;
}

void check_sane(const LabResult& r) { demcal::testing::check_lab_result_sane(r); }

const LabResult& default_disc() {
  static const LabResult r = run_brazilian_test(paper_material(), BrazilianOptions{}, 1);
  return r;
}

std::string quoted(const std::filesystem::path& p) {
  std::string s = "'";
  s += p.string();
  return s += "'";
}

}  // namespace

TEST_CASE("cut_disc keeps the particles of the inscribed circle of the compacted square", "[lab][brazilian]") {
  demcal::biaxial::SpecimenOptions so;
  so.width = so.height = 1600.0;
  const demcal::biaxial::Specimen square = demcal::biaxial::build_specimen(paper_material(), so);
  REQUIRE(square.ok());
  double radius = 0.0;
  const auto disc = demcal::lab::cut_disc(square, &radius);
  CHECK(radius == Approx(0.5 * std::min(square.box.width(), square.box.height())));
  const double cx = 0.5 * (square.box.left + square.box.right), cy = 0.5 * (square.box.bottom + square.box.top);
  for (const auto& p : disc) CHECK(std::hypot(p.position.x - cx, p.position.y - cy) <= radius);
  // About pi / 4 of the square's particles.
  const double fraction = static_cast<double>(disc.size()) / square.size();
  CHECK(fraction > 0.6);
  CHECK(fraction < 0.9);
}

TEST_CASE("Brazilian test of the paper's material: a central vertical crack, T below the UCS",
          "[lab][brazilian]") {
  const LabResult& r = default_disc();
  INFO(r.message);
  REQUIRE(r.ok());
  check_sane(r);
  CHECK(r.test == "brazilian");
  const double t = r.properties.at("tensile_strength").value;
  const double f = r.properties.at("peak_force").value;
  const double d = r.run.at("diameter").value;
  CHECK(t == Approx(2.0 * f / (M_PI * d * r.run.at("thickness").value)));
  CHECK(t > 1e6);
  CHECK(t < 15e6);
  CHECK(r.properties.at("platen_displacement_at_peak").value > 0.0);
  CHECK(d == Approx(4000.0).epsilon(0.03));
  // A sound bonded disc splits along its loaded diameter: most breaks lie in the central band
  // (half width 0.1 D, about 25 % of the breaks were they spread evenly) and the principal
  // axis of the breaks is near vertical.
  CHECK(r.properties.at("central_break_fraction").value > 0.6);
  CHECK(r.properties.at("fracture_angle_deg").value < 20.0);
  CHECK(r.properties.at("fracture_angle_deg").unit == "deg");
  // The tensile strength is below the UCS of the same material and seed (a small UCS
  // specimen: 22 MPa; T about 5.8 MPa).
  demcal::lab::UcsOptions u;
  u.specimen.width = 1200.0;
  u.specimen.height = 2400.0;
  const LabResult ucs = demcal::lab::run_ucs_test(paper_material(), u, 1);
  REQUIRE(ucs.ok());
  CHECK(t < ucs.properties.at("ucs").value);
  // The tables of the fracture pattern: every break with its position and mode.
  const auto& breaks = r.tables.at("breaks");
  CHECK((breaks.columns == std::vector<std::string>{"step[-]", "x[m]", "y[m]", "mode[-]"}));
  CHECK(breaks.rows.size() >= 10);
  for (const auto& row : breaks.rows) CHECK((row[3] == 0.0 || row[3] == 1.0));
  CHECK(r.tables.at("particles").rows.size() == static_cast<std::size_t>(r.particles) -
                                                    static_cast<std::size_t>(r.run.at("particles_lost").value));
  // The post-peak stop ended it, and the first row is the seating force.
  const int force = r.curve.column("force[N]");
  REQUIRE(force >= 0);
  CHECK(r.curve.rows.back()[force] < 0.5 * f);
  CHECK(r.curve.rows.front()[force] == Approx(2e4 * d * r.run.at("thickness").value).epsilon(0.3));
}

TEST_CASE("Brazilian: deterministic for a seed and independent of jobs", "[lab][brazilian]") {
  const DemMaterial m = paper_material();
  const LabResult a = run_brazilian_test(m, small_disc(), 2);
  const LabResult b = run_brazilian_test(m, small_disc(), 2);
  INFO(a.message);
  REQUIRE(a.ok());
  for (const auto& [name, p] : a.properties) CHECK(b.properties.at(name).value == p.value);
  CHECK(a.curve.rows == b.curve.rows);
  CHECK(a.tables.at("breaks").rows == b.tables.at("breaks").rows);
  const auto test = demcal::lab::brazilian_test(small_disc());
  const auto one = demcal::lab::run_lab_seeds("brazilian", test, m, {2, 3}, 1, 1);
  const auto two = demcal::lab::run_lab_seeds("brazilian", test, m, {2, 3}, 1, 2);
  CHECK(one.seeds[0].properties.at("tensile_strength").value == a.properties.at("tensile_strength").value);
  for (int k = 0; k < 2; ++k) CHECK(one.seeds[k].curve.rows == two.seeds[k].curve.rows);
}

TEST_CASE("Brazilian hard cases end cleanly", "[lab][brazilian]") {
  const DemMaterial paper = paper_material();
  SECTION("zero bond strength: the unbonded disc collapses while relaxing and the test says so") {
    DemMaterial m = paper;
    m.bond.tensile_strength = 0.0;
    m.bond.shear_strength = 0.0;
    const LabResult r = run_brazilian_test(m, small_disc(), 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kSpecimenFailed);
    CHECK(r.message.find("did not hold together") != std::string::npos);
  }
  SECTION("a weak bond (1 % of the paper's strengths): a result or a clean end, never a NaN") {
    DemMaterial m = paper;
    m.bond.tensile_strength *= 0.01;
    m.bond.shear_strength *= 0.01;
    const LabResult r = run_brazilian_test(m, small_disc(), 1);
    check_sane(r);
    INFO(r.message);
    if (r.ok()) CHECK(r.properties.at("tensile_strength").value < 1e6);
  }
  SECTION("bond stiffness 1e4 x: stopped by the time-step guard or the World") {
    DemMaterial m = paper;
    m.bond.youngs_modulus *= 1e4;
    m.bond.shear_modulus *= 1e4;
    const LabResult r = run_brazilian_test(m, small_disc(), 1);
    check_sane(r);
    CHECK(r.status == LabResult::kUnstable);
  }
  SECTION("a disc of a handful of particles is invalid input") {
    BrazilianOptions o;
    o.diameter = 500.0;
    const LabResult r = run_brazilian_test(paper, o, 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kInvalidInput);
  }
  SECTION("invalid options") {
    BrazilianOptions o = small_disc();
    o.crack_band_half_width = 0.0;
    const LabResult r = run_brazilian_test(paper, o, 1);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("crack_band_half_width") != std::string::npos);
  }
}

TEST_CASE("demcal brazilian: summary keys, exit codes, --ucs adds the UCS / T ratio", "[lab][brazilian][cli]") {
  using demcal::testing::run_demcal;
  const auto dir = demcal::testing::scene_tmp_dir("lab_brazilian_cli");
  const std::string material = "'" DEMCAL_SOURCE_DIR "/data/materials/li2022.toml'";
  const std::string ucs = (dir / "ucs").string();
  REQUIRE(run_demcal("ucs " + material + " --width 1200 --height 2400 --no-figures --quiet --out '" + ucs +
                     "' > /dev/null") == 0);
  const std::string out = (dir / "bra").string();
  CHECK(run_demcal("brazilian " + material + " --diameter 1600 --seeds 2 --ucs '" + ucs + "/summary.json' --out '" +
                   out + "' > " + quoted(dir / "stdout.txt")) == 0);
  std::ifstream in(dir / "bra" / "summary.json");
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j.at("test") == "brazilian");
  CHECK(j.at("summary").at("tensile_strength").at("count") == 2);
  CHECK(j.at("summary").at("tensile_strength").at("unit") == "Pa");
  CHECK(j.at("seeds")[0].at("properties").contains("tensile_strength"));
  std::ifstream uin(dir / "ucs" / "summary.json");
  const nlohmann::json u = nlohmann::json::parse(uin);
  const double ratio = j.at("summary").at("ucs_to_tensile_ratio").at("mean").get<double>();
  CHECK(ratio == Approx(u.at("summary").at("ucs").at("mean").get<double>() /
                        j.at("summary").at("tensile_strength").at("mean").get<double>()));
  CHECK(ratio > 1.0);
  CHECK(demcal::testing::read_text(dir / "stdout.txt").find("UCS / tensile strength = ") != std::string::npos);
  for (const char* f : {"material.toml", "curves/brazilian_seed1.csv", "curves/brazilian_seed1_breaks.csv",
                        "curves/brazilian_seed2_particles.csv", "force_displacement.png", "fracture.png"})
    CHECK(std::filesystem::exists(dir / "bra" / f));

  // Bad input: exit 2 (a bad material file, a --ucs summary that is missing, of another test
  // or of another material).
  demcal::testing::write_text(dir / "bad.toml", "name = \"x\"\n[contact]\nshear_modulus = -1\n");
  CHECK(run_demcal("brazilian " + quoted(dir / "bad.toml") + " --no-figures 2> /dev/null") == 2);
  CHECK(run_demcal("brazilian " + material + " --diameter 1600 --no-figures --ucs " +
                   quoted(dir / "nothing.json") + " 2> /dev/null") == 2);
  CHECK(run_demcal("brazilian " + material + " --diameter 1600 --no-figures --ucs '" + out +
                   "/summary.json' 2> /dev/null") == 2);
  DemMaterial other = paper_material();
  other.bond.tensile_strength *= 2.0;
  demcal::biaxial::write_material_file(other, dir / "other.toml");
  CHECK(run_demcal("brazilian " + quoted(dir / "other.toml") + " --diameter 1600 --no-figures --ucs '" + ucs +
                   "/summary.json' 2> " + quoted(dir / "err.txt")) == 2);
  CHECK(demcal::testing::read_text(dir / "err.txt").find("differs") != std::string::npos);
}
