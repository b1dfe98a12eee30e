// Bond failures of a shortening run counted per km of shortening (the paper's Fig. 7: 1611
// newly broken bonds for 0-1 km, 1826 for 3-4 km), split by mode, cumulative, and near fixed
// monitoring points (Fig. 9c style).
//
// Input: OUT/breaks.csv written by the run, one row per bond failure, columns (any order,
// extra columns ignored):
//   step, time[s], bond, i, j, x[m], y[m], mode      (mode "tension" or "shear")
// with x, y the contact point at failure in the run's frame [m].
//
// Shortening of a break: s = step x shortening_per_step_m (the wall position at the end of the
// step in which the bond failed). Bin k (from 0) holds the breaks with k L < s <= (k + 1) L,
// L = bin_shortening_m (1 km), and step 0 falls in bin 0: "0-1 km" are steps 1 .. 10,000 at
// 0.1 m per step. Bins run from 0 to the last break's bin, or up to total_shortening_m when
// that is larger (so quiet kilometres at the end count as 0).
//
// Monitoring: a break counts for a point when its contact point is within monitoring_radius_m
// of the point (distance <= radius). The points are FIXED in space (the paper's PF1..PF4 are
// material points followed through the run; following particles is not done here). Default
// points (default_monitoring_points): PF1..PF4 read from the paper's Fig. 9a at their initial
// positions, x = 6, 12, 20.5, 35 km, y = 2.5 km above the base.
//
// Outputs:
//   bond_breaks.csv       bin,shortening_from[km],shortening_to[km],step_from,step_to,
//                         breaks,tension,shear,cumulative,cumulative_tension,cumulative_shear
//   monitoring_breaks.csv point,x[m],y[m],radius[m],bin,shortening_from[km],shortening_to[km],
//                         breaks,tension,shear,cumulative
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/vec2.h"

namespace demcal::analysis {

/// kCompression: a bond crushed by a compressive strength (bonds.compressive_strength); the
/// tables count it in `breaks` only (breaks - tension - shear), the JSON as "compression".
enum class BreakMode { kTension, kShear, kCompression };
const char* to_string(BreakMode mode);  ///< "tension" / "shear" / "compression"

struct BondBreakRecord {
  int64_t step = 0;
  double time_s = 0.0;
  int64_t bond = 0, i = 0, j = 0;
  Vec2 position;  ///< contact point [m]
  BreakMode mode = BreakMode::kTension;
};

/// Reads breaks.csv. False with `error` naming the file, line and column for an unreadable or
/// empty file, a missing column, a non-numeric value, a negative step or an unknown mode. A file
/// with a header and no rows is valid (no bond broke).
bool read_bond_breaks(const std::filesystem::path& file, std::vector<BondBreakRecord>* records,
                      std::string* error);

struct MonitoringPoint {
  std::string name;
  Vec2 position;  ///< [m] in the run's frame
};
/// PF1 (6, 2.5) km, PF2 (12, 2.5) km, PF3 (20.5, 2.5) km, PF4 (35, 2.5) km (from Fig. 9a).
std::vector<MonitoringPoint> default_monitoring_points();

struct BondBreakOptions {
  double shortening_per_step_m = 0.0;  ///< [m] (run.json shortening_per_step_m); > 0
  double bin_shortening_m = 1000.0;    ///< [m] shortening per bin (the paper's 1 km)
  double total_shortening_m = 0.0;     ///< [m] bins extend at least to here; 0 = last break
  double monitoring_radius_m = 1000.0; ///< [m] radius around each monitoring point; > 0
  std::vector<MonitoringPoint> points = default_monitoring_points();  ///< may be empty

  /// False with a message for a non-positive step shortening, bin or radius, a negative total,
  /// an empty or repeated point name or a non-finite point.
  bool IsValid(std::string* error) const;
};

struct BreakBin {
  int index = 0;
  double from_m = 0.0, to_m = 0.0;   ///< shortening range (from, to] [m]
  int64_t step_from = 0, step_to = 0;  ///< steps of the range (inclusive)
  int64_t breaks = 0, tension = 0, shear = 0;
  int64_t cumulative = 0, cumulative_tension = 0, cumulative_shear = 0;
};

struct MonitoringSeries {
  MonitoringPoint point;
  std::vector<BreakBin> bins;  ///< the same bins as the totals
};

struct BondBreakCounts {
  std::vector<BreakBin> bins;
  std::vector<MonitoringSeries> monitoring;
  int64_t breaks = 0, tension = 0, shear = 0, compression = 0;
  double bin_shortening_m = 0.0, monitoring_radius_m = 0.0;
  nlohmann::ordered_json to_json() const;
};

/// The bin of a break at `step` (see the file comment).
int break_bin(int64_t step, double shortening_per_step_m, double bin_shortening_m);

/// Counts (options must be valid).
BondBreakCounts count_bond_breaks(const std::vector<BondBreakRecord>& records,
                                  const BondBreakOptions& options);

bool write_bond_breaks_csv(const BondBreakCounts& counts, const std::filesystem::path& file,
                           std::string* error);
bool write_monitoring_breaks_csv(const BondBreakCounts& counts, const std::filesystem::path& file,
                                 std::string* error);

}  // namespace demcal::analysis
