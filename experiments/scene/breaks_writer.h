// breaks.csv: one row per bond failure, appended (and flushed) in the step it happens.
//
// Columns: step, time[s], bond, i, j, x[m], y[m], mode. `step` is the step count after the
// step in which the bond broke (the time-series row of that step is the first to count it),
// time[s] = step x dt; (x, y) is the contact point (midpoint of the centres); mode is
// "tension" or "shear". Also keeps the counts of each mode for the time series.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "solver/world.h"

namespace demcal::scene {

class BreaksWriter {
 public:
  explicit BreaksWriter(std::filesystem::path file) : file_(std::move(file)) {}

  /// (Re)writes the file: the header and every break the world has recorded so far (none at
  /// the start of a run; those before the checkpoint on resume). Then opens it for appending.
  void start(const World& world);
  /// Appends the breaks recorded since the last call. Cheap when there are none.
  void append_new(const World& world);

  int64_t tension() const { return tension_; }
  int64_t shear() const { return shear_; }
  int64_t compression() const { return compression_; }  ///< crushed bonds (a compressive strength)
  int64_t total() const { return tension_ + shear_ + compression_; }

 private:
  std::string rows(const World& world, std::size_t from);

  std::filesystem::path file_;
  std::ofstream out_;
  std::size_t written_ = 0;
  int64_t tension_ = 0, shear_ = 0, compression_ = 0;
};

}  // namespace demcal::scene
