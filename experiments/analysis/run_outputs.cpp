// The analyses of a shortening run's outputs; see run_outputs.h.
#include "experiments/analysis/run_outputs.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace demcal::analysis {
namespace {

namespace fs = std::filesystem;

// The step of "<prefix><digits>.<ext>" (e.g. stress_0000010000.csv), else nullopt.
std::optional<int64_t> step_of(const fs::path& file, const std::string& prefix) {
  const std::string stem = file.stem().string();
  if (stem.size() <= prefix.size() || stem.compare(0, prefix.size(), prefix) != 0)
    return std::nullopt;
  int64_t step = 0;
  const char* first = stem.data() + prefix.size();
  const char* last = stem.data() + stem.size();
  const auto [end, ec] = std::from_chars(first, last, step);
  if (ec != std::errc() || end != last || *first == '-' || *first == '+') return std::nullopt;
  return step;
}

struct StepFile {
  int64_t step;
  fs::path file;
};

std::vector<StepFile> step_files(const fs::path& folder, const std::string& prefix,
                                 const std::string& extension) {
  std::vector<StepFile> out;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return out;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file() || e.path().extension() != extension) continue;
    if (const auto s = step_of(e.path(), prefix)) out.push_back({*s, e.path()});
  }
  std::sort(out.begin(), out.end(), [](const StepFile& a, const StepFile& b) {
    return a.step != b.step ? a.step < b.step : a.file < b.file;
  });
  return out;
}

std::optional<double> number_key(const nlohmann::json& j, const char* key,
                                 const fs::path& file, std::string* error) {
  if (!j.contains(key)) return std::nullopt;
  const auto& v = j[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    *error = file.string();
    *error += ": key '";
    *error += key;
    *error += "' must be a finite number (found ";
    *error += v.dump();
    *error += ")";
    return std::nullopt;
  }
  return v.get<double>();
}

double mpa(double pa) { return pa / 1e6; }

}  // namespace

std::optional<double> ShorteningRunInfo::step_shortening_m() const {
  if (shortening_per_step_m) return shortening_per_step_m;
  if (dt_s && wall_speed_m_per_s) return *dt_s * *wall_speed_m_per_s;
  return std::nullopt;
}

bool read_run_info(const fs::path& file, ShorteningRunInfo* info, std::string* error) {
  *info = ShorteningRunInfo{};
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    *error = file.string();
    *error += ": cannot be opened";
    return false;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    *error = file.string();
    *error += ": not valid JSON: ";
    *error += e.what();
    return false;
  }
  if (!j.is_object()) {
    *error = file.string();
    *error += ": the top level must be an object";
    return false;
  }
  error->clear();
  const std::pair<const char*, std::optional<double>*> keys[] = {
      {"dt_s", &info->dt_s},
      {"wall_speed_m_per_s", &info->wall_speed_m_per_s},
      {"shortening_per_step_m", &info->shortening_per_step_m},
      {"thickness_m", &info->thickness_m},
      {"density_kg_per_m3", &info->density_kg_per_m3},
      {"gravity_m_per_s2", &info->gravity_m_per_s2},
      {"layer_top_m", &info->layer_top_m}};
  for (const auto& [key, slot] : keys) {
    *slot = number_key(j, key, file, error);
    if (!error->empty()) return false;
  }
  return true;
}

bool RunOutputOptions::IsValid(std::string* error) const {
  StressFieldOptions s = stress;
  if (s.thickness_m == 0.0) s.thickness_m = 1.0;  // from run.json
  if (!s.IsValid(error)) return false;
  OverburdenOptions o = overburden;
  for (double* v : {&o.density_kg_per_m3, &o.gravity_m_per_s2, &o.thickness_m})
    if (*v == 0.0) *v = 1.0;
  if (!o.IsValid(error)) return false;
  BondBreakOptions b = breaks;
  if (b.shortening_per_step_m == 0.0) b.shortening_per_step_m = 1.0;
  return b.IsValid(error);
}

const char* to_string(FieldReport::Status s) {
  switch (s) {
    case FieldReport::Status::kOk: return "ok";
    case FieldReport::Status::kNothingToDo: return "nothing_to_do";
    case FieldReport::Status::kInvalidInput: return "invalid_input";
  }
  return "?";
}

std::string FieldReport::BriefReport() const {
  std::ostringstream s;
  s << "stress and bond-break analysis: " << to_string(status) << ", " << written.size()
    << " files written\n";
  for (const auto& e : errors) s << "error: " << e << '\n';
  for (const auto& n : notes) s << "note: " << n << '\n';
  return s.str();
}

FieldReport analyze_run_outputs(const fs::path& run_dir, const fs::path& out_dir,
                                const RunOutputOptions& options) {
  FieldReport report;
  auto fail = [&](const std::string& e) {
    report.errors.push_back(e);
    report.status = FieldReport::Status::kInvalidInput;
  };
  auto finish = [&]() {
    nlohmann::ordered_json notes = nlohmann::ordered_json::array();
    for (const auto& n : report.notes) notes.push_back(n);
    nlohmann::ordered_json errors = nlohmann::ordered_json::array();
    for (const auto& e : report.errors) errors.push_back(e);
    report.summary["status"] = to_string(report.status);
    report.summary["errors"] = errors;
    report.summary["notes"] = notes;
    return report;
  };
  report.summary["run_dir"] = run_dir.string();
  std::string error;
  if (!options.IsValid(&error)) {
    fail(error);
    return finish();
  }
  ShorteningRunInfo info;
  if (!read_run_info(run_dir / "run.json", &info, &error)) {
    fail(error);
    return finish();
  }
  const std::optional<double> dps = info.step_shortening_m();
  nlohmann::ordered_json run;
  run["shortening_per_step_m"] = dps ? nlohmann::ordered_json(*dps) : nlohmann::ordered_json();
  run["thickness_m"] = info.thickness_m ? nlohmann::ordered_json(*info.thickness_m)
                                        : nlohmann::ordered_json();
  report.summary["run"] = run;

  const fs::path snapshots = run_dir / "snapshots";
  const std::vector<StepFile> stress_files = step_files(snapshots, "stress_", ".csv");
  int64_t last_step = 0;
  for (const auto& [prefix, ext] : {std::pair<const char*, const char*>{"all_", ".txt"},
                                    {"stress_", ".csv"},
                                    {"bonds_", ".csv"}})
    for (const StepFile& f : step_files(snapshots, prefix, ext))
      last_step = std::max(last_step, f.step);

  // --- stress fields ---------------------------------------------------------------------
  nlohmann::ordered_json stress_json;
  if (stress_files.empty()) {
    std::string note = "stress maps skipped: no stress_<step>.csv in ";
    note += snapshots.string();
    report.notes.push_back(note);
  } else {
    StressFieldOptions so = options.stress;
    if (so.thickness_m == 0.0 && info.thickness_m) so.thickness_m = *info.thickness_m;
    if (!so.IsValid(&error)) {
      std::string e = (run_dir / "run.json").string();
      e += ": ";
      e += error;
      fail(e);
    } else {
      stress_json["cell_size_m"] = so.cell_size_m;
      stress_json["thickness_m"] = so.thickness_m;
      nlohmann::ordered_json files = nlohmann::ordered_json::array();
      bool first = true;
      for (const StepFile& f : stress_files) {
        std::vector<ParticleDipoleRecord> records;
        if (!read_particle_dipoles(f.file, &records, &error)) {
          fail(error);
          first = false;  // the overburden check needs the first (undeformed) state
          continue;
        }
        const StressField field = compute_stress_field(records, so);
        const fs::path out = out_dir / "stress" / f.file.filename();
        if (!write_stress_field_csv(field, out, &error)) {
          fail(error);
          continue;
        }
        report.written.push_back(out);
        report.stress_fields.push_back({f.file.filename().string(), f.step, field});
        nlohmann::ordered_json fj;
        fj["file"] = f.file.filename().string();
        fj["step"] = f.step;
        fj["shortening_km"] = dps ? nlohmann::ordered_json(f.step * *dps / 1000.0)
                                  : nlohmann::ordered_json();
        fj["particles"] = field.particles;
        fj["cells"] = field.cells.size();
        fj["max_mean_stress_MPa"] = mpa(field.max_mean_stress_pa);
        fj["max_shear_stress_MPa"] = mpa(field.max_shear_stress_pa);
        fj["output"] = (fs::path("stress") / f.file.filename()).string();
        files.push_back(fj);
        if (!first) continue;
        first = false;
        OverburdenOptions oo = options.overburden;
        const std::pair<double*, const std::optional<double>*> fill[] = {
            {&oo.density_kg_per_m3, &info.density_kg_per_m3},
            {&oo.gravity_m_per_s2, &info.gravity_m_per_s2},
            {&oo.layer_top_m, &info.layer_top_m},
            {&oo.thickness_m, &info.thickness_m}};
        for (const auto& [slot, value] : fill)
          if (*slot == 0.0 && *value) *slot = **value;
        if (!oo.IsValid(&error)) {
          std::string note = "overburden check skipped (";
          note += error;
          note += "; run.json gives density_kg_per_m3, gravity_m_per_s2, thickness_m)";
          report.notes.push_back(note);
          continue;
        }
        const OverburdenCheck check = check_overburden(records, oo);
        nlohmann::ordered_json oj = check.to_json();
        oj["file"] = f.file.filename().string();
        oj["layer_top_source"] = oo.layer_top_m > 0.0 ? "given" : "estimated";
        oj["bin_height_m"] = oo.bin_height_m;
        oj["floor_m"] = oo.floor_m;
        if (!check.ok) {
          report.notes.push_back(check.message);
        } else {
          const fs::path out_o = out_dir / "stress" / "overburden.csv";
          if (!write_overburden_csv(check, out_o, &error))
            fail(error);
          else
            report.written.push_back(out_o);
          // Step 1 is the start (no forces exist before the first step: run_snapshot_files.h).
          if (f.step > 1) {
            std::string note = "overburden check on ";
            note += f.file.filename().string();
            note += ", the first stress file, written after step 0: the layer may be deformed";
            report.notes.push_back(note);
          }
        }
        stress_json["overburden"] = oj;
      }
      stress_json["files"] = files;
    }
  }
  report.summary["stress"] = stress_json;

  // --- bond breaks -----------------------------------------------------------------------
  nlohmann::ordered_json breaks_json;
  const fs::path breaks_file = run_dir / "breaks.csv";
  std::error_code ec;
  if (!fs::exists(breaks_file, ec)) {
    std::string note = "bond-break counts skipped: no ";
    note += breaks_file.string();
    report.notes.push_back(note);
  } else {
    BondBreakOptions bo = options.breaks;
    if (bo.shortening_per_step_m == 0.0 && dps) bo.shortening_per_step_m = *dps;
    if (bo.total_shortening_m == 0.0) bo.total_shortening_m = last_step * bo.shortening_per_step_m;
    std::vector<BondBreakRecord> records;
    if (!bo.IsValid(&error)) {
      std::string e = (run_dir / "run.json").string();
      e += ": ";
      e += error;
      fail(e);
    } else if (!read_bond_breaks(breaks_file, &records, &error)) {
      fail(error);
    } else {
      const BondBreakCounts counts = count_bond_breaks(records, bo);
      const fs::path a = out_dir / "bond_breaks.csv", b = out_dir / "monitoring_breaks.csv";
      if (!write_bond_breaks_csv(counts, a, &error)) fail(error);
      else report.written.push_back(a);
      if (!write_monitoring_breaks_csv(counts, b, &error)) fail(error);
      else report.written.push_back(b);
      breaks_json = counts.to_json();
      report.break_counts = counts;
      breaks_json["file"] = breaks_file.filename().string();
      breaks_json["total_shortening_km"] = bo.total_shortening_m / 1000.0;
    }
  }
  report.summary["bond_breaks"] = breaks_json;
  if (report.status == FieldReport::Status::kOk && stress_files.empty() &&
      !fs::exists(breaks_file, ec))
    report.status = FieldReport::Status::kNothingToDo;
  return finish();
}

}  // namespace demcal::analysis
