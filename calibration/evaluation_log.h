// The evaluation log of a calibration campaign: one CSV row per simulation (a suite run at
// one parameter vector), appended and flushed as each completes, so that a campaign killed at
// any moment loses at most the evaluation in flight, and a resumed campaign takes repeated
// points from the log instead of running them again.
//
// Format (evaluations.csv; units in the header):
//   # demcal calibration log; <free text>
//   index[-],status,<parameter>[unit],...,<observable>[unit],...,r_<observable>[-],...,
//   [std_<observable>[unit],...,]objective[-],wall_time_s[s],message
// The std_ columns (the sample standard deviation of each observable over the specimen seeds
// of the evaluation) are there only in a log opened with seed_statistics (a campaign on
// several seeds); its observables are then the means over the seeds.
// Numbers are written in their shortest round-trip form, so a value read back is the value
// written, bit for bit: a point is "the same" when every parameter is equal exactly. The
// message has its commas and line breaks replaced (it is the last column, never quoted); it
// ends with "dt reruns: N" when N tests of the evaluation were rerun at a smaller dt.
// A last line without its line break (the process died while writing it) is ignored when the
// log is read back.
//
// Errors (a header that does not match the campaign's parameters and observables, a row that
// cannot be read) throw std::runtime_error naming the file and line.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace demcal::calibration {

struct EvaluationRecord {
  int index = 0;                    ///< 0, 1, ... in the order of completion
  std::string status;               ///< "ok" or the suite's failure ("tests_failed", ...)
  std::vector<double> parameters;   ///< physical values, in the campaign's order
  std::vector<double> observables;  ///< NaN where not available
  std::vector<double> residuals;    ///< weighted residuals of the targets
  /// Sample std of each observable over the seeds (a log with seed statistics; else empty).
  std::vector<double> observable_std;
  double objective = 0.0;           ///< [-] sum of squared residuals (NaN when failed)
  double wall_time_s = 0.0;         ///< [s]
  std::string message;
  /// Tests of this evaluation rerun at a smaller dt after the time-step guard. Not a column:
  /// the message carries it as "dt reruns: N" (dt_reruns_in_message reads it back).
  int dt_reruns = 0;
};

/// N of a "dt reruns: N" in an evaluation's message; 0 when there is none.
int dt_reruns_in_message(const std::string& message);

/// Column names: the parameter and observable names with their units, e.g.
/// {"bonds.tensile_strength", "Pa"}.
struct LogColumn {
  std::string name;
  std::string unit;
};

class EvaluationLog {
 public:
  /// Opens `file` for appending. With resume = true an existing file is read back first (its
  /// header must be the one these columns give); with resume = false an existing file is
  /// an error (a campaign never overwrites another's log). Creates the file with its header
  /// when it does not exist.
  EvaluationLog(std::filesystem::path file, std::vector<LogColumn> parameters,
                std::vector<LogColumn> observables, bool resume, const std::string& comment = "",
                bool seed_statistics = false);

  /// The records read back at opening and appended since, in order.
  const std::vector<EvaluationRecord>& records() const { return records_; }
  /// The first record whose parameters equal `parameters` exactly, if any.
  std::optional<EvaluationRecord> find(const std::vector<double>& parameters) const;
  /// Appends a record (its index is set to the next one) and flushes it to the file.
  const EvaluationRecord& append(EvaluationRecord record);

  const std::filesystem::path& file() const { return file_; }
  /// The header line these columns give.
  std::string header() const;

 private:
  void read_back();
  std::filesystem::path file_;
  std::vector<LogColumn> parameters_, observables_;
  bool seed_statistics_ = false;
  std::vector<EvaluationRecord> records_;
  std::ofstream out_;
};

}  // namespace demcal::calibration
