#include "experiments/scene/scene_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "demcal_version.h"
#include "experiments/scene/breaks_writer.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/progress_reporter.h"
#include "experiments/scene/resolved_scene.h"
#include "experiments/scene/run_checkpoint.h"
#include "experiments/scene/scene_world.h"
#include "experiments/scene/snapshot_writer.h"
#include "experiments/scene/timeseries_writer.h"
#include "experiments/scene/wall_clock.h"

namespace demcal::scene {

namespace {

using Clock = std::chrono::steady_clock;

// Adds the time spent in its scope to a counter.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& total) : total_(total), start_(Clock::now()) {}
  ~ScopedTimer() { total_ += seconds_since(start_); }

 private:
  double& total_;
  Clock::time_point start_;
};

// The files a run writes; a fresh run deletes those an earlier run left behind.
void remove_previous_outputs(const std::filesystem::path& dir) {
  static const char* kFixed[] = {"timeseries.csv", "breaks.csv",     "summary.json",
                                 "resolved_scene.json", "checkpoint.bin", "particles.pvd"};
  std::vector<std::filesystem::path> doomed;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.substr(name.size() - 4) == ".tmp") name.resize(name.size() - 4);
    bool ours = false;
    for (const char* f : kFixed) ours = ours || name == f;
    ours = ours || step_of_file_name(name, "particles", "csv") ||
           step_of_file_name(name, "particles", "vtk") || step_of_file_name(name, "unstable", "csv");
    if (ours) doomed.push_back(entry.path());
  }
  for (const auto& p : doomed) std::filesystem::remove(p);
}

// Stop condition "a group's mean displacement magnitude reaches a distance".
class DisplacementStop {
 public:
  DisplacementStop(const World& world, const StopControl& stop) : distance_(stop.displacement) {
    if (stop.group.empty()) return;
    const int g = world.find_group(stop.group);
    for (int i = 0; i < world.num_particles(); ++i)
      if (world.particle_groups()[i] == g) members_.push_back(i);
  }
  bool reached(const World& world) const {
    if (members_.empty()) return false;
    double sum = 0.0;
    int n = 0;
    for (int i : members_) {
      if (!world.active(i)) continue;
      sum += norm(world.positions()[i] - world.initial_positions()[i]);
      ++n;
    }
    return n > 0 && sum / n >= distance_;
  }

 private:
  double distance_;
  std::vector<int> members_;
};

}  // namespace

SceneRunner::SceneRunner(const SceneDescription& scene, RunOptions options)
    : scene_(scene), options_(std::move(options)) {
  std::string err;
  if (!options_.IsValid(&err)) throw ConfigError("", "run options", 0, err);
}

RunSummary SceneRunner::Run() {
  const Clock::time_point t_start = Clock::now();
  RunSummary summary;
  summary.version = DEMCAL_VERSION;
  summary.scene_file = scene_.scene_file;
  const std::filesystem::path dir =
      options_.output_dir.empty() ? scene_.output.dir : options_.output_dir;
  summary.output_dir = dir;

  // --- set-up: every input error is found here, before the first step --------------------------
  PreparedWorld prepared = build_world(scene_, options_.threads);
  World& world = prepared.world;
  const uint64_t fingerprint = world_fingerprint(world);
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw ConfigError(scene_.scene_file.string(), "output.dir", 0,
                        "cannot create the output folder " + dir.string() +
                            (ec ? ": " + ec.message() : ""));
  }
  const double dt = prepared.dt;
  const OutputControl& out = scene_.output;

  // End step: the first of simulation.steps (or --steps) and end_time; [stop] is checked live.
  int64_t end_step = std::numeric_limits<int64_t>::max();
  std::string end_reason = "stop.displacement";
  const int64_t steps = options_.steps >= 0 ? options_.steps : scene_.stop.steps;
  if (steps >= 0) {
    end_step = steps;
    end_reason = "steps";
  }
  if (scene_.stop.end_time >= 0.0) {
    const double s = std::ceil(scene_.stop.end_time / dt * (1.0 - 1e-12));
    if (s < static_cast<double>(end_step)) {
      end_step = static_cast<int64_t>(s);
      end_reason = "end_time";
    }
  }

  SnapshotWriter snapshots(dir, out.vtk);
  TimeSeriesWriter timeseries(dir / "timeseries.csv", world);
  BreaksWriter breaks(dir / "breaks.csv");
  nlohmann::ordered_json resolved = resolved_scene_json(scene_, prepared);
  resolved["derived"]["output_dir"] = dir.string();
  if (options_.resume) {
    read_checkpoint(dir / "checkpoint.bin", world, fingerprint);
    try {
      timeseries.resume(world.step_count());
    } catch (const std::runtime_error& e) {
      throw ConfigError((dir / "timeseries.csv").string(), "--resume", 0, e.what());
    }
    breaks.start(world);
    snapshots.adopt_existing(world.step_count(), dt);
    write_file_atomically(dir / "resolved_scene.json", resolved.dump(2) + "\n");
  } else {
    remove_previous_outputs(dir);
    write_file_atomically(dir / "resolved_scene.json", resolved.dump(2) + "\n");
    timeseries.start();
    breaks.start(world);
    timeseries.write_row(world, 0, 0);
    snapshots.write(world);
  }
  summary.start_step = world.step_count();
  const int64_t rebuilds_at_start = world.rebuild_count();
  const World::PassSeconds passes_at_start = world.pass_seconds();
  summary.setup_time_s = seconds_since(t_start);

  // --- stepping -------------------------------------------------------------------------------
  const DisplacementStop displacement_stop(world, scene_.stop);
  ProgressReporter progress(options_.quiet ? nullptr : stderr, summary.start_step,
                            end_step == std::numeric_limits<int64_t>::max() ? -1 : end_step,
                            options_.progress_interval_s);
  double output_time = 0.0;
  double particle_steps = 0.0;
  int64_t last_checkpoint = options_.resume ? world.step_count() : -1;
  summary.stop_reason = end_reason;
  // An interrupt (RunOptions::interrupt) or a cancelled step (solver/cancellation.h: the step
  // was not taken, the state is whole) stops the run at a whole step, resumable.
  auto stop_interrupted = [&](const std::string& message) {
    summary.termination = RunTermination::kInterrupted;
    summary.stop_reason.clear();
    summary.message = message;
    ScopedTimer t(output_time);
    write_checkpoint(dir / "checkpoint.bin", world, fingerprint);
    last_checkpoint = world.step_count();
  };
  const Clock::time_point t_loop = Clock::now();
  while (world.step_count() < end_step) {
    if (!world.step()) {
      const WorldStatus& st = world.status();
      if (st.state == WorldState::kCancelled) {
        stop_interrupted(st.message + "; checkpoint.bin holds that step (resume to continue)");
        break;
      }
      summary.termination = st.state == WorldState::kParticleLost ? RunTermination::kParticleLost
                                                                  : RunTermination::kUnstable;
      summary.message = st.message;
      summary.failed_step = st.step;
      summary.failed_particle = st.particle;
      summary.failed_position = st.position;
      summary.stop_reason.clear();
      ScopedTimer t(output_time);
      snapshots.write_failed_state(world);
      break;
    }
    particle_steps += world.num_active();
    breaks.append_new(world);
    const int64_t s = world.step_count();
    bool last = s >= end_step;
    if (!last && displacement_stop.reached(world)) {
      last = true;
      summary.stop_reason = "stop.displacement";
    }
    if (last || s % out.every == 0 || (out.snapshot_every > 0 && s % out.snapshot_every == 0) ||
        (out.checkpoint_every > 0 && s % out.checkpoint_every == 0)) {
      ScopedTimer t(output_time);
      if (last || s % out.every == 0) timeseries.write_row(world, breaks.tension(), breaks.shear());
      if (last || (out.snapshot_every > 0 && s % out.snapshot_every == 0)) snapshots.write(world);
      if (last || (out.checkpoint_every > 0 && s % out.checkpoint_every == 0)) {
        write_checkpoint(dir / "checkpoint.bin", world, fingerprint);
        last_checkpoint = s;
      }
    }
    progress.update(s, particle_steps);
    if (last) break;
    if (options_.interrupt && s % options_.interrupt_every == 0 && options_.interrupt()) {
      stop_interrupted("interrupted at step " + std::to_string(s) + "; checkpoint.bin holds it (resume to continue)");
      break;
    }
  }
  const double loop_time = seconds_since(t_loop);
  progress.finish();
  if (summary.ok() && last_checkpoint != world.step_count()) {
    ScopedTimer t(output_time);  // e.g. steps = 0: the end is the start
    write_checkpoint(dir / "checkpoint.bin", world, fingerprint);
  }

  // --- summary --------------------------------------------------------------------------------
  summary.steps = world.step_count();
  summary.steps_run = summary.steps - summary.start_step;
  summary.simulated_time_s = world.time();
  summary.output_time_s = output_time;
  summary.stepping_time_s = std::max(0.0, loop_time - output_time);
  summary.particle_steps_per_second =
      summary.stepping_time_s > 0.0 ? particle_steps / summary.stepping_time_s : 0.0;
  summary.threads = world.threads();
  summary.dt_s = dt;
  summary.dt_critical_s = prepared.dt_critical;
  summary.particles = world.num_particles();
  summary.active_particles = world.num_active();
  const ContactStats stats = world.contact_stats();
  summary.contacts = stats.contacts;
  summary.wall_contacts = stats.wall_contacts;
  summary.max_overlap_m = stats.max_overlap;
  summary.kinetic_energy_J = world.kinetic_energy();
  summary.bonds_created = prepared.bonds_created;
  summary.bonds_intact = world.bonds_intact();
  summary.bonds_broken = breaks.total();
  summary.bonds_broken_tension = breaks.tension();
  summary.bonds_broken_shear = breaks.shear();
  summary.bonds_broken_compression = breaks.compression();
  summary.neighbour_rebuilds = world.rebuild_count() - rebuilds_at_start;
  summary.listed_pairs = world.listed_pairs();
  summary.listed_wall_pairs = world.listed_wall_pairs();
  {
    const World::PassSeconds& ps = world.pass_seconds();
    summary.rebuild_time_s = ps.rebuild - passes_at_start.rebuild;
    summary.pair_forces_time_s = ps.pairs - passes_at_start.pairs;
    summary.integrate_time_s = ps.integrate - passes_at_start.integrate;
    summary.other_step_time_s = ps.other - passes_at_start.other;
  }
  for (const Group& g : world.groups()) summary.groups.push_back(g.name);
  if (summary.ok())
    summary.message = "reached the stop condition " + summary.stop_reason + " at step " +
                      std::to_string(summary.steps);
  summary.wall_time_s = seconds_since(t_start);
  write_file_atomically(dir / "summary.json", summary.ToJson().dump(2) + "\n");
  return summary;
}

RunSummary run_scene(const SceneDescription& scene, const RunOptions& options) {
  return SceneRunner(scene, options).Run();
}

}  // namespace demcal::scene
