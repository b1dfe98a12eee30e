// Particle file readers: csv (with units in the header), xyr with scale and offset, columns;
// and their errors, which name the particle file and the line.
#include "experiments/scene/particle_file.h"
#include "test_scene_support.h"

using demcal::scene::ParticleFileFormat;
using demcal::scene::ParticleFileOptions;
using demcal::scene::read_particle_file;
using demcal::testing::config_error_of;
using demcal::testing::scene_tmp_dir;
using demcal::testing::write_text;

namespace {

ParticleFileOptions options(const std::filesystem::path& file, ParticleFileFormat format) {
  ParticleFileOptions o;
  o.file = file;
  o.format = format;
  return o;
}

}  // namespace

TEST_CASE("csv particle files: required and optional columns, units in brackets", "[scene]") {
  const auto dir = scene_tmp_dir("particle_files_csv");
  write_text(dir / "a.csv",
             "# a comment line\n"
             "id, x[m], y[m], r[m], vx[m/s], group, colour\n"
             "0, 1.5, -2.0, 0.25, 3.0, piston, 7\n"
             "\n"
             "1, 2.5e1, 0.30000000000000004, 1e-3, 0, \"rock\", 0\n");
  const auto ps = read_particle_file(options(dir / "a.csv", ParticleFileFormat::kCsv));
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].position.x == 1.5);
  CHECK(ps[0].position.y == -2.0);
  CHECK(ps[0].radius == 0.25);
  CHECK(ps[0].velocity.x == 3.0);
  CHECK(ps[0].velocity.y == 0.0);  // column absent
  CHECK(ps[0].omega == 0.0);
  CHECK(ps[0].group == "piston");
  CHECK(ps[0].colour == 7);
  CHECK(ps[0].line == 3);
  CHECK(ps[1].position.x == 25.0);
  CHECK(ps[1].radius == 1e-3);  // read exactly: the shortest decimals of a snapshot round-trip
  CHECK(ps[1].position.y == 0.30000000000000004);
  CHECK(ps[1].position.y != 0.3);
  CHECK(ps[1].group == "rock");
  CHECK(ps[1].line == 5);
}

TEST_CASE("csv particle file errors name the file, column and line", "[scene]") {
  const auto dir = scene_tmp_dir("particle_files_csv_errors");
  auto error_of = [&](const std::string& text) {
    write_text(dir / "p.csv", text);
    return config_error_of(
        [&] { read_particle_file(options(dir / "p.csv", ParticleFileFormat::kCsv)); });
  };
  const std::string file = (dir / "p.csv").string();
  SECTION("empty file") {
    const auto e = error_of("");
    CHECK(e.file() == file);
    CHECK(std::string(e.what()).find("empty") != std::string::npos);
  }
  SECTION("header only") {
    const auto e = error_of("x,y,r\n");
    CHECK(std::string(e.what()).find("no particle") != std::string::npos);
  }
  SECTION("unknown column") {
    const auto e = error_of("x,y,radius\n0,0,1\n");
    CHECK(e.key() == "radius");
    CHECK(e.line() == 1);
  }
  SECTION("missing required column") {
    const auto e = error_of("x,y\n0,0\n");
    CHECK(e.key() == "r");
  }
  SECTION("a bad number") {
    const auto e = error_of("x,y,r\n0,0,1\n0,abc,1\n");
    CHECK(e.file() == file);
    CHECK(e.line() == 3);
  }
  SECTION("a radius <= 0") {
    const auto e = error_of("x,y,r\n0,0,1\n0,0,-1\n");
    CHECK(e.key() == "r");
    CHECK(e.line() == 3);
    CHECK(std::string(e.what()).find(file + ":3") != std::string::npos);
  }
}

TEST_CASE("xyr particle files with scale and offset (the paper's data)", "[scene]") {
  const auto dir = scene_tmp_dir("particle_files_xyr");
  write_text(dir / "model.txt",
             "       31.3576728       1.9498420  0.08     9 \n"
             "# comment\n"
             "        1.8158214       4.3594251  0.06\n"
             "\n");
  auto o = options(dir / "model.txt", ParticleFileFormat::kXyr);
  o.scale = 1000.0;
  o.offset = demcal::Vec2{1000.0, -500.0};
  o.default_colour = 4;
  const auto ps = read_particle_file(o);
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].position.x == Approx(1000.0 * 31.3576728 + 1000.0));
  CHECK(ps[0].position.y == Approx(1000.0 * 1.9498420 - 500.0));
  CHECK(ps[0].radius == Approx(80.0));
  CHECK(ps[0].colour == 9);
  CHECK(ps[1].colour == 4);  // no colour column: the default
  CHECK(ps[1].radius == Approx(60.0));
  CHECK(ps[1].line == 3);

  write_text(dir / "bad.txt", "1 2 3\n1 2\n");
  const auto e = config_error_of(
      [&] { read_particle_file(options(dir / "bad.txt", ParticleFileFormat::kXyr)); });
  CHECK(e.file() == (dir / "bad.txt").string());
  CHECK(e.line() == 2);
  write_text(dir / "empty.txt", "# nothing\n\n");
  const auto empty = config_error_of(
      [&] { read_particle_file(options(dir / "empty.txt", ParticleFileFormat::kXyr)); });
  CHECK(std::string(empty.what()).find("no particle") != std::string::npos);
}

TEST_CASE("columns particle files", "[scene]") {
  const auto dir = scene_tmp_dir("particle_files_columns");
  write_text(dir / "lammps.txt",
             "# id type r x y vx vy\n"
             "1 1 0.5 10 20 1 -1\n"
             "2 2 0.25 11 21 0 0\n");
  auto o = options(dir / "lammps.txt", ParticleFileFormat::kColumns);
  o.columns = {"id", "type", "r", "x", "y", "vx", "vy"};
  o.scale = 2.0;
  const auto ps = read_particle_file(o);
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].radius == 1.0);
  CHECK(ps[0].position.x == 20.0);
  CHECK(ps[0].position.y == 40.0);
  CHECK(ps[0].velocity.x == 2.0);
  CHECK(ps[0].velocity.y == -2.0);
  CHECK(ps[1].line == 3);

  o.columns = {"id", "type", "r", "x", "y", "vx"};  // 6 names, 7 values
  const auto e = config_error_of([&] { read_particle_file(o); });
  CHECK(e.line() == 2);
  o.columns = {"x", "y", "radius"};
  std::string err;
  CHECK_FALSE(o.IsValid(&err));
  CHECK(err.find("radius") != std::string::npos);
}

TEST_CASE("particle files in a scene resolve against the scene folder", "[scene]") {
  const auto dir = scene_tmp_dir("particle_files_scene");
  write_text(dir / "sub" / "balls.csv", "x,y,r,group\n0,0,0.01,left\n0.05,0,0.01,\n");
  const std::string scene = R"([simulation]
mass_model = "sphere"
dt = 1.0e-5
steps = 1
[[material]]
name = "rock"
contact = "linear"
normal_stiffness = 1.0e6
shear_stiffness = 5.0e5
density = 2500.0
friction = 0.5
[[particles]]
file = "balls.csv"
material = "rock"
scale = 2.0
offset = [1.0, 0.0]
[output]
dir = "results"
)";
  const auto d = demcal::scene::parse_scene(scene, dir / "sub" / "scene.toml");
  REQUIRE(d.setup.particles.size() == 2);
  CHECK(d.setup.particles[0].position.x == 1.0);
  CHECK(d.setup.particles[1].position.x == Approx(1.1));
  CHECK(d.setup.particles[1].radius == 0.02);
  CHECK(d.setup.groups[d.setup.particles[0].group].name == "left");
  CHECK(d.setup.groups[d.setup.particles[1].group].name == "rock");  // the default group
  CHECK(d.output.dir == (dir / "sub" / "results").lexically_normal());

  const auto missing = config_error_of([&] {
    demcal::scene::parse_scene(demcal::testing::replaced(scene, "balls.csv", "nope.csv"),
                               dir / "sub" / "scene.toml");
  });
  CHECK(missing.key() == "particles[0].file");
  CHECK(missing.line() == 13);
  CHECK(std::string(missing.what()).find("nope.csv") != std::string::npos);
  const auto no_format = config_error_of([&] {
    demcal::scene::parse_scene(demcal::testing::replaced(scene, "balls.csv", "balls.dat"),
                               dir / "sub" / "scene.toml");
  });
  CHECK(no_format.key() == "particles[0].format");
}
