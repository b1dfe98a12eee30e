// The shortening experiment: build (or read) the initial model, bond the rock, push the left
// wall, and write the outputs of docs/shortening.md into the output folder OUT:
//
//   resolved_config.json  every key of the sandbox file with the value used, and the material
//   initial_model.csv     the rock at the start of the shortening (sandbox frame, coloured)
//   run.json              frame, dt, wall speed, steps per km, stress thickness, counts
//   snapshots/            every output interval and at the end (run_outputs.h): all_<step>.txt
//                         (paper format, km), stress_<step>.csv, bonds_<step>.csv
//   particles/            particles_<step>.csv (+ .vtk, particles.pvd) with the walls
//   timeseries.csv        wall forces, energies, bonds broken (experiments/scene)
//   breaks.csv            one row per bond failure (step, time[s], bond, i, j, x[m], y[m], mode)
//   checkpoint.bin        the state at the last checkpoint; --resume continues from it
//   summary.json          what happened, how fast, how many particles were lost
//
// A run that goes unstable stops with termination "unstable" and keeps everything written so
// far (the failing state goes to particles/unstable_<step>.csv, never over a snapshot). A
// resumed run rebuilds the World from initial_model.csv with the same bonds, checks that the
// checkpoint belongs to it, and continues bitwise identically (any thread count).
//
// ShorteningRunOptions::interrupt (set by the Python module for Ctrl-C, never by the command)
// stops a run at a whole step with termination "interrupted": checkpoint.bin, timeseries.csv,
// breaks.csv and summary.json are written at that step, so `resume` continues it bitwise. It is
// asked before the first shortening step (after the generation and settling, which it does not
// stop) and every interrupt_every steps.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "experiments/shortening/sandbox_config.h"

namespace demcal::shortening {

struct ShorteningRunOptions {
  std::filesystem::path out_dir;              ///< empty = config.output.dir
  std::optional<std::filesystem::path> from;  ///< initial model file; none = generate and settle
  std::optional<double> total_shortening;     ///< [m] replaces shortening.total
  bool resume = false;                        ///< continue from OUT/checkpoint.bin
  /// A fresh run into a folder that holds a run (checkpoint.bin) is refused unless this is set;
  /// then the earlier run's files are deleted once the new input has been checked.
  bool overwrite = false;
  bool quiet = false;                         ///< no progress on stderr
  int threads = -1;                           ///< -1 = config.threads
  double progress_interval_s = 1.0;
  /// With `from`: move every rock coordinate by one unit in the last place, up or down, drawn
  /// from this seed (ensemble.h: perturb_last_bit); 0 = the model as given. Recorded in
  /// run.json's `initial_model`.
  uint64_t perturbation_seed = 0;
  /// Asked every interrupt_every steps when set: true stops the run there ("interrupted").
  std::function<bool()> interrupt;
  int64_t interrupt_every = 100;  ///< [steps], > 0
  /// Called every progress_every steps when set, and at the end: (step, end step).
  std::function<void(int64_t step, int64_t end_step)> progress;
  int64_t progress_every = 1000;  ///< [steps], > 0
};

struct ShorteningSummary {
  enum class Termination { kCompleted, kUnstable, kInterrupted };
  Termination termination = Termination::kCompleted;
  std::string message;
  std::filesystem::path output_dir;
  std::string initial_model;          ///< where it came from
  int threads = 0;
  int64_t start_step = 0, steps = 0, end_step = 0;
  double dt_s = 0.0, dt_critical_s = 0.0;
  double wall_speed_m_per_s = 0.0;
  double shortening_m = 0.0;          ///< reached
  double total_shortening_m = 0.0;    ///< asked
  int64_t rock_particles = 0;         ///< at the start
  int64_t rock_active = 0;            ///< at the end
  int64_t wall_particles = 0;
  int64_t bonds_created = 0, bonds_intact = 0, bonds_broken_tension = 0, bonds_broken_shear = 0;
  int64_t bonds_broken_compression = 0;  ///< crushed bonds (a compressive strength); JSON when > 0
  double thickness_m = 0.0;
  double settling_time_s = 0.0;       ///< generation and settling (0 for --from or --resume)
  double settling_particle_steps_per_second = 0.0;
  double stepping_time_s = 0.0, output_time_s = 0.0, wall_time_s = 0.0;
  double particle_steps_per_second = 0.0;
  int64_t snapshots_written = 0;
  double max_overlap_m = 0.0;         ///< at the end
  // Surface processes (surface_processes.h); in summary.json only when configured.
  bool surface_processes = false;
  std::string length_unit = "km";     ///< of BriefReport and the message (analysis.length_unit)
  int64_t particles_deposited = 0;    ///< by the sedimentation events, over the whole run
  int64_t particles_eroded = 0;       ///< by the erosion events (initial pile and deposits)
  int64_t eroded_from_pile = 0;       ///< of them, grains of the initial pile
  int64_t surface_events = 0;

  bool ok() const { return termination == Termination::kCompleted; }
  nlohmann::ordered_json ToJson() const;
  std::string BriefReport() const;
};

/// Runs (or resumes) the experiment. Throws scene::ConfigError for bad input found before the
/// first step (initial model file, time step above the limit, a folder holding another run
/// without overwrite, a missing checkpoint or one past the requested end on resume) and
/// std::runtime_error when an output cannot be written. Nothing in the output folder is
/// deleted before every input check has passed.
///
/// Extending a finished run (--resume with a larger total): the state continues bitwise as an
/// uninterrupted run; the snapshot, checkpoint and time-series row of the old end stay even
/// when that end is not on the output grid.
ShorteningSummary run_shortening(const SandboxConfig& config, const ShorteningRunOptions& options);

}  // namespace demcal::shortening
