// Bond failures per km of shortening; definitions in bond_breaks.h.
#include "experiments/analysis/bond_breaks.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "experiments/analysis/csv_table.h"

namespace demcal::analysis {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

// Steps whose end shortening lies in (k L, (k + 1) L].
void bin_steps(BreakBin* b, double dps) {
  b->step_from = b->index == 0 ? 0 : static_cast<int64_t>(std::floor(b->from_m / dps + 1e-9)) + 1;
  b->step_to = static_cast<int64_t>(std::floor(b->to_m / dps + 1e-9));
}

std::vector<BreakBin> make_bins(int n, const BondBreakOptions& o) {
  std::vector<BreakBin> bins(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    bins[k].index = k;
    bins[k].from_m = k * o.bin_shortening_m;
    bins[k].to_m = (k + 1) * o.bin_shortening_m;
    bin_steps(&bins[k], o.shortening_per_step_m);
  }
  return bins;
}

void add(BreakBin* b, BreakMode mode) {
  ++b->breaks;
  if (mode != BreakMode::kCompression) (mode == BreakMode::kTension ? b->tension : b->shear) += 1;
}

void accumulate(std::vector<BreakBin>* bins) {
  int64_t c = 0, ct = 0, cs = 0;
  for (BreakBin& b : *bins) {
    b.cumulative = c += b.breaks;
    b.cumulative_tension = ct += b.tension;
    b.cumulative_shear = cs += b.shear;
  }
}

}  // namespace

const char* to_string(BreakMode mode) {
  return mode == BreakMode::kTension ? "tension" : mode == BreakMode::kShear ? "shear" : "compression";
}

bool read_bond_breaks(const std::filesystem::path& file, std::vector<BondBreakRecord>* records,
                      std::string* error) {
  records->clear();
  CsvTable t;
  if (!read_csv_table(file, &t, error)) return false;
  const char* names[] = {"step", "time[s]", "bond", "i", "j", "x[m]", "y[m]", "mode"};
  int col[8];
  for (int k = 0; k < 8; ++k)
    if (!find_csv_column(t, names[k], &col[k], error)) return false;
  records->reserve(t.rows.size());
  for (size_t row = 0; row < t.rows.size(); ++row) {
    BondBreakRecord r;
    if (!csv_int64(t, row, col[0], &r.step, error) ||
        !csv_double(t, row, col[1], &r.time_s, error) ||
        !csv_int64(t, row, col[2], &r.bond, error) || !csv_int64(t, row, col[3], &r.i, error) ||
        !csv_int64(t, row, col[4], &r.j, error) ||
        !csv_double(t, row, col[5], &r.position.x, error) ||
        !csv_double(t, row, col[6], &r.position.y, error))
      return false;
    auto fail = [&](const char* column, int c, const std::string& what) {
      *error = file.string();
      *error += ":";
      *error += std::to_string(t.line_numbers[row]);
      *error += ": column '";
      *error += column;
      *error += "' (column ";
      *error += std::to_string(c + 1);
      *error += "): ";
      *error += what;
      return false;
    };
    if (r.step < 0) return fail("step", col[0], "step must be >= 0");
    const std::string& mode = t.rows[row][static_cast<size_t>(col[7])];
    if (mode == "tension")
      r.mode = BreakMode::kTension;
    else if (mode == "shear")
      r.mode = BreakMode::kShear;
    else if (mode == "compression")
      r.mode = BreakMode::kCompression;
    else {
      std::string what = "'";
      what += mode;
      what += "' is not a mode (tension, shear or compression)";
      return fail("mode", col[7], what);
    }
    records->push_back(r);
  }
  return true;
}

std::vector<MonitoringPoint> default_monitoring_points() {
  return {{"PF1", {6000.0, 2500.0}},
          {"PF2", {12000.0, 2500.0}},
          {"PF3", {20500.0, 2500.0}},
          {"PF4", {35000.0, 2500.0}}};
}

bool BondBreakOptions::IsValid(std::string* error) const {
  if (!positive(shortening_per_step_m)) {
    *error = "bond breaks: shortening_per_step_m must be > 0 (run.json shortening_per_step_m)";
    return false;
  }
  if (!positive(bin_shortening_m)) {
    *error = "bond breaks: bin_shortening_m must be > 0";
    return false;
  }
  if (!(total_shortening_m >= 0.0) || !std::isfinite(total_shortening_m)) {
    *error = "bond breaks: total_shortening_m must be finite and >= 0";
    return false;
  }
  if (!positive(monitoring_radius_m)) {
    *error = "bond breaks: monitoring_radius_m must be > 0";
    return false;
  }
  std::set<std::string> names;
  for (const MonitoringPoint& p : points) {
    if (p.name.empty() || !names.insert(p.name).second) {
      *error = "bond breaks: monitoring point names must be non-empty and distinct ('";
      *error += p.name;
      *error += "')";
      return false;
    }
    if (!is_finite(p.position)) {
      *error = "bond breaks: monitoring point ";
      *error += p.name;
      *error += " is not finite";
      return false;
    }
  }
  return true;
}

int break_bin(int64_t step, double shortening_per_step_m, double bin_shortening_m) {
  const double s = static_cast<double>(step) * shortening_per_step_m;
  if (s <= 0.0) return 0;
  return std::max(0, static_cast<int>(std::ceil(s / bin_shortening_m - 1e-9)) - 1);
}

BondBreakCounts count_bond_breaks(const std::vector<BondBreakRecord>& records,
                                  const BondBreakOptions& o) {
  BondBreakCounts c;
  c.bin_shortening_m = o.bin_shortening_m;
  c.monitoring_radius_m = o.monitoring_radius_m;
  int n = o.total_shortening_m > 0.0
              ? static_cast<int>(std::ceil(o.total_shortening_m / o.bin_shortening_m - 1e-9))
              : 0;
  for (const BondBreakRecord& r : records)
    n = std::max(n, break_bin(r.step, o.shortening_per_step_m, o.bin_shortening_m) + 1);
  c.bins = make_bins(n, o);
  for (const MonitoringPoint& p : o.points) c.monitoring.push_back({p, make_bins(n, o)});
  const double r2 = o.monitoring_radius_m * o.monitoring_radius_m;
  for (const BondBreakRecord& r : records) {
    const int k = break_bin(r.step, o.shortening_per_step_m, o.bin_shortening_m);
    add(&c.bins[k], r.mode);
    ++c.breaks;
    (r.mode == BreakMode::kTension ? c.tension : r.mode == BreakMode::kShear ? c.shear : c.compression) += 1;
    for (MonitoringSeries& m : c.monitoring) {
      const Vec2 d = r.position - m.point.position;
      if (dot(d, d) <= r2) add(&m.bins[k], r.mode);
    }
  }
  accumulate(&c.bins);
  for (MonitoringSeries& m : c.monitoring) accumulate(&m.bins);
  return c;
}

nlohmann::ordered_json BondBreakCounts::to_json() const {
  nlohmann::ordered_json j;
  j["breaks"] = breaks;
  j["tension"] = tension;
  j["shear"] = shear;
  if (compression > 0) j["compression"] = compression;
  j["bin_shortening_km"] = bin_shortening_m / 1000.0;
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (const BreakBin& b : bins)
    per.push_back({{"from_km", b.from_m / 1000.0},
                   {"to_km", b.to_m / 1000.0},
                   {"breaks", b.breaks},
                   {"tension", b.tension},
                   {"shear", b.shear}});
  j["per_bin"] = per;
  j["monitoring_radius_m"] = monitoring_radius_m;
  nlohmann::ordered_json mon = nlohmann::ordered_json::array();
  for (const MonitoringSeries& m : monitoring) {
    nlohmann::ordered_json counts = nlohmann::ordered_json::array();
    for (const BreakBin& b : m.bins) counts.push_back(b.breaks);
    mon.push_back({{"point", m.point.name},
                   {"x_m", m.point.position.x},
                   {"y_m", m.point.position.y},
                   {"breaks_per_bin", counts},
                   {"total", m.bins.empty() ? 0 : m.bins.back().cumulative}});
  }
  j["monitoring"] = mon;
  return j;
}

bool write_bond_breaks_csv(const BondBreakCounts& c, const std::filesystem::path& file,
                           std::string* error) {
  std::ofstream out;
  if (!open_csv_output(file, &out, error)) return false;
  out << "bin,shortening_from[km],shortening_to[km],step_from,step_to,breaks,tension,shear,"
         "cumulative,cumulative_tension,cumulative_shear\n";
  for (const BreakBin& b : c.bins)
    out << b.index << ',' << b.from_m / 1000.0 << ',' << b.to_m / 1000.0 << ',' << b.step_from
        << ',' << b.step_to << ',' << b.breaks << ',' << b.tension << ',' << b.shear << ','
        << b.cumulative << ',' << b.cumulative_tension << ',' << b.cumulative_shear << '\n';
  return close_csv_output(out, file, error);
}

bool write_monitoring_breaks_csv(const BondBreakCounts& c, const std::filesystem::path& file,
                                 std::string* error) {
  std::ofstream out;
  if (!open_csv_output(file, &out, error)) return false;
  out << "point,x[m],y[m],radius[m],bin,shortening_from[km],shortening_to[km],breaks,tension,"
         "shear,cumulative\n";
  for (const MonitoringSeries& m : c.monitoring)
    for (const BreakBin& b : m.bins)
      out << m.point.name << ',' << m.point.position.x << ',' << m.point.position.y << ','
          << c.monitoring_radius_m << ',' << b.index << ',' << b.from_m / 1000.0 << ','
          << b.to_m / 1000.0 << ',' << b.breaks << ',' << b.tension << ',' << b.shear << ','
          << b.cumulative << '\n';
  return close_csv_output(out, file, error);
}

}  // namespace demcal::analysis
