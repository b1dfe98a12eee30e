#include "experiments/lab/lab_test.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "demcal_version.h"
#include "experiments/scene/json_number.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/run_parallel.h"
#include "experiments/scene/wall_clock.h"

namespace demcal::lab {

namespace {

using ojson = nlohmann::ordered_json;
using scene::json_number;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using scene::run_parallel;

ojson property_json(const Property& p) {
  return ojson{{"value", json_number(p.value)}, {"unit", p.unit}};
}

ojson spread_json(const PropertySpread& s) {
  return ojson{{"unit", s.unit},
               {"count", s.count},
               {"mean", json_number(s.mean)},
               {"std", json_number(s.std)},
               {"min", json_number(s.min)},
               {"max", json_number(s.max)},
               {"description", s.description}};
}

std::string table_comment_line(const LabSeedsResult& r, const LabResult& s) {
  return "demcal " + r.test + " test of " + r.material + ", seed " + std::to_string(s.seed) +
         ", status " + to_string(s.status) + "; compression positive, SI units";
}

double number_or_nan(const ojson& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return kNaN;
  if (!j[key].is_number()) throw std::runtime_error(std::string("'") + key + "' is not a number");
  return j[key].get<double>();
}

}  // namespace

int Curve::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  return -1;
}

const char* to_string(LabResult::Status s) {
  switch (s) {
    case LabResult::kOk: return "ok";
    case LabResult::kInvalidInput: return "invalid_input";
    case LabResult::kSpecimenFailed: return "specimen_failed";
    case LabResult::kUnstable: return "unstable";
    case LabResult::kNotFinished: return "not_finished";
  }
  return "unknown";
}

LabResult rerun_at_dt_guard(const std::function<LabResult(double dt_scale)>& attempt, int retries,
                            double factor) {
  double scale = 1.0, seconds = 0.0;
  LabResult r = attempt(scale);
  std::string history;
  int reruns = 0;
  while (r.dt_guard && reruns < retries) {
    char head[64];
    std::snprintf(head, sizeof head, "%sdt x %.3g stopped: ", history.empty() ? "" : "; ", scale);
    history += head + r.message;
    seconds += r.seconds;
    scale *= factor;
    ++reruns;
    r = attempt(scale);
  }
  r.seconds += seconds;
  r.run["dt_reruns"] = {static_cast<double>(reruns), "-", "reruns at a smaller dt after the time-step guard"};
  if (reruns > 0) {
    r.run["dt_scale"] = {scale, "-", "dt of the last run / the dt asked for"};
    r.message = "rerun " + std::to_string(reruns) + " time" + (reruns == 1 ? "" : "s") +
                " at a smaller dt after the time-step guard (" + history + "); then: " + r.message;
  }
  return r;
}

int severity(LabResult::Status s) {
  switch (s) {
    case LabResult::kOk: return 0;
    case LabResult::kNotFinished: return 1;
    case LabResult::kUnstable: return 2;
    case LabResult::kSpecimenFailed: return 3;
    case LabResult::kInvalidInput: return 4;
  }
  return 4;
}

PropertySpread spread_of(const std::vector<double>& values, const std::string& unit,
                         const std::string& description) {
  PropertySpread s;
  s.unit = unit;
  s.description = description;
  s.count = static_cast<int>(values.size());
  if (values.empty()) {
    s.mean = s.std = s.min = s.max = kNaN;
    return s;
  }
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.count;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std = s.count > 1 ? std::sqrt(ss / (s.count - 1)) : 0.0;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

PropertySpread ratio_spread(const PropertySpread& a, const PropertySpread& b,
                            const std::string& description) {
  PropertySpread s;
  s.unit = "-";
  s.description = description;
  s.count = std::min(a.count, b.count);
  if (!(b.mean > 0.0) || !(b.min > 0.0) || s.count == 0 || !std::isfinite(a.mean)) {
    s.mean = s.std = s.min = s.max = kNaN;
    return s;
  }
  s.mean = a.mean / b.mean;
  const double ra = a.mean != 0.0 ? a.std / a.mean : 0.0;
  const double rb = b.std / b.mean;
  s.std = std::abs(s.mean) * std::sqrt(ra * ra + rb * rb);
  s.min = a.min / b.max;
  s.max = a.max / b.min;
  return s;
}

LabSeedsResult run_lab_seeds(const std::string& test_name, const LabTestFunction& test,
                             const DemMaterial& material, const std::vector<uint64_t>& seeds,
                             int threads, int jobs,
                             const std::function<void(const LabResult&, int, int)>& progress) {
  const auto start = scene::WallClock::now();
  LabSeedsResult r;
  r.test = test_name;
  r.material = material.name;
  r.threads = threads;
  auto invalid = [&](const std::string& m) {
    r.status = LabResult::kInvalidInput;
    r.message = m;
    r.wall_time_s = scene::seconds_since(start);
    return r;
  };
  if (seeds.empty()) return invalid("no seed to run");
  if (std::set<uint64_t>(seeds.begin(), seeds.end()).size() != seeds.size())
    return invalid("a seed is repeated");
  if (threads < 0) return invalid("threads must be >= 0 (0 = the OpenMP default)");
  if (jobs < 0) return invalid("jobs must be >= 0 (0 = cores / threads)");
  if (!test) return invalid("no test function");
  if (jobs == 0) {
    const int hw = std::max(1u, std::thread::hardware_concurrency());
    jobs = std::max(1, hw / std::max(1, threads));
  }
  r.jobs = jobs;

  const int n = static_cast<int>(seeds.size());
  r.seeds.resize(n);
  std::mutex progress_mutex;
  int done = 0;
  run_parallel(n, jobs, [&](int k) {
    LabResult& x = r.seeds[k];
    try {
      x = test(material, seeds[k], threads);
    } catch (const std::exception& e) {
      // The tests do not throw (std::bad_alloc aside); a test function of a caller might, and
      // an exception must not leave a worker thread.
      x = LabResult{};
      x.status = LabResult::kInvalidInput;
      x.message = std::string("the test threw: ") + e.what();
    }
    x.seed = seeds[k];
    if (x.test.empty()) x.test = test_name;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(x, ++done, n);
    }
  });

  // Summary over the seeds whose test finished (in seed order: independent of jobs).
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, const Property*> first;
  for (const LabResult& x : r.seeds) {
    if (!x.ok()) continue;
    for (const auto& [name, p] : x.properties) {
      if (!std::isfinite(p.value)) continue;
      values[name].push_back(p.value);
      if (!first.count(name)) first[name] = &p;
    }
  }
  for (const auto& [name, v] : values)
    r.summary[name] = spread_of(v, first[name]->unit, first[name]->description);

  int failed = 0;
  const LabResult* worst = nullptr;
  for (const LabResult& x : r.seeds) {
    if (x.ok()) continue;
    ++failed;
    if (!worst || severity(x.status) > severity(worst->status)) worst = &x;
  }
  if (worst) {
    r.status = worst->status;
    r.message = std::to_string(failed) + " of " + std::to_string(n) + " seeds did not finish; worst: seed " +
                std::to_string(worst->seed) + ": " + to_string(worst->status) + ": " + worst->message;
  }
  r.wall_time_s = scene::seconds_since(start);
  return r;
}

std::string lab_curve_path(const std::string& test, uint64_t seed, const std::string& table) {
  return "curves/" + test + "_seed" + std::to_string(seed) + (table.empty() ? "" : "_" + table) + ".csv";
}

std::string curve_csv(const Curve& curve, const std::vector<std::string>& comments) {
  std::string out;
  for (const std::string& c : comments) out += "# " + c + "\n";
  for (std::size_t k = 0; k < curve.columns.size(); ++k) {
    if (k > 0) out += ',';
    out += curve.columns[k];
  }
  out += '\n';
  for (const std::vector<double>& row : curve.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0) out += ',';
      scene::append_number(out, row[k]);
    }
    out += '\n';
  }
  return out;
}

ojson options_json(const std::map<std::string, Property>& options) {
  ojson o = ojson::object();
  for (const auto& [name, p] : options)
    o[name] = ojson{{"value", json_number(p.value)}, {"unit", p.unit}, {"description", p.description}};
  return o;
}

ojson lab_summary_json(const LabSeedsResult& r, const std::string& material_file) {
  ojson j{{"version", DEMCAL_VERSION},
          {"test", r.test},
          {"material", r.material},
          {"material_file", material_file},
          {"status", to_string(r.status)},
          {"message", r.message},
          {"all_finished", r.ok()},
          {"stress_convention",
           "compression positive; stress = platen force / (length x stress thickness t); SI units"}};
  j["options"] = options_json(r.options);
  ojson summary = ojson::object();
  for (const auto& [name, s] : r.summary) summary[name] = spread_json(s);
  j["summary"] = summary;

  ojson seeds = ojson::array();
  for (const LabResult& s : r.seeds) {
    ojson props = ojson::object();
    for (const auto& [name, p] : s.properties) props[name] = property_json(p);
    ojson run = ojson::object();
    for (const auto& [name, p] : s.run) run[name] = property_json(p);
    ojson entry{{"seed", s.seed},
                {"status", to_string(s.status)},
                {"message", s.message},
                {"particles", s.particles},
                {"steps", s.steps},
                {"seconds", json_number(s.seconds)},
                {"particle_steps_per_second", json_number(s.particle_steps_per_second)},
                {"properties", props},
                {"run", run}};
    if (!s.curve.rows.empty())
      entry["curve"] = lab_curve_path(r.test, s.seed);
    else
      entry["curve"] = nullptr;
    ojson tables = ojson::object();
    for (const auto& [name, t] : s.tables) tables[name] = lab_curve_path(r.test, s.seed, name);
    entry["tables"] = tables;
    seeds.push_back(entry);
  }
  j["seeds"] = seeds;
  j["timing"] = ojson{{"wall_time_s", r.wall_time_s}, {"threads", r.threads}, {"jobs", r.jobs}};
  return j;
}

void write_lab_outputs(const LabSeedsResult& r, const std::string& material_file,
                       const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "curves", ec);
  if (ec) throw std::runtime_error("cannot create " + (dir / "curves").string() + ": " + ec.message());
  for (const LabResult& s : r.seeds) {
    const std::vector<std::string> comments = {table_comment_line(r, s)};
    if (!s.curve.rows.empty())
      scene::write_file_atomically(dir / lab_curve_path(r.test, s.seed), curve_csv(s.curve, comments));
    for (const auto& [name, t] : s.tables)
      scene::write_file_atomically(dir / lab_curve_path(r.test, s.seed, name), curve_csv(t, comments));
  }
  scene::write_file_atomically(dir / "summary.json", lab_summary_json(r, material_file).dump(2) + "\n");
}

std::string lab_table(const LabSeedsResult& r) {
  std::ostringstream out;
  char line[512];
  // Columns: the properties of the first seed that has any (every seed of a test has the
  // same set), each in its unit.
  std::vector<std::pair<std::string, std::string>> columns;
  for (const LabResult& s : r.seeds)
    if (!s.properties.empty()) {
      for (const auto& [name, p] : s.properties) columns.push_back({name, p.unit});
      break;
    }
  auto scale_of = [](const std::string& unit) {
    if (unit == "Pa") return std::make_pair(1e-6, std::string("MPa"));
    return std::make_pair(1.0, unit);
  };
  for (const LabResult& s : r.seeds) {
    std::snprintf(line, sizeof line, "seed %llu: %s, %d particles, %lld steps, %.1f s, %.3g particle-steps/s\n",
                  static_cast<unsigned long long>(s.seed), to_string(s.status), s.particles,
                  static_cast<long long>(s.steps), s.seconds, s.particle_steps_per_second);
    out << line;
    if (!s.message.empty()) out << "  " << s.message << "\n";
    for (const auto& [name, unit] : columns) {
      const auto it = s.properties.find(name);
      if (it == s.properties.end()) continue;
      const auto [f, u] = scale_of(unit);
      std::snprintf(line, sizeof line, "  %-28s %12.5g %s\n", name.c_str(), it->second.value * f, u.c_str());
      out << line;
    }
  }
  if (r.seeds.size() > 1) {
    out << "over " << r.seeds.size() << " seed" << (r.seeds.size() == 1 ? "" : "s") << " (mean, std, min, max):\n";
    for (const auto& [name, s] : r.summary) {
      const auto [f, u] = scale_of(s.unit);
      std::snprintf(line, sizeof line, "  %-28s %12.5g %10.3g %12.5g %12.5g %s (%d)\n", name.c_str(),
                    s.mean * f, s.std * f, s.min * f, s.max * f, u.c_str(), s.count);
      out << line;
    }
  }
  std::snprintf(line, sizeof line, "%s: %s%s%s; %.1f s wall, %d job%s\n", r.test.c_str(), to_string(r.status),
                r.message.empty() ? "" : ": ", r.message.c_str(), r.wall_time_s, r.jobs, r.jobs == 1 ? "" : "s");
  out << line;
  return out.str();
}

LabSummaryFile read_lab_summary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  ojson j;
  try {
    j = ojson::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": invalid JSON (" + e.what() + ")");
  }
  LabSummaryFile s;
  try {
    for (const char* key : {"test", "material", "status", "summary"})
      if (!j.contains(key)) throw std::runtime_error(std::string("no key '") + key + "'");
    s.test = j["test"].get<std::string>();
    s.material = j["material"].get<std::string>();
    s.status = j["status"].get<std::string>();
    if (!j["summary"].is_object()) throw std::runtime_error("'summary' is not an object");
    for (const auto& [name, v] : j["summary"].items()) {
      PropertySpread p;
      if (!v.is_object() || !v.contains("unit") || !v.contains("count"))
        throw std::runtime_error("summary." + name + ": needs unit and count");
      p.unit = v["unit"].get<std::string>();
      p.count = v["count"].get<int>();
      if (v.contains("description") && v["description"].is_string()) p.description = v["description"].get<std::string>();
      p.mean = number_or_nan(v, "mean");
      p.std = number_or_nan(v, "std");
      p.min = number_or_nan(v, "min");
      p.max = number_or_nan(v, "max");
      s.summary[name] = p;
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  return s;
}

}  // namespace demcal::lab
