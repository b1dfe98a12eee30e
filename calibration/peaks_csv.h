// Reader of PEAKS.csv: the failure states (sigma_3, sigma_1) of a series of biaxial or triaxial
// tests, the input of `demcal mohr-coulomb` and of fit_mohr_coulomb().
//
// Format (comma-separated, one test per row):
//   # lines starting with '#' and blank lines are skipped (anywhere, also before the header)
//   sigma3[MPa],deviator[MPa]
//   10,38.2
// The header names the column `sigma3` and either `sigma1` or `deviator` (sigma_1 = sigma_3 +
// deviator; not both). Each of them carries its unit in brackets: [Pa], [kPa], [MPa] or [GPa]
// (case-sensitive: "mPa" is not "MPa"); spaces around names and units are allowed
// (" sigma3 [MPa] "). Any other column is ignored. Values are plain decimal numbers; a
// missing, non-numeric or non-finite value is an error. Compression positive.
//
// Failure: the result's ok() is false and message says "FILE:LINE: 'COLUMN': problem"
// (line 0 and no column when they do not apply): missing or unreadable file, empty file, no
// data row, missing column, missing or unknown unit, a row with too few or too many values,
// a bad number. Nothing here throws for bad input.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "calibration/mohr_coulomb.h"

namespace demcal::calibration {

struct PeaksCsv {
  std::vector<FailureState> states;  ///< [Pa], in file order
  std::vector<int> lines;            ///< 1-based file line of each state
  std::string sigma3_column;         ///< header cell as written, e.g. "sigma3[MPa]"
  std::string sigma1_column;         ///< "sigma1[...]" or "deviator[...]" as written
  bool from_deviator = false;        ///< sigma1 = sigma3 + deviator

  // Error (ok() == false): where and what.
  std::string file;          ///< the path as given
  int error_line = 0;        ///< 1-based, 0 when not about one line
  std::string error_column;  ///< the column at fault, empty when none
  std::string problem;       ///< what is wrong; empty on success
  std::string message;       ///< "FILE:LINE: 'COLUMN': problem" (parts left out when unknown)

  bool ok() const { return problem.empty(); }
};

/// Reads the whole file; see the format above. Values are converted to Pa.
PeaksCsv read_peaks_csv(const std::filesystem::path& file);

}  // namespace demcal::calibration
