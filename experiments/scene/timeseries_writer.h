// timeseries.csv: one row of measurements every `output.every` steps (and at step 0 and the
// last step), flushed row by row so that a running or crashed run can be inspected.
//
// Columns: step, time[s], kinetic_energy[J] (translation + rotation), contacts (particle pairs
// with overlap > 0), wall_contacts, max_overlap[m], bonds_intact, bonds_broken,
// bonds_broken_tension, bonds_broken_shear, active_particles, then for each line wall
// <name>_fx[N], <name>_fy[N] (force of the particles on the wall) and for each group with a
// fixity <name>_fx[N], <name>_fy[N] (World::group_contact_force: the contact force on the
// group's particles).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "solver/world.h"

namespace demcal::scene {

class TimeSeriesWriter {
 public:
  /// The columns follow the world's walls and fixed groups.
  TimeSeriesWriter(std::filesystem::path file, const World& world);

  /// Starts a new file with the header.
  void start();
  /// For a resumed run: keeps the header and the rows up to `step`, drops the later ones and
  /// appends from there. Throws std::runtime_error when the file is missing or its header is
  /// not this scene's.
  void resume(int64_t step);
  /// Appends the row of the world's current state. bonds_broken_* come from the caller (the
  /// breaks writer keeps the counts by mode).
  void write_row(const World& world, int64_t broken_tension, int64_t broken_shear);

  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string header() const;

  std::filesystem::path file_;
  std::vector<std::string> columns_;
  std::vector<int> fixed_groups_;
  std::ofstream out_;
};

}  // namespace demcal::scene
