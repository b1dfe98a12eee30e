// The angle-of-repose test (experiments/lab/repose_test.h): the surface and flank kernels on
// synthetic heaps of known angles, the rest and unbalanced-force measures against hand values,
// the physics of the collapse (steeper heaps with more friction, a nearly flat one without),
// determinism across thread counts, the hard cases and the command (apps/lab_command.h, run
// in-process: its parser and runner, the same functions `demcal repose` calls).
//
// Material: the companion paper's sand (Li et al. 2021, /work/shared/docs/li2021-sand.md) built
// in code: linear springs 1.5e4 N/m per particle, radii 0.1-0.3 mm, areal density 1300
// kg/m^2, no rotation, local damping 0.4, t = 1 m. Block: 1.2 cm x 0.5 cm (372 discs, about
// 1 s a test at friction 0.3 and 3 s at 0.1 on one core) instead of the default 10 cm x 2.5 cm
// (about 15,500 discs). Its angles (seed 1: 47.0 deg at friction 0.3, 9.5 deg at 0.1) are those
// of the 3 cm x 1 cm block (42.2, 10.6 deg) and of the default block within the flank-to-flank
// scatter of a small heap (docs/lab-tests.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lab_support.h"
#include "apps/lab_command.h"
#include "experiments/lab/lab_test.h"
#include "experiments/lab/repose_test.h"
#include "experiments/material/material_file.h"
#include "solver/world.h"
#include "test_scene_support.h"

using demcal::Vec2;
using demcal::lab::fit_heap;
using demcal::lab::HeapFit;
using demcal::lab::LabResult;
using demcal::lab::ReposeOptions;
using demcal::lab::run_repose_test;
using demcal::lab::surface_profile;
using demcal::lab::SurfaceProfile;
using demcal::material::DemMaterial;

namespace {

constexpr double kPi = 3.14159265358979323846;

DemMaterial sand() {
  DemMaterial m;
  m.name = "sand";
  m.contact = demcal::ContactLaw::kLinear;
  m.linear_stiffness = demcal::LinearStiffness::kGiven;
  m.normal_stiffness = 1.5e4;
  m.shear_stiffness = 1.5e4;
  m.density = 1.3e3;
  m.mass_model = demcal::MassModel::kAreal;
  m.friction = 0.3;
  m.damping = demcal::DampingType::kLocal;
  m.damping_coefficient = 0.4;
  m.rotation = false;
  m.sizes = {{1.0e-4, 1.0 / 3.0}, {2.0e-4, 1.0 / 3.0}, {2.5e-4, 1.0 / 6.0}, {3.0e-4, 1.0 / 6.0}};
  m.thickness_rule = demcal::material::ThicknessRule::kGiven;
  m.thickness = 1.0;
  m.bonded = false;
  return m;
}

ReposeOptions small_block(double friction) {
  ReposeOptions o;
  o.width = 0.012;
  o.height = 0.005;
  o.friction = friction;
  return o;
}

void check_sane(const LabResult& r) { demcal::testing::check_lab_result_sane(r); }

// The small block at friction 0.3 and 0.1, seed 1, one thread (shared by several cases).
const LabResult& result_at(double friction) {
  static const LabResult r03 = run_repose_test(sand(), small_block(0.3), 1);
  static const LabResult r01 = run_repose_test(sand(), small_block(0.1), 1);
  return friction == 0.3 ? r03 : r01;
}

double angle(const LabResult& r) { return r.properties.at("repose_angle_deg").value; }

// A heap on y = base_y: toe at x = 0, left flank up to the crest plateau of height h, right
// flank down; one disc of radius rad per bin whose top is the surface at its centre, and
// smaller discs under it.
struct Trapezoid {
  double base_y = 0.1, h = 0.01, left_deg = 30.0, right_deg = 45.0, plateau = 0.01;
  double left_run() const { return h / std::tan(left_deg * kPi / 180.0); }
  double right_run() const { return h / std::tan(right_deg * kPi / 180.0); }
  double length() const { return left_run() + plateau + right_run(); }
  double surface(double x) const {
    if (x <= 0.0 || x >= length()) return 0.0;
    if (x < left_run()) return x * std::tan(left_deg * kPi / 180.0);
    if (x <= left_run() + plateau) return h;
    return (length() - x) * std::tan(right_deg * kPi / 180.0);
  }
};

}  // namespace

TEST_CASE("surface_profile and fit_heap: a trapezoid's flank angles exactly", "[lab][repose]") {
  const Trapezoid t;
  const double bin = 2.0e-4, rad = 5.0e-5;
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (double x = 0.5 * bin; x < t.length(); x += bin) {
    const double top = t.surface(x);
    centres.push_back({x, t.base_y + top - rad});
    radii.push_back(rad);
    for (double y = t.base_y + 0.5 * rad; y < t.base_y + top - 2.0 * rad; y += 2.0 * rad) {
      centres.push_back({x, y});
      radii.push_back(0.5 * rad);
    }
  }
  centres.push_back({t.length() + 1.0, t.base_y});  // outside the profile: left out
  radii.push_back(rad);
  const SurfaceProfile p = surface_profile(centres, radii, t.base_y, 0.0, t.length(), bin);
  REQUIRE(p.size() == static_cast<int>(std::ceil(t.length() / bin)));
  CHECK(p.x[0] == Approx(0.5 * bin));
  for (int k = 0; k + 1 < p.size(); ++k) {
    INFO("bin " << k);
    CHECK(p.height[k] == Approx(t.surface(p.x[k])).margin(1e-12));
  }
  const HeapFit h = fit_heap(p, 0.15, 0.85, 3);
  INFO(h.message);
  REQUIRE(h.ok());
  CHECK(h.height == Approx(t.h).epsilon(1e-12));
  CHECK(h.left.angle_deg == Approx(30.0).margin(1e-9));
  CHECK(h.right.angle_deg == Approx(45.0).margin(1e-9));
  CHECK(h.angle_deg == Approx(37.5).margin(1e-9));
  CHECK(h.left.r_squared == Approx(1.0).margin(1e-12));
  CHECK(h.left.rms_residual < 1e-12);
  // Only the points between 15 and 85 % of the height: the flank's middle 70 %.
  CHECK(h.left.x_min >= 0.15 * t.left_run() - 1e-12);
  CHECK(h.left.x_max <= 0.85 * t.left_run() + 1e-12);
  CHECK(h.left.points == Approx(0.7 * t.left_run() / bin).margin(2));
  CHECK(h.right.line.slope < 0.0);
  // The deposit: every bin, from the first particle's left edge to the last one's right edge.
  CHECK(h.first_bin == 0);
  CHECK(h.last_bin == p.size() - 1);
  CHECK(h.width == Approx(p.right_edge.back() - p.left_edge.front()));
}

TEST_CASE("fit_heap on a packed heap of discs: the angle within a degree", "[lab][repose]") {
  // Rows of touching discs (a triangular lattice) filling a symmetric 35 degree heap.
  const double rad = 2.0e-4, slope = std::tan(35.0 * kPi / 180.0), half = 0.02;
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (int row = 0;; ++row) {
    const double y = rad + row * std::sqrt(3.0) * rad;
    if (y > half * slope) break;
    for (double x = -half + (row % 2) * rad; x <= half; x += 2.0 * rad)
      if (y + rad <= slope * (half - std::abs(x)) + rad) {
        centres.push_back({x, y});
        radii.push_back(rad);
      }
  }
  const SurfaceProfile p = surface_profile(centres, radii, 0.0, -0.03, 0.03, 2.0 * rad);
  const HeapFit h = fit_heap(p, 0.15, 0.85, 3);
  INFO(h.message);
  REQUIRE(h.ok());
  CHECK(h.left.angle_deg == Approx(35.0).margin(1.0));
  CHECK(h.right.angle_deg == Approx(35.0).margin(1.0));
  CHECK(h.left.r_squared > 0.98);
}

TEST_CASE("fit_heap: no heap, or a vertical face, is reported, not fitted", "[lab][repose]") {
  const SurfaceProfile empty = surface_profile({}, {}, 0.0, 0.0, 0.01, 1e-3);
  const HeapFit none = fit_heap(empty, 0.15, 0.85, 3);
  CHECK_FALSE(none.ok());
  CHECK(std::isnan(none.angle_deg));
  CHECK(none.message.find("no particle") != std::string::npos);
  // A rectangular block: every bin at full height, no flank points.
  std::vector<Vec2> centres;
  std::vector<double> radii;
  for (int k = 0; k < 10; ++k) {
    centres.push_back({(k + 0.5) * 1e-3, 0.0095});
    radii.push_back(5e-4);
  }
  const HeapFit block = fit_heap(surface_profile(centres, radii, 0.0, 0.0, 0.01, 1e-3), 0.15, 0.85, 3);
  CHECK_FALSE(block.ok());
  CHECK(block.height == Approx(0.01));
  CHECK(block.message.find("left flank has 0 surface points") != std::string::npos);
  CHECK(block.message.find("right flank") != std::string::npos);
  CHECK(surface_profile(centres, radii, 0.0, 0.0, 0.01, 0.0).size() == 0);
}

TEST_CASE("weight_stress, rest_ratio, gravity_unbalanced_force_ratio: hand values", "[lab][repose]") {
  // Areal masses: mass per disc area = rho_A; 0.82 x 1300 kg/m^2 x 10 m/s^2 x 0.025 m / 1 m.
  CHECK(demcal::lab::weight_stress(sand(), 0.82, 10.0, 0.025) == Approx(266.5));
  // One disc of radius 1 cm at 1 m/s, free: K / (m g d) = 0.5 v^2 / (g 2 r) = 2.5; its
  // unbalanced force is its weight, with no contact: ratio 0.
  demcal::WorldSetup setup;
  setup.options.mass_model = demcal::MassModel::kAreal;
  setup.options.gravity = Vec2{0.0, -10.0};
  setup.materials = {sand().contact_material(0.3)};
  demcal::ParticleInit p;
  p.radius = 0.01;
  p.velocity = Vec2{1.0, 0.0};
  setup.particles = {p};
  demcal::World world(std::move(setup));
  CHECK(demcal::lab::rest_ratio(world, 10.0) == Approx(2.5));
  CHECK(demcal::lab::gravity_unbalanced_force_ratio(world, Vec2{0.0, -10.0}) == 0.0);
}

TEST_CASE("repose: friction 0.3 piles steeper than 0.1; the outputs of a collapse", "[lab][repose]") {
  const LabResult& r3 = result_at(0.3);
  const LabResult& r1 = result_at(0.1);
  check_sane(r3);
  check_sane(r1);
  INFO("mu 0.3: " << r3.message << "; mu 0.1: " << r1.message);
  REQUIRE(r3.ok());
  REQUIRE(r1.ok());
  INFO("angles " << angle(r3) << " and " << angle(r1) << " deg");
  // The companion paper: about 40 and 10 degrees.
  CHECK(angle(r3) > angle(r1) + 8.0);
  CHECK(angle(r3) > 20.0);
  CHECK(angle(r3) < 60.0);
  for (const LabResult* r : {&r3, &r1}) {
    CHECK(r->test == "repose");
    CHECK(r->particles > 300);
    const double left = r->properties.at("repose_angle_left_deg").value;
    const double right = r->properties.at("repose_angle_right_deg").value;
    CHECK(r->properties.at("repose_angle_deg").value == Approx(0.5 * (left + right)));
    CHECK(r->properties.at("repose_angle_deg").unit == "deg");
    CHECK(r->properties.at("heap_height").unit == "m");
    // The heap is lower and wider than the block; no higher than it.
    CHECK(r->properties.at("heap_height").value <= r->run.at("block_height").value + 1e-9);
    CHECK(r->properties.at("heap_width").value > r->run.at("block_width").value);
    CHECK(r->run.at("settled").value == 1.0);
    CHECK(r->run.at("bonds_ignored").value == 0.0);
    CHECK(r->run.at("fit_left_points").value >= 3.0);
    CHECK(r->run.at("fit_left_r_squared").value > 0.8);
    CHECK(r->run.at("dt").value == Approx(0.4 * r->run.at("dt_critical").value));
    CHECK(r->curve.column("x[m]") == 0);
    CHECK(r->curve.column("surface_height[m]") == 1);
    CHECK(r->tables.at("particles").rows.size() ==
          static_cast<std::size_t>(r->run.at("particles_final").value));
    CHECK(r->run.at("particles_final").value + r->run.at("particles_lost").value == r->particles);
    CHECK(r->particle_steps_per_second > 0.0);
  }
  // The weaker friction spreads the heap wider and lower.
  CHECK(r1.properties.at("heap_width").value > r3.properties.at("heap_width").value);
}

TEST_CASE("repose: without friction the heap spreads nearly flat and never rests", "[lab][repose][slow]") {
  ReposeOptions o = small_block(0.0);
  o.max_collapse_time = 3.0;
  const LabResult r = run_repose_test(sand(), o, 1);
  check_sane(r);
  INFO(r.message);
  // Frictionless grains on a frictionless base spread to its ends and pour off them: no rest
  // within max_collapse_time (3 s here, 4-6 s of computing), the angle then a few degrees.
  CHECK(r.status == LabResult::kNotFinished);
  CHECK(r.message.find("frictionless grains") != std::string::npos);
  CHECK(angle(r) < 5.0);
  CHECK(r.properties.at("heap_height").value < 0.5 * r.run.at("block_height").value);
  CHECK(r.run.at("particles_lost").value > 0.0);
}

TEST_CASE("repose: the same seed gives bitwise the same heap on 1 and 2 threads", "[lab][repose]") {
  const LabResult& one = result_at(0.3);
  ReposeOptions o = small_block(0.3);
  o.threads = 2;
  const LabResult two = run_repose_test(sand(), o, 1);
  REQUIRE(two.ok());
  CHECK(angle(two) == angle(one));
  for (const auto& [name, p] : one.properties) CHECK(two.properties.at(name).value == p.value);
  CHECK(two.curve.rows == one.curve.rows);
  CHECK(two.tables.at("particles").rows == one.tables.at("particles").rows);
  CHECK(two.steps == one.steps);
}

TEST_CASE("repose hard cases end cleanly: stiff contacts, a tiny block, bad options and material",
          "[lab][repose]") {
  SECTION("contact stiffness 1e12 N/m: the time step limit ends the test before the collapse") {
    DemMaterial m = sand();
    m.normal_stiffness = m.shear_stiffness = 1e12;
    const LabResult r = run_repose_test(m, small_block(0.3), 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kNotFinished);
    CHECK(r.message.find("time step limit") != std::string::npos);
    CHECK(r.message.find("max_steps") != std::string::npos);
    CHECK(r.steps == 0);
    CHECK(r.seconds < 1.0);  // found before the block is built
  }
  SECTION("a block of a handful of particles is invalid input, nothing run") {
    ReposeOptions o;
    o.width = 0.004;
    o.height = 0.002;
    const LabResult r = run_repose_test(sand(), o, 1);
    INFO(r.message);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("min_particles") != std::string::npos);
    CHECK(r.properties.empty());
    CHECK(r.steps == 0);
  }
  SECTION("invalid options and material are reported, never thrown") {
    ReposeOptions o = small_block(0.3);
    o.fit_low_fraction = 0.9;
    LabResult r = run_repose_test(sand(), o, 1);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("fit_low_fraction") != std::string::npos);
    o = small_block(-0.1);
    r = run_repose_test(sand(), o, 1);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("friction") != std::string::npos);
    o = small_block(0.3);
    o.base_length = 0.01;  // shorter than the block
    CHECK(run_repose_test(sand(), o, 1).message.find("base_length") != std::string::npos);
    DemMaterial m = sand();
    m.density = -1.0;
    r = run_repose_test(m, small_block(0.3), 1);
    CHECK(r.status == LabResult::kInvalidInput);
    CHECK(r.message.find("material") != std::string::npos);
  }
  SECTION("the step limit ends the test as not finished") {
    ReposeOptions o = small_block(0.3);
    o.max_steps = 3000;
    o.min_collapse_time = 1e-3;
    o.rest_window = 0.0;
    const LabResult r = run_repose_test(sand(), o, 1);
    check_sane(r);
    INFO(r.message);
    CHECK(r.status == LabResult::kNotFinished);
    CHECK(r.message.find("max_steps") != std::string::npos);
    CHECK(r.steps == 3000);
  }
}

namespace {

// `demcal repose ARGS` in-process: the command's parser and runner (apps/lab_command.h); a
// command-line error is exit code 2 as in apps/demcal.cpp.
int repose_command(const std::vector<std::string>& args, std::string* out_text, std::string* err_text) {
  CLI::App app{"demcal"};
  demcal::cli::ReposeArguments a;
  demcal::cli::add_repose_command(app, a);
  std::vector<std::string> argv = {"repose"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::reverse(argv.begin(), argv.end());  // CLI11 takes the arguments last first
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    *err_text = e.what();
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  std::ostringstream out, err;
  const int code = demcal::cli::run_repose_command(a, out, err);
  *out_text = out.str();
  *err_text = err.str();
  return code;
}

}  // namespace

TEST_CASE("demcal repose: exit codes, the file or option named, summary.json complete", "[lab][repose][cli]") {
  const auto dir = demcal::testing::scene_tmp_dir("lab_repose_cli");
  const std::string material = (dir / "sand.toml").string();
  demcal::material::write_material_file(sand(), material, "the companion paper's sand (test)");
  std::string out, err;

  CHECK(repose_command({(dir / "missing.toml").string()}, &out, &err) == 2);
  CHECK(err.find("missing.toml") != std::string::npos);
  CHECK(repose_command({material, "--frcition", "0.2"}, &out, &err) == 2);
  CHECK(err.find("--frcition") != std::string::npos);
  CHECK(repose_command({material, "--friction", "-1"}, &out, &err) == 2);
  CHECK(err.find("--friction") != std::string::npos);
  CHECK(repose_command({material, "--width", "0.004", "--height", "0.002", "--no-figures", "--quiet", "--out",
                        (dir / "tiny").string()},
                       &out, &err) == 2);
  CHECK(err.find("min_particles") != std::string::npos);

  const std::string run = (dir / "repose").string();
  REQUIRE(repose_command({material, "--width", "0.012", "--height", "0.005", "--friction", "0.3", "--out", run}, &out,
                         &err) == 0);
  INFO(out << err);
  std::ifstream in(dir / "repose" / "summary.json");
  REQUIRE(in);
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j.at("test") == "repose");
  CHECK(j.at("status") == "ok");
  CHECK(j.at("all_finished").get<bool>());
  for (const char* key : {"repose_angle_deg", "repose_angle_left_deg", "repose_angle_right_deg", "heap_height",
                          "heap_width"}) {
    INFO(key);
    CHECK(j.at("summary").at(key).at("count") == 1);
    CHECK(j.at("seeds")[0].at("properties").contains(key));
  }
  CHECK(j.at("summary").at("repose_angle_deg").at("unit") == "deg");
  CHECK(j.at("options").at("friction").at("value") == 0.3);
  CHECK(j.at("options").at("base_friction").at("value").is_null());
  for (const char* key : {"dt", "settling_steps", "collapse_steps", "particles_lost", "fit_left_rms_residual",
                          "fit_right_r_squared"})
    CHECK(j.at("seeds")[0].at("run").contains(key));
  // The command runs the library's test: bitwise the same angle.
  CHECK(j.at("seeds")[0].at("properties").at("repose_angle_deg").at("value").get<double>() ==
        angle(result_at(0.3)));
  for (const char* f : {"material.toml", "curves/repose_seed1.csv", "curves/repose_seed1_particles.csv",
                        "curves/repose_seed1_history.csv", "heap.png"})
    CHECK(std::filesystem::exists(dir / "repose" / f));
  CHECK_FALSE(std::filesystem::exists(dir / "repose" / "summary.json.tmp"));
  CHECK(demcal::testing::read_text(dir / "repose" / "curves" / "repose_seed1.csv").find("x[m],surface_height[m]") !=
        std::string::npos);
  CHECK(out.find("repose_angle_deg") != std::string::npos);

  // A run that cannot finish: exit 3, the summary still written.
  CHECK(repose_command({material, "--width", "0.012", "--height", "0.005", "--max-time", "0.01", "--no-figures",
                        "--quiet", "--out", run + "_short"},
                       &out, &err) == 3);
  std::ifstream shorter(dir / "repose_short" / "summary.json");
  REQUIRE(shorter);
  const nlohmann::json s = nlohmann::json::parse(shorter);
  CHECK(s.at("seeds")[0].at("status") == "not_finished");
  CHECK_FALSE(s.at("all_finished").get<bool>());
}

TEST_CASE("repose of the companion paper's sand, 3 cm x 1 cm block: about 40 deg at 0.3, 10 at 0.1",
          "[lab][repose][slow]") {
  // 1,861 discs; 30 s for both on one core. The default block (15,506 discs, 4-7 min a seed)
  // is measured in docs/lab-tests.md.
  ReposeOptions o = small_block(0.3);
  o.width = 0.03;
  o.height = 0.01;
  const LabResult steep = run_repose_test(sand(), o, 1);
  o.friction = 0.1;
  const LabResult flat = run_repose_test(sand(), o, 1);
  for (const LabResult* r : {&steep, &flat}) {
    check_sane(*r);
    INFO(r->message);
    REQUIRE(r->ok());
    CHECK(r->particles > 1800);
  }
  INFO("angles " << angle(steep) << " and " << angle(flat) << " deg");
  CHECK(angle(steep) > 35.0);
  CHECK(angle(steep) < 50.0);
  CHECK(angle(flat) > 5.0);
  CHECK(angle(flat) < 16.0);
}
