// The snapshot analysis of the shortening model (experiments/shortening): the wedge geometry of
// Li et al. 2022 section 9 on synthetic piles whose crest, toe and slope are known, the flat
// initial layer, the failure statuses, the snapshot reader's errors, and the paper's 21
// snapshots (../shared/data/li2022/snapshots) end to end through wedge.csv and summary.json.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/scene/particle_file.h"
#include "experiments/analysis/analysis_report.h"
#include "experiments/analysis/snapshot_series.h"
#include "experiments/analysis/wedge_geometry.h"
#include "shared_data.h"
#include "test_scene_support.h"

using demcal::Vec2;
using demcal::analysis::analyze_snapshot_folder;
using demcal::analysis::measure_wedge;
using demcal::analysis::read_snapshot_series;
using demcal::analysis::ShorteningAnalysis;
using demcal::analysis::ShorteningAnalysisOptions;
using demcal::analysis::SlopeTrimCount;
using demcal::analysis::SnapshotFormat;
using demcal::analysis::SnapshotSeries;
using demcal::analysis::WedgeGeometry;
using demcal::analysis::WedgeOptions;
using demcal::testing::read_lines;
using demcal::testing::read_text;
using demcal::testing::scene_tmp_dir;
using demcal::testing::write_text;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
const ShorteningAnalysisOptions kDefaults;  // the paper's

// The surface of a wedge against a wall at x = 0 on a flat layer: top(x) = base + rise (1 - x /
// foot) for x < foot, base beyond.
struct Profile {
  double base = 1000.0;   // [m] flat layer thickness
  double rise = 2000.0;   // [m] wedge height above the layer at the wall
  double foot = 4900.0;   // [m] x where the slope meets the layer
  double length = 20000.0;  // [m] model length
  double top(double x) const { return x < foot ? base + rise * (1.0 - x / foot) : base; }
  double angle_deg() const { return std::atan(rise / foot) * kDeg; }
};

// Exact pile: a square lattice of centres (spacing 100 m) below the profile, and one centre
// exactly on the profile at the middle of each 200 m column, so that the surface points are on
// the profile and the toe is the kink at x = foot (a column middle).
std::vector<Vec2> exact_pile(const Profile& p) {
  std::vector<Vec2> c;
  for (double x = 50.0; x < p.length; x += 100.0)
    for (double y = 50.0; y < p.top(x) - 60.0; y += 100.0) c.emplace_back(x, y);
  for (double x = 100.0; x < p.length; x += 200.0) c.emplace_back(x, p.top(x));
  return c;
}

// Disc pile: hexagonal packing of touching discs of radius r (rows r sqrt 3 apart), every disc
// whose centre is below the profile kept; the wall's discs touch x = 0.
std::vector<Vec2> disc_pile(const Profile& p, double r) {
  std::vector<Vec2> c;
  const double row = r * std::sqrt(3.0);
  int k = 0;
  for (double y = r; y < p.base + p.rise; y += row, ++k)
    for (double x = r + (k % 2) * r; x < p.length - r; x += 2.0 * r)
      if (y <= p.top(x)) c.emplace_back(x, y);
  return c;
}

std::string paper_line(double x_km, double y_km, double r_km, int colour) {
  std::ostringstream s;
  s << "  " << x_km << "  " << y_km << "  " << r_km << "  " << colour << "\n";
  return s.str();
}

// A small snapshot in the paper's format: a flat layer with a bump near the wall.
std::string small_paper_snapshot(int columns) {
  std::string t;
  for (int i = 0; i < columns; ++i) {
    const double x = 0.1 + 0.2 * i;
    t += paper_line(x, 0.06, 0.06, 4);
    t += paper_line(x, i < 5 ? 1.0 - 0.15 * i : 0.25, 0.06, 5);
  }
  return t;
}

}  // namespace

TEST_CASE("wedge geometry: exact pile against a wall recovers crest, toe and slope", "[analysis]") {
  const Profile p;
  const std::vector<Vec2> c = exact_pile(p);
  const WedgeGeometry w = measure_wedge(c, 0.0);
  REQUIRE(w.ok());
  CHECK(w.message.empty());
  CHECK(w.warning.empty());
  // The crest: the first column's surface point, on the profile; the end point: the last
  // column left after dropping the column 19800..20000 m.
  CHECK(w.crest.x == Approx(100.0));
  CHECK(w.crest.y == Approx(p.top(100.0)));
  CHECK(w.end_point.x == Approx(19700.0));
  CHECK(w.toe.x == Approx(p.foot));
  CHECK(w.toe.y == Approx(p.base));
  CHECK(w.height == Approx(p.top(100.0)));
  CHECK(w.width == Approx(p.foot));
  CHECK(w.surface.size() == 99);
  // n = 25 points from x = 100 to 4900 m; the authors' script (the default) drops
  // floor(0.2 (n - 1)) = 4 at each end.
  CHECK(w.slope_points == 25);
  CHECK(w.trimmed_points == 4);
  CHECK(w.fit_points == 17);
  CHECK(w.fit_x_start == Approx(900.0));
  CHECK(w.fit_x_end == Approx(4100.0));
  CHECK(w.slope_angle_deg == Approx(p.angle_deg()).margin(1e-9));
  CHECK(w.fit_slope == Approx(-p.rise / p.foot));
  CHECK(w.fit_intercept == Approx(p.base + p.rise));

  // Section 9 of the brief as written counts points: floor(0.2 n) = 5.
  WedgeOptions written;
  written.trim_count = SlopeTrimCount::kPoints;
  const WedgeGeometry ws = measure_wedge(c, 0.0, written);
  REQUIRE(ws.ok());
  CHECK(ws.trimmed_points == 5);
  CHECK(ws.fit_points == 15);
  CHECK(ws.fit_x_start == Approx(1100.0));
  CHECK(ws.fit_x_end == Approx(3900.0));
  CHECK(ws.slope_angle_deg == Approx(p.angle_deg()).margin(1e-9));

  // Translation along x with the columns (one column width) moves crest and toe by as much.
  std::vector<Vec2> shifted = c;
  for (Vec2& v : shifted) v.x += 200.0;
  const WedgeGeometry wt = measure_wedge(shifted, 200.0);
  REQUIRE(wt.ok());
  CHECK(wt.toe.x == Approx(w.toe.x + 200.0));
  CHECK(wt.width == Approx(w.width));
  CHECK(wt.slope_angle_deg == Approx(w.slope_angle_deg).margin(1e-9));
}

TEST_CASE("wedge geometry: a pile of touching discs gives the slope within 0.25 deg", "[analysis]") {
  // A wedge of the paper's scale (5 km above a 2 km layer) of r = 60 m discs. Tolerances: the
  // surface points are lattice centres up to one row (r sqrt 3 = 104 m) below the profile, so
  // the crest is within a row plus the drop over a column (200 m tan(slope)) of the wall's
  // height, the toe within a row of the layer; the first point at the layer's level may lie up
  // to a row / tan(slope) before the foot, plus a column. For the slope, the worst case of
  // residuals in [0, row] is a 1.5 row / span error of tan (0.4-1.3 deg here); the row steps
  // average out and the error is under 0.1 deg, checked at 0.25 deg.
  for (const double angle : {8.0, 15.0, 20.0, 30.0}) {
    Profile p;
    p.base = 2000.0;
    p.rise = 5000.0;
    p.foot = p.rise / std::tan(angle / kDeg);
    p.length = std::max(30000.0, p.foot + 8000.0);
    const double row = 60.0 * std::sqrt(3.0);
    const double wall_x = -60.0;  // wall particle centres just left of the rock
    const WedgeGeometry w = measure_wedge(disc_pile(p, 60.0), wall_x);
    INFO("slope " << angle << " deg, foot " << p.foot << " m");
    REQUIRE(w.ok());
    CHECK(w.slope_angle_deg == Approx(angle).margin(0.25));
    CHECK(w.crest.x < 200.0);
    CHECK(w.crest.y == Approx(p.base + p.rise).margin(row + 200.0 * std::tan(angle / kDeg)));
    const double toe_margin = 200.0 + row / std::tan(angle / kDeg);
    CHECK(w.toe.x == Approx(p.foot).margin(toe_margin));
    CHECK(w.toe.y == Approx(p.base).margin(row));
    CHECK(w.width == Approx(p.foot - wall_x).margin(toe_margin));
  }
}

TEST_CASE("wedge geometry: statuses when no wedge can be measured", "[analysis]") {
  SECTION("no particle") {
    const WedgeGeometry w = measure_wedge(std::vector<Vec2>{}, 0.0);
    CHECK(w.status == WedgeGeometry::Status::kTooFewSurfacePoints);
    CHECK_THAT(w.message, Catch::Contains("at least 2"));
    CHECK(std::isnan(w.slope_angle_deg));
    CHECK(std::isnan(w.height));
  }
  SECTION("a perfectly flat lattice: the toe is the crest, no slope") {
    std::vector<Vec2> c;
    for (double x = 50.0; x < 10000.0; x += 100.0) c.emplace_back(x, 500.0);
    const WedgeGeometry w = measure_wedge(c, 0.0);
    CHECK(w.status == WedgeGeometry::Status::kTooFewSlopePoints);
    CHECK(w.slope_points == 1);
    CHECK_THAT(w.message, Catch::Contains("at least 2 are needed"));
    CHECK(std::isnan(w.slope_angle_deg));
    CHECK(std::isnan(w.crest.x));
    CHECK(std::isnan(w.width));
    CHECK(w.surface.size() == 49);  // kept for diagnosis
  }
  SECTION("a surface rising to the right: the crest is the end point") {
    std::vector<Vec2> c;
    for (double x = 100.0; x < 10000.0; x += 200.0) c.emplace_back(x, 1000.0 + 0.1 * x);
    const WedgeGeometry w = measure_wedge(c, 0.0);
    CHECK(w.status == WedgeGeometry::Status::kCrestAtEnd);
    CHECK_THAT(w.message, Catch::Contains("right-most"));
    CHECK(std::isnan(w.slope_angle_deg));
  }
  SECTION("a centre that is not finite") {
    std::vector<Vec2> c = exact_pile(Profile{});
    c[3].y = NAN;
    const WedgeGeometry w = measure_wedge(c, 0.0);
    CHECK(w.status == WedgeGeometry::Status::kInvalidInput);
    CHECK_THAT(w.message, Catch::Contains("centre 3"));
  }
  SECTION("invalid options") {
    WedgeOptions o;
    o.column_width = 0.0;
    std::string error;
    CHECK_FALSE(o.IsValid(&error));
    CHECK_THAT(error, Catch::Contains("column_width"));
    CHECK(measure_wedge(exact_pile(Profile{}), 0.0, o).status ==
          WedgeGeometry::Status::kInvalidOptions);
    o = WedgeOptions{};
    o.trim_fraction = 0.5;
    CHECK_FALSE(o.IsValid(&error));
  }
  SECTION("unknown moving wall: the width is NaN and the warning says so") {
    const WedgeGeometry w = measure_wedge(exact_pile(Profile{}), NAN);
    REQUIRE(w.ok());
    CHECK(std::isnan(w.width));
    CHECK_THAT(w.warning, Catch::Contains("no width"));
  }
}

TEST_CASE("wedge geometry: the flat initial layer of the paper", "[analysis]") {
  const auto dir = demcal::testing::li2022_dir();
  // The published initial model: x y r in m with the +1000 m offset.
  demcal::scene::ParticleFileOptions o;
  o.file = dir / "init5km_xyr.dat";
  o.format = demcal::scene::ParticleFileFormat::kXyr;
  o.offset = Vec2{-1000.0, -1000.0};
  std::vector<Vec2> c;
  for (const auto& p : demcal::scene::read_particle_file(o)) c.push_back(p.position);
  REQUIRE(c.size() == 18606);
  const WedgeGeometry w = measure_wedge(c, 0.0);
  REQUIRE(w.ok());
  // A layer trimmed at 5 km and settled: the surface is flat to the grain scale.
  CHECK(w.slope_angle_deg < 0.5);
  CHECK(w.height > 4900.0);
  CHECK(w.height < 5300.0);
  CHECK(w.toe_distance < 200.0);  // no relief: the "toe" is noise

  // The paper's first snapshot (km) says the same.
  const auto s = demcal::analysis::read_snapshot(dir / "snapshots" / "all_0000000001.txt",
                                                   SnapshotFormat::kPaperKm);
  std::vector<Vec2> c1;
  for (const auto& p : s.particles) c1.push_back(p.position);
  const WedgeGeometry w1 = measure_wedge(c1, 0.1);
  REQUIRE(w1.ok());
  CHECK(w1.slope_angle_deg < 0.5);
  CHECK(w1.height == Approx(w.height).margin(5.0));
}

TEST_CASE("snapshot series: bad folders and files give clear errors", "[analysis]") {
  const auto dir = scene_tmp_dir("shortening_bad_snapshots");
  auto error_of = [&](const std::string& name, const std::string& text) {
    const auto folder = dir / name;
    std::filesystem::create_directories(folder);
    write_text(folder / "all_0000000001.txt", small_paper_snapshot(20));
    write_text(folder / "all_0000010000.txt", text);
    const SnapshotSeries s = read_snapshot_series(folder);
    CHECK_FALSE(s.ok());
    CHECK(s.snapshots.empty());
    const ShorteningAnalysis a = analyze_snapshot_folder(folder, kDefaults);
    CHECK_FALSE(a.ok());
    CHECK(a.message == s.message);
    return s.message;
  };
  SECTION("missing folder") {
    const SnapshotSeries s = read_snapshot_series(dir / "nowhere");
    CHECK_FALSE(s.ok());
    CHECK_THAT(s.message, Catch::Contains("nowhere") && Catch::Contains("does not exist"));
  }
  SECTION("folder without snapshots") {
    write_text(dir / "none" / "notes.md", "no snapshot here\n");
    const SnapshotSeries s = read_snapshot_series(dir / "none");
    CHECK_FALSE(s.ok());
    CHECK_THAT(s.message, Catch::Contains("no *.txt snapshot"));
  }
  SECTION("empty file") {
    const std::string m = error_of("empty", "");
    CHECK_THAT(m, Catch::Contains("all_0000010000.txt") && Catch::Contains("no particle"));
  }
  SECTION("truncated file: the last line lost its colour") {
    const std::string m =
        error_of("truncated", paper_line(0.1, 0.06, 0.06, 4) + "   0.3000000   0.0600000  0.06");
    CHECK_THAT(m, Catch::Contains("all_0000010000.txt:2") &&
                      Catch::Contains("expected 4 values") && Catch::Contains("found 3"));
  }
  SECTION("truncated file: cut inside a line") {
    const std::string m = error_of("cut", paper_line(0.1, 0.06, 0.06, 4) + "   0.30000");
    CHECK_THAT(m, Catch::Contains("all_0000010000.txt:2") && Catch::Contains("found 1"));
  }
  SECTION("non-numeric value") {
    const std::string m =
        error_of("text", paper_line(0.1, 0.06, 0.06, 4) + "  0.3  abc  0.06  4\n");
    CHECK_THAT(m, Catch::Contains("all_0000010000.txt:2") && Catch::Contains("'y'") &&
                      Catch::Contains("\"abc\" is not a number"));
  }
  SECTION("non-integer colour") {
    const std::string m = error_of("colour", "  0.3  0.06  0.06  blue\n");
    CHECK_THAT(m, Catch::Contains("all_0000010000.txt:1") && Catch::Contains("colour"));
  }
}

TEST_CASE("snapshot series: file-name order, steps, differing particle counts", "[analysis]") {
  const auto dir = scene_tmp_dir("shortening_series");
  // Written out of order; one more column (two more particles) in the later snapshot.
  write_text(dir / "all_0000020000.txt", small_paper_snapshot(31));
  write_text(dir / "all_0000000001.txt", small_paper_snapshot(30));
  write_text(dir / "README.md", "ignored\n");
  const SnapshotSeries s = read_snapshot_series(dir);
  REQUIRE(s.ok());
  CHECK(s.format == SnapshotFormat::kPaperKm);
  REQUIRE(s.snapshots.size() == 2);
  CHECK(s.snapshots[0].name == "all_0000000001.txt");
  CHECK(s.snapshots[1].name == "all_0000020000.txt");
  CHECK(s.snapshots[0].step == 1);
  CHECK(s.snapshots[1].step == 20000);
  CHECK(s.snapshots[0].particles[1].position.y == Approx(1000.0));  // km -> m
  CHECK(s.snapshots[0].particles[1].colour == 5);
  CHECK(s.particle_counts_differ());
  CHECK(s.min_particles == 60);
  CHECK(s.max_particles == 62);
  CHECK_THAT(s.particle_count_note(), Catch::Contains("60 (all_0000000001.txt) to 62"));

  const ShorteningAnalysis a = analyze_snapshot_folder(dir, kDefaults);
  REQUIRE(a.ok());
  REQUIRE(a.rows.size() == 2);
  CHECK(a.rows[1].shortening == Approx(2000.0));  // 20000 steps x 0.1 m
  CHECK(a.rows[1].shortening_source == "step");
  CHECK(a.rows[1].wall_x == Approx(2000.0));
  REQUIRE(a.rows[0].wedge.ok());
  CHECK(a.rows[0].wedge.crest.y == Approx(1000.0));
  CHECK(a.rows[0].wedge.toe.x == Approx(1100.0));  // the first column at the flat level
  CHECK_THAT(a.warnings.front(), Catch::Contains("particle counts differ"));

  // The same from the series already read.
  const ShorteningAnalysis b = demcal::analysis::analyze_series(s, kDefaults);
  REQUIRE(b.ok());
  REQUIRE(b.rows.size() == 2);
  CHECK(b.rows[0].wedge.toe.x == a.rows[0].wedge.toe.x);
  CHECK(b.rows[1].wedge.slope_angle_deg == a.rows[1].wedge.slope_angle_deg);
  CHECK(b.last_particles.size() == 62);
}

TEST_CASE("snapshot series: demcal particles_<step>.csv snapshots with walls and an offset",
          "[analysis]") {
  const auto dir = scene_tmp_dir("shortening_csv");
  // Rock as the exact pile, with the authors' +1000 m offset; walls in their groups; the
  // moving wall at x = 1000 + 500 m.
  std::string t = "id,x[m],y[m],r[m],vx[m/s],vy[m/s],omega[rad/s],group,colour\n";
  int id = 0;
  auto add = [&](double x, double y, const std::string& group, int colour) {
    std::ostringstream l;
    l.precision(17);
    l << id++ << "," << x << "," << y << ",30,0,0,0," << group << "," << colour << "\n";
    t += l.str();
  };
  Profile p;
  for (const Vec2& c : exact_pile(p)) add(c.x + 1500.0, c.y + 1000.0, "rock", 4);
  for (double y = 1120.0; y < 8000.0; y += 160.0) add(1500.0, y, "left", 0);
  for (double y = 1120.0; y < 8000.0; y += 160.0) add(1500.0 + 20000.0, y, "right", 0);
  for (double x = 1000.0; x < 22000.0; x += 80.0) add(x, 1000.0, "bottom", 0);
  write_text(dir / "particles_0000005000.csv", t);
  write_text(dir / "timeseries.csv", "step,time[s]\n0,0\n");  // not a snapshot: ignored

  ShorteningAnalysisOptions o;
  o.origin = Vec2{1000.0, 1000.0};
  o.wedge.column_origin = 500.0;  // the columns start at the moving wall, as in exact_pile
  const ShorteningAnalysis a = analyze_snapshot_folder(dir, o);
  REQUIRE(a.ok());
  CHECK(a.format == SnapshotFormat::kCsv);
  REQUIRE(a.rows.size() == 1);
  const auto& r = a.rows[0];
  CHECK(r.step == 5000);
  CHECK(r.particles == static_cast<int>(exact_pile(p).size()));
  CHECK(r.wall_particles > 0);
  CHECK(r.wall_source == "moving_wall_group");
  CHECK(r.wall_x == Approx(500.0));
  CHECK(r.shortening == Approx(500.0));
  CHECK(r.shortening_source == "moving_wall");
  REQUIRE(r.wedge.ok());
  CHECK(r.wedge.toe.x == Approx(500.0 + p.foot));
  CHECK(r.wedge.width == Approx(p.foot));
  CHECK(r.wedge.height == Approx(p.top(100.0)));
  CHECK(r.wedge.slope_angle_deg == Approx(p.angle_deg()).margin(1e-9));
}

TEST_CASE("shortening analysis of the paper's 21 snapshots", "[analysis]") {
  const auto snapshots = demcal::testing::li2022_dir() / "snapshots";
  const ShorteningAnalysisOptions o;
  const ShorteningAnalysis a = analyze_snapshot_folder(snapshots, o);
  INFO(a.message);
  REQUIRE(a.ok());
  REQUIRE(a.rows.size() == 21);
  CHECK(a.wedges_found == 21);
  // README of the data: 18,606 particles at the start, 18,581 at the end.
  CHECK(a.max_particles == 18606);
  CHECK(a.min_particles == 18581);
  CHECK(a.rows.front().particles == 18606);
  CHECK(a.rows.back().particles == 18581);

  const auto out = scene_tmp_dir("shortening_paper");
  demcal::analysis::write_analysis_outputs(a, o, out);
  const std::vector<std::string> lines = read_lines(out / "wedge.csv");
  REQUIRE(lines.size() == 22);
  for (const char* column : {"snapshot", "crest_x[km]", "crest_y[km]", "toe_x[km]", "toe_y[km]",
                             "slope_angle[deg]", "height[km]", "width[km]", "particles[-]",
                             "shortening[km]"})
    CHECK_THAT("," + lines[0] + ",", Catch::Contains(std::string(",") + column + ","));
  CHECK(lines[0].rfind("snapshot,", 0) == 0);
  // File-name order: all_0000000001, all_0000010000, ..., all_0000200000.
  CHECK(lines[1].rfind("all_0000000001.txt,", 0) == 0);
  for (int km = 1; km <= 20; ++km) {
    char name[32];
    std::snprintf(name, sizeof name, "all_%010d.txt,", km * 10000);
    CHECK(lines[1 + km].rfind(name, 0) == 0);
    CHECK(a.rows[km].shortening == Approx(1000.0 * km));  // 10,000 steps of 0.1 m per km
    CHECK_THAT(lines[1 + km], Catch::EndsWith(",ok"));
  }
  const nlohmann::json summary = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(summary["snapshots"] == 21);
  CHECK(summary["wedges_found"] == 21);
  CHECK(summary["particles"]["counts_differ"] == true);
  CHECK(summary["last"]["snapshot"] == "all_0000200000.txt");
  CHECK(read_lines(out / "last_snapshot.csv").size() == 18582);

  // Golden values: an independent numpy implementation of section 9 (floor binning from x = 0)
  // on the same files gave these (km, deg): `angle` with the authors' script's trim count
  // k = floor(0.2 (n - 1)) (a re-implementation of Main_WedgeQuantization.m: ceil binning,
  // column 300 dropped), `angle_points` with section 9 as written, k = floor(0.2 n). They
  // differ where n, the surface points from crest to toe, is a multiple of 5: 45, 50, 55 and
  // 100 at 1, 5, 7 and 20 km (crest and toe are the same).
  struct Golden {
    int km;
    double crest_x, crest_y, toe_x, toe_y, angle, angle_points;
  };
  for (const Golden& g : {Golden{1, 3.1765953, 5.6128146, 11.8598731, 5.0402819, 3.733409, 4.173819},
                          Golden{9, 11.9485962, 8.9063766, 26.8528936, 5.2059833, 17.707378, 17.707378},
                          Golden{20, 23.9567034, 10.8828911, 43.7297932, 5.2472213, 13.796924, 13.742145}}) {
    const WedgeGeometry& w = a.rows[g.km].wedge;
    INFO("shortening " << g.km << " km");
    CHECK(w.crest.x == Approx(1000.0 * g.crest_x).margin(1e-3));
    CHECK(w.crest.y == Approx(1000.0 * g.crest_y).margin(1e-3));
    CHECK(w.toe.x == Approx(1000.0 * g.toe_x).margin(1e-3));
    CHECK(w.toe.y == Approx(1000.0 * g.toe_y).margin(1e-3));
    CHECK(w.slope_angle_deg == Approx(g.angle).margin(1e-5));
    CHECK(w.width == Approx(1000.0 * (g.toe_x - g.km)).margin(1e-3));
  }
  struct GoldenAngle {
    int km, n;
    double angle, angle_points;
  };
  ShorteningAnalysisOptions written = o;
  written.wedge.trim_count = SlopeTrimCount::kPoints;
  const ShorteningAnalysis aw = analyze_snapshot_folder(snapshots, written);
  REQUIRE(aw.ok());
  for (const GoldenAngle& g : {GoldenAngle{1, 45, 3.733409, 4.173819}, GoldenAngle{2, 37, 4.974244, 4.974244},
                               GoldenAngle{4, 51, 19.776812, 19.776812}, GoldenAngle{5, 50, 18.428089, 18.959511},
                               GoldenAngle{7, 55, 21.569008, 21.788883}, GoldenAngle{16, 103, 15.759239, 15.759239},
                               GoldenAngle{20, 100, 13.796924, 13.742145}}) {
    INFO("shortening " << g.km << " km");
    CHECK(a.rows[g.km].wedge.slope_points == g.n);
    CHECK(a.rows[g.km].wedge.slope_angle_deg == Approx(g.angle).margin(1e-5));
    CHECK(aw.rows[g.km].wedge.slope_angle_deg == Approx(g.angle_points).margin(1e-5));
  }

  // Plausibility. The wedge grows: its height rises at every km (5.2 km flat layer to about
  // 10.9 km), and it widens.
  for (int km = 1; km <= 20; ++km) CHECK(a.rows[km].wedge.height > a.rows[km - 1].wedge.height);
  CHECK(a.rows[0].wedge.slope_angle_deg < 0.5);  // the flat start
  CHECK(a.rows[20].wedge.width > a.rows[5].wedge.width + 5000.0);
  // Fig. 4c (9 km, read from the figure: 11 px per km): the wedge-width arrow runs from the
  // wall at 9 km to the toe at about 25.8 km; the height line is at about 9.4 km.
  CHECK(a.rows[9].wedge.toe.x == Approx(25800.0).margin(1500.0));
  CHECK(a.rows[9].wedge.height == Approx(9400.0).margin(600.0));
  // Section 1 of li2022-model.md: critical taper about 18 deg [paper]; with a flat base the
  // taper is the surface slope. Mean of the slope angle over 4-20 km of shortening.
  double mean = 0.0;
  for (int km = 4; km <= 20; ++km) mean += a.rows[km].wedge.slope_angle_deg / 17.0;
  CHECK(mean == Approx(18.0).margin(2.0));
  for (int km = 4; km <= 20; ++km) {
    CHECK(a.rows[km].wedge.slope_angle_deg > 12.0);
    CHECK(a.rows[km].wedge.slope_angle_deg < 24.0);
  }
}

TEST_CASE("the structure study's measures read known offsets and onset matches (structure_table.py)",
          "[shortening][analysis]") {
  // reports/shortening/structure/structure_table.py --self-test: a synthetic grain grid whose
  // hanging wall moves 0, 1 and 2.5 km up a 30 deg thrust (with a lost particle too), and the
  // matching of thrust onsets to the paper's 1, 4, 9, 16 km. Exit status 1 on any failure.
  const std::filesystem::path python = "/usr/bin/python3";
  const std::filesystem::path script = std::filesystem::path(DEMCAL_SOURCE_DIR) / "reports" / "shortening" /
                                       "structure" / "structure_table.py";
  REQUIRE(std::filesystem::exists(script));
  if (!std::filesystem::exists(python) || std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0) {
    WARN("structure_table.py not run: /usr/bin/python3 with numpy is not installed");
    return;
  }
  const std::string command = python.string() + " " + script.string() + " --self-test > /dev/null";
  CHECK(std::system(command.c_str()) == 0);
}
