// demcal._analyze: the analysis of `demcal analyze` (apps/analyze_options.h) from Python, from
// the same arguments through the same code, so it writes the same files into `out`, and
// returns what it found as numpy arrays. demcal/__init__.py wraps it as demcal.analyze (with a
// temporary folder when no `out` is given).
//
// Units: every length in metres and every stress in pascals, whatever the files use (the
// paper-scale files are in km and MPa); angles in degrees; strains dimensionless. Grids are
// (ny, nx) arrays, row j = cells j cell_size above the grid origin (index [j, i]).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analyze_options.h"
#include "py_bindings.h"
#include "py_options.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

using cli::AnalyzeArguments;

template <typename T, typename Row, typename Get>
py::array_t<T> column(const std::vector<Row>& rows, Get get) {
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < rows.size(); ++k) m(static_cast<py::ssize_t>(k)) = static_cast<T>(get(rows[k]));
  return a;
}

template <typename Row, typename Get>
py::array strings(const std::vector<Row>& rows, Get get) {
  py::list l;
  for (const Row& r : rows) l.append(py::str(get(r)));
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "object");
}

/// A per-cell vector as a (ny, nx) array.
template <typename T, typename V>
py::array_t<T> grid(const std::vector<V>& cells, int nx, int ny) {
  py::array_t<T> a({static_cast<py::ssize_t>(ny), static_cast<py::ssize_t>(nx)});
  auto m = a.template mutable_unchecked<2>();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx + i;
      m(j, i) = k < cells.size() ? static_cast<T>(cells[k]) : static_cast<T>(0);
    }
  return a;
}

py::object field_dict(const analysis::StrainField& f, int nx, int ny) {
  if (f.status == analysis::StrainField::Status::kNoParticles) return py::none();  // e.g. no increment yet
  py::dict d;
  d["status"] = analysis::to_string(f.status);
  d["message"] = f.message;
  d["volumetric"] = grid<double>(f.volumetric, nx, ny);
  d["distortional"] = grid<double>(f.distortional, nx, ny);
  d["rotation_deg"] = grid<double>(f.rotation_deg, nx, ny);
  d["particles"] = grid<int32_t>(f.particles, nx, ny);
  d["fitted_cells"] = f.fitted_cells;
  d["unfitted_cells"] = f.unfitted_cells;
  return d;
}

py::dict band_columns(const std::vector<analysis::ShearBand>& b, const std::string& prefix, py::dict d) {
  d[(prefix + "sense").c_str()] = strings(b, [](const analysis::ShearBand& x) { return analysis::to_string(x.sense); });
  d[(prefix + "dip_direction").c_str()] =
      strings(b, [](const analysis::ShearBand& x) { return analysis::to_string(x.dip_direction); });
  d[(prefix + "centroid_x").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.centroid.x; });
  d[(prefix + "centroid_y").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.centroid.y; });
  d[(prefix + "dip_deg").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.dip_deg; });
  d[(prefix + "length").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.length; });
  d[(prefix + "thickness").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.thickness; });
  d[(prefix + "area").c_str()] = column<double>(b, [](const analysis::ShearBand& x) { return x.area; });
  d[(prefix + "mean_abs_strain").c_str()] =
      column<double>(b, [](const analysis::ShearBand& x) { return x.mean_abs_strain; });
  d[(prefix + "max_abs_strain").c_str()] =
      column<double>(b, [](const analysis::ShearBand& x) { return x.max_abs_strain; });
  return d;
}

py::dict wedges_dict(const analysis::ShorteningAnalysis& r) {
  using analysis::SnapshotWedge;
  const auto& rows = r.rows;
  py::dict d;
  d["snapshot"] = strings(rows, [](const SnapshotWedge& w) { return w.snapshot; });
  d["step"] = column<int64_t>(rows, [](const SnapshotWedge& w) { return w.step ? *w.step : int64_t{-1}; });
  d["particles"] = column<int32_t>(rows, [](const SnapshotWedge& w) { return w.particles; });
  d["shortening"] = column<double>(rows, [](const SnapshotWedge& w) { return w.shortening; });
  d["wall_x"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wall_x; });
  d["found"] = column<bool>(rows, [](const SnapshotWedge& w) { return w.wedge.ok(); });
  d["height"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.height; });
  d["width"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.width; });
  d["slope_angle_deg"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.slope_angle_deg; });
  d["crest_x"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.crest.x; });
  d["crest_y"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.crest.y; });
  d["toe_x"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.toe.x; });
  d["toe_y"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.toe.y; });
  d["fit_slope"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.fit_slope; });
  d["fit_intercept"] = column<double>(rows, [](const SnapshotWedge& w) { return w.wedge.fit_intercept; });
  d["message"] = strings(rows, [](const SnapshotWedge& w) { return w.wedge.message; });
  return d;
}

py::list surfaces(const analysis::ShorteningAnalysis& r) {
  py::list l;
  for (const analysis::SnapshotWedge& w : r.rows) {
    const auto& s = w.wedge.surface;
    py::array_t<double> a({static_cast<py::ssize_t>(s.size()), py::ssize_t{2}});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t k = 0; k < s.size(); ++k) {
      m(static_cast<py::ssize_t>(k), 0) = s[k].x;
      m(static_cast<py::ssize_t>(k), 1) = s[k].y;
    }
    l.append(a);
  }
  return l;
}

py::object strain_dict(const cli::AnalyzeOutcome& res) {
  if (!res.fields) return py::none();
  const analysis::StrainAnalysis& s = res.strain;
  py::dict d;
  d["ok"] = s.ok();
  d["message"] = s.message;
  d["warnings"] = s.warnings;
  d["identity"] = s.identity;
  d["seconds"] = s.seconds;
  py::list snaps;
  for (const analysis::SnapshotStrain& x : s.snapshots) {
    py::dict e;
    e["snapshot"] = x.snapshot;
    e["shortening"] = x.shortening;
    e["wall_x"] = x.wall_x;
    e["particles"] = x.particles;
    e["matched_to_first"] = x.matched_to_first;
    const analysis::StrainGrid& g = x.grid;
    e["origin"] = py::make_tuple(g.origin.x, g.origin.y);
    e["cell_size"] = g.cell_size;
    e["nx"] = g.nx;
    e["ny"] = g.ny;
    e["occupied"] = grid<bool>(g.occupied, g.nx, g.ny);
    e["cumulative"] = field_dict(x.cumulative, g.nx, g.ny);
    e["incremental"] = field_dict(x.incremental, g.nx, g.ny);
    e["drawn_bands"] = band_columns(x.drawn_bands, "", py::dict());
    py::dict active = band_columns(x.active_bands, "", py::dict());
    active["fault"] = column<int32_t>(x.active_fault, [](int f) { return f; });
    e["active_bands"] = active;
    snaps.append(e);
  }
  d["snapshots"] = snaps;
  using analysis::TrackedFault;
  const auto& f = s.faults;
  py::dict faults;
  faults["id"] = column<int32_t>(f, [](const TrackedFault& t) { return t.id; });
  faults["label"] = strings(f, [](const TrackedFault& t) { return t.label; });
  faults["principal"] = column<bool>(f, [](const TrackedFault& t) { return t.principal; });
  faults["sense"] = strings(f, [](const TrackedFault& t) { return analysis::to_string(t.sense); });
  faults["onset_snapshot"] = column<int32_t>(f, [](const TrackedFault& t) { return t.onset_snapshot; });
  faults["onset_shortening"] = column<double>(f, [](const TrackedFault& t) { return t.onset_shortening; });
  faults["peak_snapshot"] = column<int32_t>(f, [](const TrackedFault& t) { return t.peak_snapshot; });
  faults["peak_shortening"] = column<double>(f, [](const TrackedFault& t) { return t.peak_shortening; });
  faults["last_snapshot"] = column<int32_t>(f, [](const TrackedFault& t) { return t.last_snapshot; });
  faults["last_shortening"] = column<double>(f, [](const TrackedFault& t) { return t.last_shortening; });
  faults["active_steps"] = column<int32_t>(f, [](const TrackedFault& t) { return t.active_steps; });
  faults["particle_count"] = column<int32_t>(f, [](const TrackedFault& t) { return t.particle_count; });
  std::vector<analysis::ShearBand> onset;
  for (const TrackedFault& t : f) onset.push_back(t.onset_band);
  band_columns(onset, "onset_", faults);
  d["faults"] = faults;
  using analysis::FaultActivity;
  const auto& a = s.activity;
  py::dict act;
  act["snapshot"] = column<int32_t>(a, [](const FaultActivity& x) { return x.snapshot; });
  act["shortening"] = column<double>(a, [](const FaultActivity& x) { return x.shortening; });
  act["fault"] = column<int32_t>(a, [](const FaultActivity& x) { return x.fault; });
  act["overlap"] = column<double>(a, [](const FaultActivity& x) { return x.overlap; });
  act["particles"] = column<int32_t>(a, [](const FaultActivity& x) { return x.particles; });
  std::vector<analysis::ShearBand> bands;
  for (const FaultActivity& x : a) bands.push_back(x.band);
  band_columns(bands, "", act);
  d["activity"] = act;
  return d;
}

py::object stress_dict(const cli::AnalyzeOutcome& res) {
  if (!res.run_fields) return py::none();
  const analysis::FieldReport& fr = res.field_report;
  py::dict d;
  d["status"] = analysis::to_string(fr.status);
  d["errors"] = fr.errors;
  d["notes"] = fr.notes;
  py::list fields;
  using analysis::StressCell;
  for (const auto& sf : fr.stress_fields) {
    const auto& c = sf.field.cells;
    py::dict e;
    e["file"] = sf.file;
    e["step"] = sf.step;
    e["cell_size"] = sf.field.cell_size_m;
    e["thickness"] = sf.field.thickness_m;
    e["particles"] = sf.field.particles;
    e["ix"] = column<int32_t>(c, [](const StressCell& x) { return x.ix; });
    e["iy"] = column<int32_t>(c, [](const StressCell& x) { return x.iy; });
    e["x"] = column<double>(c, [](const StressCell& x) { return x.centre.x; });
    e["y"] = column<double>(c, [](const StressCell& x) { return x.centre.y; });
    e["count"] = column<int32_t>(c, [](const StressCell& x) { return x.count; });
    e["sxx"] = column<double>(c, [](const StressCell& x) { return x.sigma.xx; });
    e["syy"] = column<double>(c, [](const StressCell& x) { return x.sigma.yy; });
    e["sxy"] = column<double>(c, [](const StressCell& x) { return x.sigma.xy; });
    e["sigma1"] = column<double>(c, [](const StressCell& x) { return x.principal.sigma1; });
    e["sigma3"] = column<double>(c, [](const StressCell& x) { return x.principal.sigma3; });
    e["angle1_deg"] = column<double>(c, [](const StressCell& x) { return x.principal.angle1_deg; });
    fields.append(e);
  }
  d["fields"] = fields;
  if (fr.break_counts) {
    using analysis::BreakBin;
    const analysis::BondBreakCounts& b = *fr.break_counts;
    auto bins_dict = [](const std::vector<BreakBin>& bins) {
      py::dict t;
      t["from"] = column<double>(bins, [](const BreakBin& x) { return x.from_m; });
      t["to"] = column<double>(bins, [](const BreakBin& x) { return x.to_m; });
      t["step_from"] = column<int64_t>(bins, [](const BreakBin& x) { return x.step_from; });
      t["step_to"] = column<int64_t>(bins, [](const BreakBin& x) { return x.step_to; });
      t["breaks"] = column<int64_t>(bins, [](const BreakBin& x) { return x.breaks; });
      t["tension"] = column<int64_t>(bins, [](const BreakBin& x) { return x.tension; });
      t["shear"] = column<int64_t>(bins, [](const BreakBin& x) { return x.shear; });
      t["cumulative"] = column<int64_t>(bins, [](const BreakBin& x) { return x.cumulative; });
      t["cumulative_tension"] = column<int64_t>(bins, [](const BreakBin& x) { return x.cumulative_tension; });
      t["cumulative_shear"] = column<int64_t>(bins, [](const BreakBin& x) { return x.cumulative_shear; });
      return t;
    };
    py::dict breaks = bins_dict(b.bins);
    py::dict monitoring;
    for (const analysis::MonitoringSeries& m : b.monitoring) {
      py::dict s = bins_dict(m.bins);
      s["x"] = m.point.position.x;
      s["y"] = m.point.position.y;
      monitoring[m.point.name.c_str()] = s;
    }
    d["breaks"] = breaks;
    d["monitoring"] = monitoring;
    d["totals"] = py::dict(py::arg("breaks") = b.breaks, py::arg("tension") = b.tension,
                           py::arg("shear") = b.shear, py::arg("compression") = b.compression);
  } else {
    d["breaks"] = py::none();
  }
  d["summary"] = json_to_python(fr.summary);
  return d;
}

const Setters<AnalyzeArguments>& setters() {
  static const Setters<AnalyzeArguments> s = {
      {"format", [](AnalyzeArguments& a, const py::handle& v) { a.format = v.cast<std::string>(); }},
      {"origin", [](AnalyzeArguments& a, const py::handle& v) { a.origin = v.cast<std::vector<double>>(); }},
      {"fields", [](AnalyzeArguments& a, const py::handle& v) { a.no_fields = !v.cast<bool>(); }},
      {"strain_cell", [](AnalyzeArguments& a, const py::handle& v) { a.strain_cell = v.cast<double>(); }},
      {"fit_radius", [](AnalyzeArguments& a, const py::handle& v) { a.fit_radius = v.cast<double>(); }},
      {"fault_threshold", [](AnalyzeArguments& a, const py::handle& v) { a.fault_threshold = v.cast<double>(); }},
      {"drawn_threshold", [](AnalyzeArguments& a, const py::handle& v) { a.drawn_threshold = v.cast<double>(); }},
      {"slope_trim", [](AnalyzeArguments& a, const py::handle& v) { a.slope_trim = v.cast<std::string>(); }},
  };
  return s;
}

// The command line's checks (CLI::PositiveNumber, CLI::IsMember there).
void check_arguments(const AnalyzeArguments& a) {
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw py::value_error(std::string("analyze: ") + key + " = " + std::to_string(v) + ": must be a positive number");
  };
  if (a.strain_cell) positive("strain_cell", *a.strain_cell);
  if (a.fit_radius) positive("fit_radius", *a.fit_radius);
  positive("fault_threshold", a.fault_threshold);
  positive("drawn_threshold", a.drawn_threshold);
  if (a.slope_trim != "intervals" && a.slope_trim != "points")
    throw py::value_error("analyze: slope_trim = '" + a.slope_trim + "': must be one of intervals, points");
  if (a.format != "auto" && a.format != "paper_km" && a.format != "csv")
    throw py::value_error("analyze: format = '" + a.format + "': must be one of auto, paper_km, csv");
}

}  // namespace

void register_analysis(py::module_& m) {
  m.def(
      "_analyze",
      [](const std::filesystem::path& snapshot_dir, const std::filesystem::path& out, py::kwargs kwargs) {
        AnalyzeArguments a;
        a.snapshot_dir = snapshot_dir.string();
        a.out = out.string();
        a.no_figures = true;
        a.quiet = true;
        apply_kwargs("analyze", setters(), a, kwargs);
        check_arguments(a);
        cli::AnalyzeOutcome res;
        {
          py::gil_scoped_release release;
          res = cli::analyze_snapshots(a);
        }
        if (res.failed_early || (res.code != 0 && !res.run_fields))
          throw py::value_error("analyze: " + res.error);
        py::dict d;
        d["out"] = res.dir.string();
        d["run_dir"] = res.run_dir.string();
        d["format"] = analysis::to_string(res.wedges.format);
        d["file_length_unit"] = res.options.length_unit;
        d["wedges"] = wedges_dict(res.wedges);
        d["surfaces"] = surfaces(res.wedges);
        d["warnings"] = res.wedges.warnings;
        d["strain"] = strain_dict(res);
        d["stress"] = stress_dict(res);
        d["exit_code"] = res.code;
        d["error"] = res.error;
        return d;
      },
      py::arg("snapshot_dir"), py::arg("out"));
}

}  // namespace demcal::python
