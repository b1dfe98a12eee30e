// The stress and bond-break analyses of a shortening run's output folder, in one call for the
// `analyze` command: analyze_run_outputs(OUT, DIR, options).
//
// Reads (OUT is the folder `demcal shortening` writes; the run's frame, lengths in m):
//   OUT/run.json                      dt_s, wall_speed_m_per_s, shortening_per_step_m,
//                                     thickness_m, density_kg_per_m3, gravity_m_per_s2,
//                                     layer_top_m (other keys ignored)
//   OUT/snapshots/stress_<step>.csv   particle dipoles (stress_field.h)
//   OUT/breaks.csv                    bond failures (bond_breaks.h)
//   OUT/snapshots/{all_,stress_,bonds_}<step>.* only for the last step (the run's length)
// Writes into DIR:
//   stress/stress_<step>.csv          the grid stress of each stress file (same name as input)
//   stress/overburden.csv             overburden check of the first stress file (lowest step)
//   bond_breaks.csv, monitoring_breaks.csv
// and returns a summary (nlohmann::ordered_json) for DIR/summary.json.
//
// Status: kOk when every file present was analysed; kNothingToDo when run.json holds what is
// needed but neither stress files nor breaks.csv exist; kInvalidInput when run.json is missing
// or malformed or a file is malformed (the error names file, line and column; the other files
// are still analysed and their results written). A missing part is skipped with a note.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/analysis/bond_breaks.h"
#include "experiments/analysis/stress_field.h"

namespace demcal::analysis {

/// The values of OUT/run.json that the analyses use; nullopt where the key is absent.
struct ShorteningRunInfo {
  std::optional<double> dt_s, wall_speed_m_per_s, shortening_per_step_m, thickness_m,
      density_kg_per_m3, gravity_m_per_s2, layer_top_m;
  /// shortening_per_step_m, else dt_s x wall_speed_m_per_s when both are present.
  std::optional<double> step_shortening_m() const;
};

/// Reads run.json. False with `error` naming the file (and key) for a missing or unparsable
/// file, a non-object top level, or a listed key that is not a finite number.
bool read_run_info(const std::filesystem::path& file, ShorteningRunInfo* info, std::string* error);

struct RunOutputOptions {
  /// Grid options; thickness_m = 0 means "from run.json".
  StressFieldOptions stress;
  /// Overburden bins; density, gravity and thickness = 0 mean "from run.json"; layer_top_m = 0
  /// means run.json layer_top_m when present, else the estimate from the particles.
  OverburdenOptions overburden;
  /// Break counts; shortening_per_step_m = 0 means "from run.json"; total_shortening_m = 0
  /// means "the last snapshot step x shortening per step".
  BondBreakOptions breaks;

  /// Checks the options that do not come from run.json (cell size, bins, radius, points).
  bool IsValid(std::string* error) const;
};

struct FieldReport {
  enum class Status { kOk, kNothingToDo, kInvalidInput };
  Status status = Status::kOk;
  std::vector<std::string> errors;  ///< file:line: problem (kInvalidInput)
  std::vector<std::string> notes;   ///< skipped parts and remarks
  std::vector<std::filesystem::path> written;
  nlohmann::ordered_json summary;   ///< {"run_dir", "run", "stress", "bond_breaks", "notes"}
  /// The grids written to stress/, by step (for callers that want them in memory: the
  /// Python module's demcal.analyze).
  struct StepStress {
    std::string file;  ///< stress_<step>.csv
    int64_t step = 0;
    StressField field;
  };
  std::vector<StepStress> stress_fields;
  std::optional<BondBreakCounts> break_counts;  ///< what bond_breaks.csv holds
  bool ok() const { return status == Status::kOk; }
  /// One line per error and note, e.g. for the command's log.
  std::string BriefReport() const;
};
const char* to_string(FieldReport::Status s);  ///< "ok", "nothing_to_do", "invalid_input"

FieldReport analyze_run_outputs(const std::filesystem::path& run_dir,
                                const std::filesystem::path& out_dir,
                                const RunOutputOptions& options);

}  // namespace demcal::analysis
