// The laboratory tests of a DEM material as one family: each takes a material, a specimen
// seed and its options, and returns a LabResult (a status, a message, the measured properties
// with their units, the curve and run figures). The calibration and the commands treat every
// test alike through this interface; run_lab_seeds() runs the seeds of one test in parallel
// and summarises each property over them (mean, sample std, min, max).
//
// Members of the family (one header pair each):
//   "ucs"        unconfined compression          experiments/lab/ucs_test.h
//   "brazilian"  indirect tension of a disc      experiments/lab/brazilian_test.h
//   "repose"     angle of repose of a granular   experiments/lab/repose_test.h
//                material (a collapsing block)
//   "biaxial"    a specimen at every confining   calibration/biaxial_lab_test.h
//                pressure and its envelope      (in calibration/: the envelope fit is there)
// Shared pieces: the World of a lab test and its tables (lab_world.h), the two loading
// platens and the relaxation between them (platens.h), the curve analysis (curve_fit.h).
// docs/lab-tests.md describes the procedures, every option and every output.
//
// Conventions: SI inside (Pa, m, s), compression positive, angles in degrees only in *_deg
// property names; the stress thickness is the material's (experiments/material/dem_material.h).
// A test never throws for bad input or a failed run (std::bad_alloc aside) and never exits.
//
// Usage:
//   const lab::LabSeedsResult r =
//       lab::run_lab_seeds("ucs", lab::ucs_test(options), material, {1, 2, 3}, 1, 0);
//   lab::write_lab_outputs(r, "data/materials/li2022.toml", "out/ucs_li2022");
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/material/dem_material.h"

namespace demcal::lab {

using material::DemMaterial;

/// A measured property: its value in the unit given (SI, "-" for ratios, "deg" for angles).
struct Property {
  double value = 0.0;
  std::string unit;
  std::string description;  ///< one line, how it was measured
};

/// A curve as columns with units in their names ("axial_strain[-]", "axial_stress[Pa]").
struct Curve {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of the column named `name` (with its unit, e.g. "axial_stress[Pa]"); -1 if none.
  int column(const std::string& name) const;
};

struct LabResult {
  enum Status {
    kOk,              ///< the test finished and every property was measured
    kInvalidInput,    ///< options or material not valid; nothing was run
    kSpecimenFailed,  ///< the specimen could not be prepared
    kUnstable,        ///< the World went unstable or lost a particle
    kNotFinished,     ///< step limit reached, or the test ended without its result (no peak)
  };
  Status status = kInvalidInput;
  std::string message;
  std::string test;     ///< "ucs", "brazilian", ...
  uint64_t seed = 0;
  /// The measured properties; in a kOk result every value is finite. Summarised over seeds.
  std::map<std::string, Property> properties;
  Curve curve;
  /// Figures of the run that are not properties of the material (stress thickness, time
  /// step, bonds created, relaxation steps, the point of the modulus fit, ...): reported per
  /// seed, not summarised. May hold non-finite values (written as JSON null).
  std::map<std::string, Property> run;
  /// Further tables (e.g. "breaks": every bond break with its position and mode, "particles":
  /// the final positions), written as curves/<test>_seed<N>_<name>.csv.
  std::map<std::string, Curve> tables;
  /// The test stopped at its time-step guard (dt above max_dt_ratio x the critical step):
  /// the status is kUnstable and rerun_at_dt_guard() may rerun it at a smaller dt.
  bool dt_guard = false;
  /// The relaxation between the platens did not settle (Relaxation::kNotSettled): the status is
  /// kSpecimenFailed and rerun_at_relaxation() may rerun it with a plainer servo.
  bool relaxation_not_settled = false;
  int particles = 0;
  int64_t steps = 0;
  double seconds = 0.0;                    ///< wall-clock time of the test [s]
  double particle_steps_per_second = 0.0;  ///< of the stepping
  bool ok() const { return status == kOk; }
};
const char* to_string(LabResult::Status s);

/// Runs attempt(dt_scale) with dt_scale = 1, then, while the result stopped at its time-step
/// guard (LabResult::dt_guard) and fewer than `retries` reruns were made, again with
/// dt_scale x= factor. The result is the last attempt's, with run["dt_reruns"] (always set)
/// and, after a rerun, run["dt_scale"] and the earlier stops in front of its message; its
/// seconds include every attempt.
LabResult rerun_at_dt_guard(const std::function<LabResult(double dt_scale)>& attempt, int retries,
                            double factor);
/// The same for a test whose Options have dt [s], dt_safety [-], dt_retries and dt_retry_factor:
/// run(o) with o = options at dt x dt_scale (and dt_safety x dt_scale).
template <class Options, class Run>
LabResult rerun_at_dt_guard(const Options& options, const Run& run) {
  return rerun_at_dt_guard(
      [&](double dt_scale) {
        Options o = options;
        o.dt *= dt_scale;
        o.dt_safety *= dt_scale;  // a dt resolved from the critical step (dt = 0)
        return run(o);
      },
      options.dt_retries, options.dt_retry_factor);
}
/// rerun_at_dt_guard(options, run), and once more with a plainer relaxation when the first did
/// not settle: the platen servo without its velocity feed-forward, the specimen's rigid-body
/// drift removed (SeatingOptions::remove_drift) and the platens' approach speed bounded at 100 x
/// the loading speed (the tests set it). A stiff granite held at 1 MPa showed why: the specimen
/// drifted as a whole, both platens following it 3 cm in 100,000 steps, the one left behind
/// slamming in at the servo's speed limit (166 m/s) and launching it again; the feed-forward
/// also locks into the vibration of the few particles on a platen. A relaxation that settles
/// (li2022's, in some 2,700 steps) never reruns, so its results are unchanged. The rerun is
/// recorded as run["relaxation_reruns"] = 1 and the first failure leads its message.
template <class Options, class Run>
LabResult rerun_at_relaxation(const Options& options, const Run& run) {
  LabResult first = rerun_at_dt_guard(options, run);
  if (!first.relaxation_not_settled || !options.seating.servo.velocity_feed_forward) return first;
  Options plain = options;
  plain.seating.servo.velocity_feed_forward = false;
  plain.seating.remove_drift = true;  // and the approach speed bounded by the test (UcsOptions)
  LabResult again = rerun_at_dt_guard(plain, run);
  again.run["relaxation_reruns"] = {1.0, "-", "reruns with the plain relaxation (no feed-forward, drift removed)"};
  again.message = "rerun with the plain relaxation (no feed-forward, drift removed) after: " + first.message +
                  (again.message.empty() ? std::string() : "; then: " + again.message);
  again.seconds += first.seconds;
  return again;
}
/// How bad a status is, for "the worst of the seeds": kOk 0 < kNotFinished < kUnstable <
/// kSpecimenFailed < kInvalidInput 4.
int severity(LabResult::Status s);

/// One property over the seeds that measured it.
struct PropertySpread {
  std::string unit;
  std::string description;  ///< the property's (or, for a derived value, how it was derived)
  int count = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;  ///< std: sample std (0 for one value)
};
/// The spread of `values` (all finite); count 0 and NaN moments for none.
PropertySpread spread_of(const std::vector<double>& values, const std::string& unit,
                         const std::string& description = "");
/// The ratio a / b of two spreads: mean = mean_a / mean_b, std by first-order propagation of
/// independent errors (mean sqrt((std_a/mean_a)^2 + (std_b/mean_b)^2)), min = min_a / max_b,
/// max = max_a / min_b, count = min(count_a, count_b); NaN moments when b's mean is not > 0.
PropertySpread ratio_spread(const PropertySpread& a, const PropertySpread& b,
                            const std::string& description);

struct LabSeedsResult {
  std::string test;
  std::string material;                             ///< DemMaterial::name
  std::vector<LabResult> seeds;                     ///< in seed order
  std::map<std::string, PropertySpread> summary;    ///< over the seeds with status kOk
  LabResult::Status status = LabResult::kOk;        ///< the worst of the seeds
  std::string message;
  /// The test's resolved options (name: value, unit, meaning), written back in summary.json;
  /// filled by the caller (e.g. describe(UcsOptions)). Strings are not options here.
  std::map<std::string, Property> options;
  int threads = 1;           ///< OpenMP threads per seed
  int jobs = 1;              ///< seeds run at the same time (as used)
  double wall_time_s = 0.0;  ///< of run_lab_seeds [s]
  bool ok() const { return status == LabResult::kOk; }
};

/// A test of the family: runs one seed. Implementations are pure functions of their inputs.
using LabTestFunction = std::function<LabResult(const DemMaterial&, uint64_t seed, int threads)>;

/// Runs `test` on seeds, `jobs` at a time (0 = cores / threads), each on `threads` OpenMP
/// threads, and summarises. `progress` (may be empty) is called after each seed, serialised.
/// The result does not depend on `jobs` (each seed is a pure function of its inputs). An
/// empty or repeated seed list, or threads / jobs < 0, gives status kInvalidInput (no seed
/// run). Never throws for a failed test.
LabSeedsResult run_lab_seeds(const std::string& test_name, const LabTestFunction& test,
                             const DemMaterial& material, const std::vector<uint64_t>& seeds,
                             int threads, int jobs,
                             const std::function<void(const LabResult&, int done, int total)>&
                                 progress = {});

/// The relative path of a seed's curve: curves/<test>_seed<N>.csv, and of its table `name`:
/// curves/<test>_seed<N>_<name>.csv.
std::string lab_curve_path(const std::string& test, uint64_t seed, const std::string& table = "");

/// Options (or any properties) as summary.json writes them: {name: {value, unit,
/// description}}, a non-finite value as null.
nlohmann::ordered_json options_json(const std::map<std::string, Property>& options);

/// What summary.json holds (the keys: docs/lab-tests.md), with the curve and table paths
/// relative to the output folder.
nlohmann::ordered_json lab_summary_json(const LabSeedsResult& result, const std::string& material_file);

/// Writes DIR/summary.json (test, status, per-seed properties and status, summary with units,
/// timings) atomically: to a temporary file first, renamed into place, so a crash never
/// leaves a half-written summary. Also DIR/curves/<test>_seed<N>.csv and the seeds' tables.
/// Throws std::runtime_error when a file cannot be written. The keys: docs/lab-tests.md.
void write_lab_outputs(const LabSeedsResult& result, const std::string& material_file,
                       const std::filesystem::path& dir);

/// Writes a curve as CSV: `comments` as '#' lines, the header of the column names, one line
/// per row (numbers in their shortest exact form; "nan" for a non-finite value).
std::string curve_csv(const Curve& curve, const std::vector<std::string>& comments);

/// The terminal table: a line per seed (status, properties, time), then the summary.
std::string lab_table(const LabSeedsResult& result);

/// What read_lab_summary() finds in a summary.json written by write_lab_outputs.
struct LabSummaryFile {
  std::string test;
  std::string material;
  std::string status;
  std::map<std::string, PropertySpread> summary;
};
/// Reads DIR/summary.json of a lab test. Throws std::runtime_error naming the file on a
/// missing file, invalid JSON or missing keys (a null moment reads as NaN).
LabSummaryFile read_lab_summary(const std::filesystem::path& file);

}  // namespace demcal::lab
