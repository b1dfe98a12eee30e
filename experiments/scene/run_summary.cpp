#include "experiments/scene/run_summary.h"

#include <cmath>
#include <cstdio>


namespace demcal::scene {

const char* to_string(RunTermination t) {
  switch (t) {
    case RunTermination::kCompleted: return "completed";
    case RunTermination::kUnstable: return "unstable";
    case RunTermination::kParticleLost: return "particle_lost";
    case RunTermination::kInterrupted: return "interrupted";
  }
  return "?";
}

std::string RunSummary::BriefReport() const {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof(buf), "termination: %s (%s)\n", to_string(termination),
                ok() ? ("stop condition " + stop_reason).c_str() : message.c_str());
  s += buf;
  std::snprintf(buf, sizeof(buf),
                "steps: %lld (%lld run here, from step %lld), simulated time %.6g s\n",
                static_cast<long long>(steps), static_cast<long long>(steps_run),
                static_cast<long long>(start_step), simulated_time_s);
  s += buf;
  std::snprintf(buf, sizeof(buf),
                "speed: %.3g particle-steps/s on %d thread%s (stepping %.3g s, output %.3g s, "
                "set-up %.3g s, wall %.3g s)\n",
                particle_steps_per_second, threads, threads == 1 ? "" : "s", stepping_time_s,
                output_time_s, setup_time_s, wall_time_s);
  s += buf;
  std::snprintf(buf, sizeof(buf), "dt: %.6g s, critical estimate %.6g s (dt/dt_critical = %.3g)\n",
                dt_s, dt_critical_s, dt_critical_s > 0 ? dt_s / dt_critical_s : 0.0);
  s += buf;
  std::snprintf(buf, sizeof(buf),
                "state: %d particles (%d active), %lld contacts, %lld wall contacts, max overlap "
                "%.6g m, kinetic energy %.6g J\n",
                particles, active_particles, static_cast<long long>(contacts),
                static_cast<long long>(wall_contacts), max_overlap_m, kinetic_energy_J);
  s += buf;
  if (bonds_created > 0) {
    std::snprintf(buf, sizeof(buf),
                  "bonds: %lld created, %lld intact, %lld broken (%lld tension, %lld shear)\n",
                  static_cast<long long>(bonds_created), static_cast<long long>(bonds_intact),
                  static_cast<long long>(bonds_broken), static_cast<long long>(bonds_broken_tension),
                  static_cast<long long>(bonds_broken_shear));
    s += buf;
    if (bonds_broken_compression > 0)
      s += "       " + std::to_string(bonds_broken_compression) + " of them crushed (compression)\n";
  }
  s += "output: " + output_dir.string() + "\n";
  return s;
}

nlohmann::ordered_json RunSummary::ToJson() const {
  // JSON has no NaN or infinity: such values (a failed state) are written as null.
  auto number = [](double v) -> nlohmann::ordered_json {
    if (std::isfinite(v)) return v;
    return nullptr;
  };
  nlohmann::ordered_json j;
  j["termination"] = to_string(termination);
  j["message"] = message;
  j["stop_reason"] = stop_reason;
  if (!ok() && termination != RunTermination::kInterrupted) {
    j["failed_step"] = failed_step;
    j["failed_particle"] = failed_particle;
    j["failed_position_m"] = {number(failed_position.x), number(failed_position.y)};
  }
  j["demcal_version"] = version;
  j["scene"] = scene_file.string();
  j["output_dir"] = output_dir.string();
  j["start_step"] = start_step;
  j["steps"] = steps;
  j["steps_run"] = steps_run;
  j["simulated_time_s"] = number(simulated_time_s);
  j["wall_time_s"] = wall_time_s;
  j["setup_time_s"] = setup_time_s;
  j["stepping_time_s"] = stepping_time_s;
  j["output_time_s"] = output_time_s;
  j["particle_steps_per_second"] = number(particle_steps_per_second);
  j["threads"] = threads;
  j["dt_s"] = dt_s;
  j["dt_critical_s"] = number(dt_critical_s);
  j["dt_over_dt_critical"] = number(dt_critical_s > 0 ? dt_s / dt_critical_s : 0.0);
  j["particles"] = particles;
  j["active_particles"] = active_particles;
  j["contacts"] = contacts;
  j["wall_contacts"] = wall_contacts;
  j["max_overlap_m"] = number(max_overlap_m);
  j["kinetic_energy_J"] = number(kinetic_energy_J);
  j["bonds_created"] = bonds_created;
  j["bonds_intact"] = bonds_intact;
  j["bonds_broken"] = bonds_broken;
  j["bonds_broken_tension"] = bonds_broken_tension;
  j["bonds_broken_shear"] = bonds_broken_shear;
  if (bonds_broken_compression > 0) j["bonds_broken_compression"] = bonds_broken_compression;
  j["neighbour_rebuilds"] = neighbour_rebuilds;
  j["listed_pairs"] = listed_pairs;
  j["listed_wall_pairs"] = listed_wall_pairs;
  j["step_time_by_pass_s"] = {{"rebuild", rebuild_time_s},
                              {"pair_forces", pair_forces_time_s},
                              {"integrate", integrate_time_s},
                              {"other", other_step_time_s}};
  j["groups"] = groups;
  return j;
}

}  // namespace demcal::scene
