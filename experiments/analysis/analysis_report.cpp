#include "experiments/analysis/analysis_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments/scene/config_error.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/json_number.h"
#include "experiments/analysis/csv_table.h"

namespace demcal::analysis {

namespace {

using ojson = nlohmann::ordered_json;

constexpr double kKmPerMetre = 1e-3;

// A length in km (or any number) with 10 significant digits: the paper's snapshots give 0.1 mm
// in km; "nan" when not finite.
std::string num(double v) { return csv_number(v); }

using scene::json_number;
ojson json_km(double metres) { return json_number(metres * kKmPerMetre); }



void finish(ShorteningAnalysis& a) {
  a.wedges_found = 0;
  a.min_particles = a.max_particles = a.rows.empty() ? 0 : a.rows.front().particles;
  for (const SnapshotWedge& r : a.rows) {
    if (r.wedge.ok()) ++a.wedges_found;
    a.min_particles = std::min(a.min_particles, r.particles);
    a.max_particles = std::max(a.max_particles, r.particles);
  }
  if (a.min_particles != a.max_particles)
    a.warnings.insert(a.warnings.begin(),
                      "particle counts differ: " + std::to_string(a.rows.front().particles) +
                          " (" + a.rows.front().snapshot + ") to " +
                          std::to_string(a.rows.back().particles) + " (" + a.rows.back().snapshot +
                          "), min " + std::to_string(a.min_particles) + ", max " +
                          std::to_string(a.max_particles));
}

void add_row(ShorteningAnalysis& a, const Snapshot& s, int index, bool last,
             const ShorteningAnalysisOptions& o) {
  SnapshotWedge row = analyze_snapshot(s, index, o);
  if (!row.wedge.ok())
    a.warnings.push_back(row.snapshot + ": no wedge (" + to_string(row.wedge.status) +
                         "): " + row.wedge.message);
  else if (!row.wedge.warning.empty())
    a.warnings.push_back(row.snapshot + ": " + row.wedge.warning);
  if (last) {
    a.last_particles.clear();
    for (const scene::ParticleRecord& p : s.particles) {
      if (is_wall_group(o.wall_groups, p.group)) continue;
      scene::ParticleRecord q = p;
      q.position = p.position - o.origin;
      a.last_particles.push_back(std::move(q));
    }
  }
  a.rows.push_back(std::move(row));
}

ojson wedge_json(const SnapshotWedge& r) {
  const WedgeGeometry& w = r.wedge;
  ojson j;
  j["snapshot"] = r.snapshot;
  j["step"] = r.step ? ojson(*r.step) : ojson(nullptr);
  j["shortening_km"] = json_km(r.shortening);
  j["shortening_source"] = r.shortening_source;
  j["particles"] = r.particles;
  j["status"] = to_string(w.status);
  if (!w.message.empty()) j["message"] = w.message;
  if (!w.warning.empty()) j["warning"] = w.warning;
  j["crest_km"] = {json_km(w.crest.x), json_km(w.crest.y)};
  j["toe_km"] = {json_km(w.toe.x), json_km(w.toe.y)};
  j["end_point_km"] = {json_km(w.end_point.x), json_km(w.end_point.y)};
  j["height_km"] = json_km(w.height);
  j["width_km"] = json_km(w.width);
  j["slope_angle_deg"] = json_number(w.slope_angle_deg);
  j["wall_x_km"] = json_km(r.wall_x);
  j["wall_source"] = r.wall_source;
  j["fit_slope"] = json_number(w.fit_slope);
  j["fit_intercept_km"] = json_km(w.fit_intercept);
  j["fit_x_km"] = {json_km(w.fit_x_start), json_km(w.fit_x_end)};
  j["slope_points"] = w.slope_points;
  j["fit_points"] = w.fit_points;
  return j;
}

}  // namespace

const char* to_string(ShorteningAnalysis::Status s) {
  switch (s) {
    case ShorteningAnalysis::Status::kOk: return "ok";
    case ShorteningAnalysis::Status::kInvalidInput: return "invalid_input";
  }
  return "?";
}

bool ShorteningAnalysisOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  std::string sub;
  if (!series.IsValid(&sub)) return fail("series: " + sub);
  if (!wedge.IsValid(&sub)) return fail("wedge: " + sub);
  if (!is_finite(origin)) return fail("origin must be finite [m]");
  if (!std::isfinite(initial_wall_x)) return fail("initial_wall_x must be finite [m]");
  if (length_unit != "km" && length_unit != "m") return fail("length_unit must be km or m");
  if (!(shortening_per_step > 0.0) || !std::isfinite(shortening_per_step))
    return fail("shortening_per_step must be > 0 and finite [m]");
  if (!(snapshot_interval > 0.0) || !std::isfinite(snapshot_interval))
    return fail("snapshot_interval must be > 0 and finite [m]");
  return true;
}

SnapshotWedge analyze_snapshot(const Snapshot& snapshot, int index,
                               const ShorteningAnalysisOptions& o) {
  SnapshotWedge row;
  row.snapshot = snapshot.name;
  row.step = snapshot.step;
  std::vector<Vec2> centres;
  centres.reserve(snapshot.particles.size());
  double wall_sum = 0.0;
  int wall_count = 0;
  for (const scene::ParticleRecord& p : snapshot.particles) {
    const Vec2 c = p.position - o.origin;
    if (!o.moving_wall_group.empty() && p.group == o.moving_wall_group) {
      wall_sum += c.x;
      ++wall_count;
    }
    if (is_wall_group(o.wall_groups, p.group)) {
      ++row.wall_particles;
      continue;
    }
    centres.push_back(c);
  }
  row.particles = static_cast<int>(centres.size());

  // The shortening from the step in the file name, else from the snapshot's index.
  auto shortening_from_step = [&] {
    if (snapshot.step) {
      row.shortening = static_cast<double>(*snapshot.step) * o.shortening_per_step;
      row.shortening_source = "step";
    } else {
      row.shortening = index * o.snapshot_interval;
      row.shortening_source = "index";
    }
  };
  if (!o.backstop_moves) {
    // A moving base under a fixed backstop: the wall stays, the shortening is the base's travel.
    row.wall_x = wall_count > 0 ? wall_sum / wall_count : o.initial_wall_x;
    row.wall_source = wall_count > 0 ? "moving_wall_group" : "initial_wall_x";
    shortening_from_step();
  } else if (wall_count > 0) {
    row.wall_x = wall_sum / wall_count;
    row.wall_source = "moving_wall_group";
    row.shortening = row.wall_x - o.initial_wall_x;
    row.shortening_source = "moving_wall";
  } else {
    shortening_from_step();
    row.wall_x = o.initial_wall_x + row.shortening;
    row.wall_source = "initial_wall_x+shortening";
  }
  row.wedge = measure_wedge(centres, row.wall_x, o.wedge);
  return row;
}

ShorteningAnalysis analyze_series(const SnapshotSeries& series,
                                  const ShorteningAnalysisOptions& options) {
  ShorteningAnalysis a;
  a.folder = series.folder;
  a.format = series.format;
  std::string error;
  if (!options.IsValid(&error)) {
    a.status = ShorteningAnalysis::Status::kInvalidInput;
    a.message = "invalid analysis options: " + error;
    return a;
  }
  if (!series.ok()) {
    a.status = ShorteningAnalysis::Status::kInvalidInput;
    a.message = series.message;
    return a;
  }
  for (std::size_t k = 0; k < series.snapshots.size(); ++k)
    add_row(a, series.snapshots[k], static_cast<int>(k), k + 1 == series.snapshots.size(), options);
  finish(a);
  return a;
}

ShorteningAnalysis analyze_snapshot_folder(const std::filesystem::path& folder,
                                           const ShorteningAnalysisOptions& options) {
  ShorteningAnalysis a;
  a.folder = folder;
  std::string error;
  if (!options.IsValid(&error)) {
    a.status = ShorteningAnalysis::Status::kInvalidInput;
    a.message = "invalid analysis options: " + error;
    return a;
  }
  try {
    const std::vector<std::filesystem::path> files =
        list_snapshot_files(folder, options.series, &a.format);
    for (std::size_t k = 0; k < files.size(); ++k)
      add_row(a, read_snapshot(files[k], a.format), static_cast<int>(k), k + 1 == files.size(),
              options);
  } catch (const scene::ConfigError& e) {
    ShorteningAnalysis failed;
    failed.folder = folder;
    failed.format = a.format;
    failed.status = ShorteningAnalysis::Status::kInvalidInput;
    failed.message = e.what();
    return failed;
  }
  finish(a);
  return a;
}

std::string wedge_csv(const ShorteningAnalysis& a, const std::string& length_unit) {
  const TableLengthUnit km{length_unit};
  std::string out = km.header(
      "snapshot,step[-],shortening[km],particles[-],crest_x[km],crest_y[km],toe_x[km],"
      "toe_y[km],height[km],width[km],slope_angle[deg],wall_x[km],toe_distance[km],"
      "surface_points[-],slope_points[-],fit_points[-],fit_slope[-],fit_intercept[km],"
      "fit_x_start[km],fit_x_end[km],status\n");
  for (const SnapshotWedge& r : a.rows) {
    const WedgeGeometry& w = r.wedge;
    append_csv_row(out, {
        r.snapshot,
        r.step ? std::to_string(*r.step) : "nan",
        km(r.shortening),
        std::to_string(r.particles),
        km(w.crest.x),
        km(w.crest.y),
        km(w.toe.x),
        km(w.toe.y),
        km(w.height),
        km(w.width),
        num(w.slope_angle_deg),
        km(r.wall_x),
        km(w.toe_distance),
        std::to_string(w.surface.size()),
        std::to_string(w.slope_points),
        std::to_string(w.fit_points),
        num(w.fit_slope),
        km(w.fit_intercept),
        km(w.fit_x_start),
        km(w.fit_x_end),
        to_string(w.status)});
  }
  return out;
}

std::string surface_csv(const ShorteningAnalysis& a, const std::string& length_unit) {
  const TableLengthUnit km{length_unit};
  std::string out = km.header("snapshot,shortening[km],x[km],y[km]\n");
  for (const SnapshotWedge& r : a.rows)
    for (const Vec2& p : r.wedge.surface)
      out += r.snapshot + "," + km(r.shortening) + "," + km(p.x) + "," + km(p.y) + "\n";
  return out;
}

std::string last_snapshot_csv(const ShorteningAnalysis& a, const std::string& length_unit) {
  const TableLengthUnit km{length_unit};
  std::string out = km.header("x[km],y[km],r[km],colour[-]\n");
  out.reserve(out.size() + a.last_particles.size() * 36);
  for (const scene::ParticleRecord& p : a.last_particles)
    out += km(p.position.x) + "," + km(p.position.y) + "," + km(p.radius) + "," +
           std::to_string(p.colour) + "\n";
  return out;
}

nlohmann::ordered_json analysis_summary_json(const ShorteningAnalysis& a,
                                             const ShorteningAnalysisOptions& o) {
  ojson j;
  j["analysis"] = "wedge geometry by the method of Li et al. 2022 (li2022-model.md section 9, "
                  "demsheng/Quantitative-wedge)";
  j["status"] = to_string(a.status);
  if (!a.message.empty()) j["message"] = a.message;
  j["snapshot_folder"] = a.folder.string();
  j["format"] = to_string(a.format);
  j["snapshots"] = a.rows.size();
  j["wedges_found"] = a.wedges_found;
  j["particles"] = {{"min", a.min_particles},
                    {"max", a.max_particles},
                    {"counts_differ", a.min_particles != a.max_particles}};
  ojson opt;
  opt["format"] = to_string(o.series.format);
  opt["paper_extension"] = o.series.paper_extension;
  opt["column_width_km"] = o.wedge.column_width * kKmPerMetre;
  opt["column_origin_km"] = o.wedge.column_origin * kKmPerMetre;
  opt["drop_last_column"] = o.wedge.drop_last_column;
  opt["trim_fraction"] = o.wedge.trim_fraction;
  opt["trim_count"] = to_string(o.wedge.trim_count);
  opt["origin_km"] = {o.origin.x * kKmPerMetre, o.origin.y * kKmPerMetre};
  opt["wall_groups"] = o.wall_groups;
  opt["moving_wall_group"] = o.moving_wall_group;
  opt["initial_wall_x_km"] = o.initial_wall_x * kKmPerMetre;
  opt["shortening_per_step_m"] = o.shortening_per_step;
  opt["snapshot_interval_km"] = o.snapshot_interval * kKmPerMetre;
  if (!o.backstop_moves) opt["backstop_moves"] = false;
  if (o.length_unit != "km") opt["length_unit_of_tables"] = o.length_unit;
  j["options"] = opt;
  j["outputs"] = {{"wedge_csv", "wedge.csv"},
                  {"surface_csv", "surface.csv"},
                  {"last_snapshot_csv", "last_snapshot.csv"}};
  j["last"] = a.rows.empty() ? ojson(nullptr) : wedge_json(a.rows.back());
  ojson failures = ojson::array();
  for (const SnapshotWedge& r : a.rows)
    if (!r.wedge.ok())
      failures.push_back({{"snapshot", r.snapshot},
                          {"status", to_string(r.wedge.status)},
                          {"message", r.wedge.message}});
  j["no_wedge"] = failures;
  j["warnings"] = a.warnings;
  return j;
}

void write_analysis_outputs(const ShorteningAnalysis& a, const ShorteningAnalysisOptions& o,
                            const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + dir.string() + ": " + ec.message());
  scene::write_file_atomically(dir / "wedge.csv", wedge_csv(a, o.length_unit));
  scene::write_file_atomically(dir / "surface.csv", surface_csv(a, o.length_unit));
  scene::write_file_atomically(dir / "last_snapshot.csv", last_snapshot_csv(a, o.length_unit));
  scene::write_file_atomically(dir / "summary.json", analysis_summary_json(a, o).dump(2) + "\n");
}

std::string wedge_table(const ShorteningAnalysis& a, const std::string& length_unit) {
  std::string t;
  char line[320];
  const TableLengthUnit unit{length_unit};
  const std::string& u = unit.name;
  std::snprintf(line, sizeof line, "%-22s %8s %17s %17s %8s %8s %7s %9s  %s\n", "snapshot",
                ("short." + u).c_str(), ("crest (x, y) " + u).c_str(),
                ("toe (x, y) " + u).c_str(), "height", "width", "slope", "particles", "status");
  t += line;
  for (const SnapshotWedge& r : a.rows) {
    const WedgeGeometry& w = r.wedge;
    const double s = unit.metres() ? 1.0 : kKmPerMetre;
    std::snprintf(line, sizeof line,
                  "%-22s %8.4f (%6.3f, %6.3f) (%6.3f, %6.3f) %8.3f %8.3f %7.2f %9d  %s\n",
                  r.snapshot.c_str(), r.shortening * s, w.crest.x * s, w.crest.y * s,
                  w.toe.x * s, w.toe.y * s, w.height * s, w.width * s, w.slope_angle_deg,
                  r.particles, to_string(w.status));
    t += line;
  }
  return t;
}

}  // namespace demcal::analysis
