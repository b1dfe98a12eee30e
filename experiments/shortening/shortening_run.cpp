#include "experiments/shortening/shortening_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "demcal_version.h"
#include "experiments/material/material_file.h"
#include "experiments/scene/breaks_writer.h"
#include "experiments/scene/config_error.h"
#include "experiments/scene/json_number.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/progress_reporter.h"
#include "experiments/scene/run_checkpoint.h"
#include "experiments/scene/snapshot_writer.h"
#include "experiments/scene/timeseries_writer.h"
#include "experiments/shortening/run_snapshot_files.h"
#include "experiments/shortening/ensemble.h"
#include "experiments/shortening/sandbox_builder.h"
#include "experiments/scene/wall_clock.h"

namespace demcal::shortening {

using scene::seconds_since;

namespace {

using Clock = std::chrono::steady_clock;
using scene::ConfigError;

// Files and folders of a run; a fresh run deletes what an earlier run left.
// Called only once every input check has passed. Subfolders are removed only from a folder
// that a demcal run made (it holds run.json), never from an arbitrary folder of that name.
void remove_previous_outputs(const std::filesystem::path& dir) {
  const bool ours = std::filesystem::exists(dir / "run.json");
  for (const char* f : {"timeseries.csv", "breaks.csv", "summary.json", "run.json",
                        "resolved_config.json", "checkpoint.bin", "initial_model.csv",
                        "surface_events.csv"})
    std::filesystem::remove(dir / f);
  if (ours)
    for (const char* d : {"snapshots", "particles", "analysis", "compare"})
      std::filesystem::remove_all(dir / d);
}

// The initial_model of an earlier run.json (for a resumed run's provenance), or `fallback`.
std::string earlier_source(const std::filesystem::path& run_json, const std::string& fallback) {
  try {
    std::ifstream in(run_json);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("initial_model") && j["initial_model"].is_string())
      return j["initial_model"].get<std::string>();
  } catch (const std::exception&) {
  }
  return fallback;
}

std::string km(double m) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.2f", m / 1000.0);
  return b;
}

// A shortening in the run's unit, with it: "1.25 km" or, at laboratory scale, "0.0125 m".
std::string length_text(double m, const std::string& unit) {
  if (unit != "m") return km(m) + " km";
  char b[32];
  std::snprintf(b, sizeof(b), "%.4f m", m);
  return b;
}

}  // namespace

nlohmann::ordered_json ShorteningSummary::ToJson() const {
  using scene::json_number;
  nlohmann::ordered_json j;
  j["version"] = DEMCAL_VERSION;
  j["termination"] = ok() ? "completed"
                     : termination == Termination::kInterrupted ? "interrupted"
                                                                : "unstable";
  j["message"] = message;
  j["output_dir"] = output_dir.string();
  j["initial_model"] = initial_model;
  j["threads"] = threads;
  j["start_step"] = start_step;
  j["steps"] = steps;
  j["end_step"] = end_step;
  j["dt_s"] = json_number(dt_s);
  j["dt_critical_s"] = json_number(dt_critical_s);
  j["wall_speed_m_per_s"] = json_number(wall_speed_m_per_s);
  j["shortening_m"] = json_number(shortening_m);
  j["total_shortening_m"] = json_number(total_shortening_m);
  j["rock_particles_start"] = rock_particles;
  j["rock_particles_end"] = rock_active;
  j["particles_lost"] = rock_particles - rock_active;
  j["wall_particles"] = wall_particles;
  j["bonds_created"] = bonds_created;
  j["bonds_intact"] = bonds_intact;
  j["bonds_broken_tension"] = bonds_broken_tension;
  j["bonds_broken_shear"] = bonds_broken_shear;
  if (bonds_broken_compression > 0) j["bonds_broken_compression"] = bonds_broken_compression;
  j["thickness_m"] = json_number(thickness_m);
  j["settling_time_s"] = json_number(settling_time_s);
  j["settling_particle_steps_per_second"] = json_number(settling_particle_steps_per_second);
  j["stepping_time_s"] = json_number(stepping_time_s);
  j["output_time_s"] = json_number(output_time_s);
  j["wall_time_s"] = json_number(wall_time_s);
  j["particle_steps_per_second"] = json_number(particle_steps_per_second);
  j["snapshots_written"] = snapshots_written;
  j["max_overlap_m"] = json_number(max_overlap_m);
  if (surface_processes) {
    j["particles_lost"] = rock_particles - rock_active - eroded_from_pile;
    j["particles_deposited"] = particles_deposited;
    j["particles_eroded"] = particles_eroded;
    j["surface_events"] = surface_events;
  }
  return j;
}

std::string ShorteningSummary::BriefReport() const {
  char b[768];
  std::snprintf(b, sizeof(b),
                "%s: %s of %s shortening (steps %lld..%lld, dt %.3g s, %d threads)\n"
                "  rock particles %lld -> %lld (%lld lost), bonds %lld created, %lld broken "
                "(%lld tension, %lld shear)\n"
                "  stepping %.1f s (%.3g particle-steps/s), outputs %.1f s, settling %.1f s, "
                "wall %.1f s\n",
                ok() ? "completed" : termination == Termination::kInterrupted ? "interrupted" : "UNSTABLE",
                length_text(shortening_m, length_unit).c_str(),
                length_text(total_shortening_m, length_unit).c_str(), static_cast<long long>(start_step),
                static_cast<long long>(steps), dt_s, threads,
                static_cast<long long>(rock_particles), static_cast<long long>(rock_active),
                static_cast<long long>(rock_particles - rock_active - eroded_from_pile),
                static_cast<long long>(bonds_created),
                static_cast<long long>(bonds_broken_tension + bonds_broken_shear +
                                       bonds_broken_compression),
                static_cast<long long>(bonds_broken_tension),
                static_cast<long long>(bonds_broken_shear), stepping_time_s,
                particle_steps_per_second, output_time_s, settling_time_s, wall_time_s);
  std::string s = b;
  if (bonds_broken_compression > 0)
    s += "  of the broken bonds " + std::to_string(bonds_broken_compression) + " were crushed (compression)\n";
  if (surface_processes)
    s += "  surface: " + std::to_string(surface_events) + " events, " +
         std::to_string(particles_deposited) + " grains deposited, " +
         std::to_string(particles_eroded) + " eroded (" + std::to_string(eroded_from_pile) +
         " of the initial pile)\n";
  if (!ok()) s += "  " + message + "\n";
  return s;
}

ShorteningSummary run_shortening(const SandboxConfig& c, const ShorteningRunOptions& o) {
  if (o.interrupt_every <= 0 || o.progress_every <= 0)
    throw std::invalid_argument("ShorteningRunOptions: interrupt_every and progress_every must be > 0");
  const Clock::time_point t_start = Clock::now();
  ShorteningSummary sum;
  const std::filesystem::path dir = o.out_dir.empty() ? c.output.dir : o.out_dir;
  sum.output_dir = dir;
  const std::filesystem::path snap_dir = dir / "snapshots";
  const std::filesystem::path particle_dir = dir / "particles";
  const std::string dir_key = o.out_dir.empty() ? "output.dir" : "--out";
  {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw ConfigError(c.file.string(), dir_key, 0,
                        "cannot create the output folder " + dir.string());
  }
  if (!o.resume && !o.overwrite && std::filesystem::exists(dir / "checkpoint.bin"))
    throw ConfigError((dir / "checkpoint.bin").string(), dir_key, 0,
                      "the folder holds a shortening run: give --resume to continue it or "
                      "--overwrite to replace it (nothing was deleted)");
  const double per_step = c.shortening_per_step();
  const std::string unit = c.analysis.unit(c.box.width);  // of the progress lines and messages
  sum.length_unit = unit;
  const double total = o.total_shortening ? *o.total_shortening : c.shortening.total;
  if (!(total >= 0.0) || !std::isfinite(total))
    throw ConfigError(c.file.string(), "--total-shortening", 0, "must be a finite length >= 0 [m]");
  const int64_t end_step = static_cast<int64_t>(std::llround(total / per_step));
  if (std::abs(end_step * per_step - total) > 1e-6 * std::max(1.0, total))
    throw ConfigError(c.file.string(), "--total-shortening", 0,
                      "is not a whole number of steps of wall_speed x dt = " +
                          std::to_string(per_step) + " m");
  sum.end_step = end_step;
  sum.total_shortening_m = total;
  sum.wall_speed_m_per_s = c.shortening.wall_speed;
  sum.dt_s = c.shortening.dt;

  // --- the initial model ----------------------------------------------------------------------
  InitialModelResult model;
  if (o.resume) {
    const auto f = dir / "initial_model.csv";
    if (!std::filesystem::exists(f) || !std::filesystem::exists(dir / "checkpoint.bin"))
      throw ConfigError(f.string(), "--resume", 0,
                        "nothing to resume in " + dir.string() +
                            " (initial_model.csv and checkpoint.bin are written by a run)");
    model = read_initial_model(c, f);
    sum.initial_model = earlier_source(dir / "run.json", f.string());
  } else {
    if (o.from) {
      model = read_initial_model(c, *o.from);
      if (o.perturbation_seed != 0) {
        perturb_last_bit(model.rock, o.perturbation_seed);
        model.source += " (last bit perturbed, seed " + std::to_string(o.perturbation_seed) + ")";
      }
    } else {
      if (o.perturbation_seed != 0)
        throw ConfigError(c.file.string(), "--perturbations", 0,
                          "perturbs a given initial model: give --from (a generated packing varies with --seeds)");
      model = generate_initial_model(c, o.quiet ? nullptr : stderr, o.threads);
      if (!model.ok()) {
        sum.termination = ShorteningSummary::Termination::kUnstable;
        sum.message = model.message;
        if (model.status == InitialModelResult::Status::kInvalidInput)
          throw ConfigError(c.file.string(), "generation", 0, model.message);
        remove_previous_outputs(dir);  // the settling went unstable: a result of this run
        sum.wall_time_s = seconds_since(t_start);
        scene::write_file_atomically(dir / "summary.json", sum.ToJson().dump(2) + "\n");
        return sum;
      }
      sum.settling_time_s = model.settling.wall_time_s;
      if (model.settling.stepping_time_s > 0)
        sum.settling_particle_steps_per_second =
            model.settling.particle_steps / model.settling.stepping_time_s;
    }
    sum.initial_model = model.source;
  }

  // --- the World, its bonds and time step ----------------------------------------------------
  SandboxWorldOptions wo;
  wo.rock_friction = c.material.friction;
  wo.wall_friction = c.walls.base();
  wo.backstop_friction = c.walls.backstop();
  wo.far_wall_friction = c.walls.far_wall();
  const bool moving_base = c.shortening.driver == ShorteningDriver::kBase;
  wo.left_wall_speed = moving_base ? 0.0 : c.shortening.wall_speed;
  wo.base_speed = moving_base ? c.shortening.wall_speed : 0.0;
  wo.base_travel = total;
  wo.damping = c.shortening.damping;
  wo.damping_coefficient = c.shortening.damping_coefficient;
  wo.dashpot_coefficient = c.shortening.dashpot_coefficient;
  wo.threads = o.threads >= 0 ? o.threads : c.threads;
  wo.max_step_fraction = c.shortening.max_step_fraction;
  if (c.stratigraphy.enabled())
    wo.strata = assign_strata(c.stratigraphy, model.rock, c.file.string());
  // Syn-kinematic sedimentation: a pool of grains built with the World, inactive until an event
  // brings them in (surface_processes.h). Sized for the config's whole run, so that a run
  // resumed with another --total-shortening (up to it) has the same World.
  const SurfaceProcess& sed = c.surface.sedimentation;
  const SurfaceProcess& ero = c.surface.erosion;
  const int64_t config_end = std::max(end_step, c.shortening_steps());
  const std::vector<int64_t> sed_steps = surface_event_steps(sed, per_step, end_step);
  const std::vector<int64_t> ero_steps = surface_event_steps(ero, per_step, end_step);
  if (sed.enabled) {
    const int layer = sediment_layer(c);
    const biaxial::DemMaterial* sm = layer >= 0 ? &c.stratigraphy.layers[layer].material : &c.material;
    int64_t pool = sed.pool;
    const std::vector<int64_t> all_steps = surface_event_steps(sed, per_step, config_end);
    if (pool == 0 && !all_steps.empty()) {
      double pile = 0.0, mean_area = 0.0;
      for (const auto& p : model.rock) pile += M_PI * p.radius * p.radius;
      for (const biaxial::ParticleSize& z : sm->sizes) mean_area += z.fraction * M_PI * z.radius * z.radius;
      pool = estimate_pool(c.box.width, sed.level_at(static_cast<int>(all_steps.size()) - 1), pile,
                           mean_area);
    }
    wo.pool_radii = pool_radii(sm->sizes, pool);
  }
  WorldSetup setup = sandbox_world_setup(c, model.rock, wo);
  sum.thickness_m = stress_thickness(c, model.rock);
  std::optional<World> built;
  try {
    built.emplace(std::move(setup));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.file.string(), c.stratigraphy.enabled() ? "stratigraphy" : "material", 0,
                      std::string("the sandbox's World cannot be built: ") + e.what());
  }
  World& world = *built;
  const int pool_first = world.num_particles() - static_cast<int>(wo.pool_radii.size());
  std::vector<int> pool_ids;
  for (int i = pool_first; i < world.num_particles(); ++i) pool_ids.push_back(i);
  if (!pool_ids.empty()) world.remove_particles(pool_ids);
  if (c.stratigraphy.enabled()) {
    std::vector<int> material_of_layer;
    for (const StratigraphyLayer& l : c.stratigraphy.layers)
      material_of_layer.push_back(world.materials().find(l.name));
    for (const BondRule& rule :
         strata_bond_rules(c.stratigraphy, material_of_layer, kRockGroup, sum.thickness_m))
      sum.bonds_created += world.create_bonds(rule);
  } else {
    BondRule rule;
    rule.groups = {kRockGroup};
    rule.gap_tolerance = c.material.bond_gap_tolerance;
    rule.parameters = c.material.bond_parameters(sum.thickness_m);
    sum.bonds_created = c.material.bonded ? world.create_bonds(rule) : 0;
  }
  world.set_time_step(c.shortening.dt);
  sum.dt_critical_s = world.critical_time_step();
  if (c.shortening.dt > c.shortening.max_dt_ratio * sum.dt_critical_s)
    throw ConfigError(c.file.string(), "shortening.dt", 0,
                      "dt = " + std::to_string(c.shortening.dt) + " s is above " +
                          std::to_string(c.shortening.max_dt_ratio) +
                          " x the critical estimate " + std::to_string(sum.dt_critical_s) +
                          " s of the bonded initial model (raise shortening.max_dt_ratio to run "
                          "it on purpose)");
  const uint64_t fingerprint = scene::world_fingerprint(world);
  // Every input is checked: only now may a fresh run clear the folder of an earlier one.
  if (!o.resume) {
    remove_previous_outputs(dir);
    scene::write_file_atomically(dir / "initial_model.csv", initial_model_csv(model.rock));
  }
  sum.threads = world.threads();
  sum.rock_particles = static_cast<int64_t>(model.rock.size());
  sum.wall_particles = world.num_particles() - sum.rock_particles - static_cast<int64_t>(pool_ids.size());
  sum.surface_processes = c.surface.enabled();

  scene::TimeSeriesWriter timeseries(dir / "timeseries.csv", world);
  scene::BreaksWriter breaks(dir / "breaks.csv");
  const bool particle_files = c.output.particles_csv || c.output.vtk;
  std::optional<scene::SnapshotWriter> particles;
  std::filesystem::create_directories(snap_dir);
  if (particle_files) {
    std::filesystem::create_directories(particle_dir);
    particles.emplace(particle_dir, c.output.vtk, c.output.particles_csv);
  }
  const SnapshotFileSet files{c.output.stress, c.output.bond_states,
                              c.analysis.unit(c.box.width) == "m"};
  const int64_t every_out = c.steps_per_output();
  const int64_t every_ckpt = c.steps_per_checkpoint();

  nlohmann::ordered_json run;
  run["frame"] = "sandbox frame: origin at the bottom-left wall particle centre, x right, y up, "
                 "base at y = 0, moving wall starting at x = 0 [m]";
  run["config"] = c.file.string();
  run["material_file"] = c.material_file.string();  // --material replaces the config's
  run["material"] = c.material.name;
  run["dt_s"] = c.shortening.dt;
  run["wall_speed_m_per_s"] = c.shortening.wall_speed;
  run["shortening_per_step_m"] = per_step;
  run["steps_per_km"] = 1000.0 / per_step;
  run["output_every_m"] = c.shortening.output_every;
  run["total_shortening_m"] = total;
  run["box_width_m"] = c.box.width;
  run["box_height_m"] = c.box.height;
  run["initial_wall_x_m"] = 0.0;
  run["thickness_m"] = sum.thickness_m;
  run["thickness_rule"] = biaxial::to_string(c.material.thickness_rule);
  run["density_kg_per_m3"] = c.material.density;
  run["gravity_m_per_s2"] = c.gravity;
  // The surface of the initial layer: the mean over 200 m columns of the highest centre (the
  // wedge method's surface points); the highest centre alone would sit a grain above it.
  {
    std::map<long long, double> column_top;
    double highest = 0.0;
    const double column = c.analysis.column_width.value_or(200.0);  // [m] the wedge analysis's
    for (const auto& p : model.rock) {
      const long long k = static_cast<long long>(std::floor(p.position.x / column));
      auto [it, fresh] = column_top.emplace(k, p.position.y);
      if (!fresh) it->second = std::max(it->second, p.position.y);
      highest = std::max(highest, p.position.y);
    }
    double sum = 0.0;
    for (const auto& [k, y] : column_top) sum += y;
    run["layer_top_m"] = column_top.empty() ? 0.0 : sum / static_cast<double>(column_top.size());
    run["layer_top_rule"] = c.analysis.column_width
                                ? "mean over analysis.column_width columns of the highest particle centre"
                                : "mean over 200 m columns of the highest particle centre";
    run["highest_centre_m"] = highest;
  }
  run["rock_particles"] = sum.rock_particles;
  run["wall_particles"] = sum.wall_particles;
  run["bonds_created"] = sum.bonds_created;
  run["initial_model"] = sum.initial_model;
  run["dt_critical_s"] = sum.dt_critical_s;
  run["stress_sign"] = "compression positive";
  // Keys of the newer options only when they are in use (run.json of the paper's case unchanged).
  if (moving_base) {
    run["moving"] = "base";
    run["backstop_moves"] = false;
    run["base_velocity_m_per_s"] = -c.shortening.wall_speed;
  }
  if (c.shortening.damping || c.shortening.damping_coefficient || c.shortening.dashpot_coefficient) {
    nlohmann::ordered_json d;
    if (c.shortening.damping) d["damping"] = to_string(*c.shortening.damping);
    if (c.shortening.damping_coefficient) d["damping_coefficient"] = *c.shortening.damping_coefficient;
    if (c.shortening.dashpot_coefficient)
      d["dashpot_coefficient_N_s_per_m"] = *c.shortening.dashpot_coefficient;
    run["shortening_damping"] = d;
  }
  if (c.stratigraphy.enabled()) {
    std::vector<int64_t> count(c.stratigraphy.layers.size(), 0);
    for (int k : wo.strata) ++count[k];
    nlohmann::ordered_json layers = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < c.stratigraphy.layers.size(); ++k) {
      const StratigraphyLayer& l = c.stratigraphy.layers[k];
      nlohmann::ordered_json e;
      e["name"] = l.name;
      e["bottom_m"] = l.bottom;
      if (std::isfinite(l.top)) e["top_m"] = l.top;
      e["material_file"] = l.material_file.string();
      e["material"] = l.material.name;
      e["friction"] = l.material.friction;
      e["bonded"] = l.bonded();
      e["particles"] = count[k];
      layers.push_back(e);
    }
    nlohmann::ordered_json interfaces = nlohmann::ordered_json::array();
    for (const LayerInterface& f : c.stratigraphy.interfaces) {
      nlohmann::ordered_json e;
      e["layers"] = {c.stratigraphy.layers[f.lower].name, c.stratigraphy.layers[f.upper].name};
      if (f.friction) e["friction"] = *f.friction;
      e["bonds"] = to_string(f.bonds);
      interfaces.push_back(e);
    }
    run["stratigraphy"] = {{"layers", layers}, {"interfaces", interfaces}};
    const std::vector<std::string> notes = stratigraphy_notes(c.stratigraphy, c.material);
    if (!notes.empty()) run["stratigraphy_notes"] = notes;
    if (!o.quiet)
      for (const std::string& n : notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  }
  if (c.analysis.column_width || c.analysis.length_unit != "auto" ||
      c.analysis.unit(c.box.width) != "km") {
    nlohmann::ordered_json a;
    if (c.analysis.column_width) a["column_width_m"] = *c.analysis.column_width;
    a["length_unit"] = c.analysis.unit(c.box.width);
    run["analysis"] = a;
  }

  if (o.resume) {
    scene::read_checkpoint(dir / "checkpoint.bin", world, fingerprint);
    if (world.step_count() > end_step)
      throw ConfigError((dir / "checkpoint.bin").string(), "--total-shortening", 0,
                        "the checkpoint is at step " + std::to_string(world.step_count()) + " (" +
                            km(static_cast<double>(world.step_count()) * per_step) +
                            " km), past the requested end " + km(total) +
                            " km: a run cannot be resumed backwards");
    try {
      timeseries.resume(world.step_count());
    } catch (const std::runtime_error& e) {
      throw ConfigError((dir / "timeseries.csv").string(), "--resume", 0, e.what());
    }
    breaks.start(world);
    remove_run_snapshots_after(snap_dir, world.step_count());
    if (particles) particles->adopt_existing(world.step_count(), c.shortening.dt);
  } else {
    nlohmann::ordered_json resolved;
    resolved["config"] = c.resolved;
    resolved["units"] = c.units;
    resolved["material_file_used"] = c.material_file.string();  // --material replaces `material`
    std::ostringstream mat;
    biaxial::write_material(c.material, mat);
    resolved["material_toml"] = mat.str();
    scene::write_file_atomically(dir / "resolved_config.json", resolved.dump(2) + "\n");
    timeseries.start();
    breaks.start(world);
    timeseries.write_row(world, 0, 0);
  }
  if (c.surface.enabled()) {
    nlohmann::ordered_json sp;
    if (sed.enabled)
      sp["sedimentation"] = {{"start_m", sed.start}, {"every_m", sed.every}, {"level_m", sed.level},
                             {"level_rise_m", sed.level_rise}, {"colour", sed.colour},
                             {"pool", pool_ids.size()}, {"events", sed_steps.size()}};
    if (ero.enabled)
      sp["erosion"] = {{"start_m", ero.start}, {"every_m", ero.every}, {"level_m", ero.level},
                       {"level_rise_m", ero.level_rise}, {"events", ero_steps.size()}};
    sp["log"] = "surface_events.csv";
    run["surface_processes"] = sp;
  }
  scene::write_file_atomically(dir / "run.json", run.dump(2) + "\n");
  sum.start_step = world.step_count();

  // --- surface processes: the events so far (a resumed run's log up to its checkpoint) -------
  std::vector<SurfaceEvent> events;
  std::size_t pool_next = 0, sed_k = 0, ero_k = 0;
  if (c.surface.enabled()) {
    if (o.resume) events = read_surface_events(dir / "surface_events.csv", world.step_count());
    for (const SurfaceEvent& e : events) {
      if (e.kind == "sedimentation") pool_next += static_cast<std::size_t>(e.particles);
      if (e.kind == "erosion") sum.particles_eroded += e.particles;
      if (e.kind == "sedimentation") sum.particles_deposited += e.particles;
    }
    while (sed_k < sed_steps.size() && sed_steps[sed_k] <= world.step_count()) ++sed_k;
    while (ero_k < ero_steps.size() && ero_steps[ero_k] <= world.step_count()) ++ero_k;
    scene::write_file_atomically(dir / "surface_events.csv", surface_events_csv(events));
  }
  const int n_pile = static_cast<int>(model.rock.size());
  auto pile_active = [&] {
    int64_t n = 0;
    for (int i = 0; i < n_pile; ++i) n += world.active(i) ? 1 : 0;
    return n;
  };
  // Erosion, then sedimentation, after the step of an event.
  auto surface_events_at = [&](int64_t s) {
    bool any = false;
    const double rs = c.walls.side_row_radius();
    const bool base_moves = c.shortening.driver == ShorteningDriver::kBase;
    const double moved = static_cast<double>(s) * per_step;
    if (ero_k < ero_steps.size() && ero_steps[ero_k] == s) {
      const int64_t before = pile_active();
      SurfaceEvent e = erode_grains(world, ero.x_min, ero.x_max,
                                    ero.level_at(static_cast<int>(ero_k)), s, kRockGroup);
      e.shortening = moved;
      sum.eroded_from_pile += before - pile_active();
      sum.particles_eroded += e.particles;
      events.push_back(e);
      ++ero_k;
      any = true;
    }
    if (sed_k < sed_steps.size() && sed_steps[sed_k] == s) {
      const double backstop_x = base_moves ? 0.0 : moved;
      const double far_x = base_moves ? c.box.width - moved : c.box.width;
      SurfaceEvent e = deposit_grains(world, pool_ids, pool_next,
                                      std::max(sed.x_min, backstop_x + rs),
                                      std::min(sed.x_max, far_x - rs),
                                      sed.level_at(static_cast<int>(sed_k)), sed.max_failed_tries,
                                      c.generation.seed, s, kRockGroup);
      e.shortening = moved;
      sum.particles_deposited += e.particles;
      if (!e.note.empty() && !o.quiet)
        std::fprintf(stderr, "sedimentation at %s: %s\n", length_text(moved, unit).c_str(),
                     e.note.c_str());
      events.push_back(e);
      ++sed_k;
      any = true;
    }
    if (any) scene::write_file_atomically(dir / "surface_events.csv", surface_events_csv(events));
  };

  // --- shortening ------------------------------------------------------------------------------
  double output_time = 0.0;
  auto write_outputs = [&](bool snapshot, bool checkpoint) {
    const Clock::time_point t = Clock::now();
    if (snapshot) {
      SnapshotFileSet f = files;
      f.stress = files.stress && world.step_count() > 0;  // no forces before the first step
      write_run_snapshot(snap_dir, world, kRockGroup, f);
      if (particles) particles->write(world);
      ++sum.snapshots_written;
    }
    if (checkpoint) scene::write_checkpoint(dir / "checkpoint.bin", world, fingerprint);
    output_time += seconds_since(t);
  };
  // Step 0 is checkpointed too, so that a run stopped in its first interval resumes.
  if (!o.resume) write_outputs(true, true);

  scene::ProgressReporter progress(o.quiet ? nullptr : stderr, sum.start_step, end_step,
                                   o.progress_interval_s);
  progress.set_detail([&](int64_t step) {
    if (unit == "m")
      return "shortening " + length_text(static_cast<double>(step) * per_step, unit) + " of " +
             length_text(total, unit);
    return "shortening " + km(static_cast<double>(step) * per_step) + " of " + km(total) + " km";
  });
  double particle_steps = 0.0;
  const Clock::time_point t_loop = Clock::now();
  // An interrupt (ShorteningRunOptions::interrupt) or a cancelled step (solver/cancellation.h:
  // the step was not taken, the state is whole) stops the run at a whole step, resumable.
  // timeseries.csv and breaks.csv are flushed row by row: the checkpoint is all that is missing.
  auto stop_interrupted = [&](const std::string& message) {
    sum.termination = ShorteningSummary::Termination::kInterrupted;
    sum.message = message;
    write_outputs(false, true);
  };
  while (world.step_count() < end_step) {
    if (o.interrupt && world.step_count() % o.interrupt_every == 0 && o.interrupt()) {
      stop_interrupted("interrupted at step " + std::to_string(world.step_count()) +
                       " (checkpoint.bin holds it: resume continues the run)");
      break;
    }
    if (!world.step()) {
      if (world.status().state == WorldState::kCancelled) {
        stop_interrupted(world.status().message + " (checkpoint.bin holds that step: resume continues the run)");
        break;
      }
      sum.termination = ShorteningSummary::Termination::kUnstable;
      sum.message = world.status().message + " (state in particles/unstable_<step>.csv)";
      std::filesystem::create_directories(particle_dir);
      scene::SnapshotWriter(particle_dir, false).write_failed_state(world);
      break;
    }
    particle_steps += world.num_active();
    breaks.append_new(world);
    const int64_t s = world.step_count();
    if (c.surface.enabled()) surface_events_at(s);
    const bool last = s >= end_step;
    if (last || s % c.shortening.timeseries_every == 0) {
      const Clock::time_point t = Clock::now();
      timeseries.write_row(world, breaks.tension(), breaks.shear());
      output_time += seconds_since(t);
    }
    if (s == 1 && files.stress && !last) {
      const Clock::time_point t = Clock::now();
      write_run_stress(snap_dir, world, kRockGroup);
      output_time += seconds_since(t);
    }
    const bool snap = last || s % every_out == 0;
    const bool ckpt = last || s % every_ckpt == 0;
    if (snap || ckpt) write_outputs(snap, ckpt);
    progress.update(s, particle_steps);
    if (o.progress && (s % o.progress_every == 0 || last)) o.progress(s, end_step);
  }
  progress.finish();
  const double loop = seconds_since(t_loop);

  sum.steps = world.step_count();
  sum.shortening_m = static_cast<double>(sum.steps) * per_step;
  int64_t active = 0;
  for (int i = 0; i < sum.rock_particles; ++i) active += world.active(i) ? 1 : 0;
  sum.rock_active = active;
  sum.surface_events = static_cast<int64_t>(events.size());
  sum.bonds_intact = world.bonds_intact();
  sum.bonds_broken_tension = breaks.tension();
  sum.bonds_broken_shear = breaks.shear();
  sum.bonds_broken_compression = breaks.compression();
  sum.output_time_s = output_time;
  sum.stepping_time_s = std::max(0.0, loop - output_time);
  sum.particle_steps_per_second = sum.stepping_time_s > 0 ? particle_steps / sum.stepping_time_s : 0;
  sum.max_overlap_m = world.contact_stats().max_overlap;
  if (sum.ok())
    sum.message = "reached " + length_text(sum.shortening_m, unit) + " of shortening at step " +
                  std::to_string(sum.steps);
  sum.wall_time_s = seconds_since(t_start);
  scene::write_file_atomically(dir / "summary.json", sum.ToJson().dump(2) + "\n");
  return sum;
}

}  // namespace demcal::shortening
