#include "experiments/scene/scene_world.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "experiments/scene/config_error.h"

namespace demcal::scene {

namespace {

std::string seconds(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v << " s";
  return s.str();
}

}  // namespace

PreparedWorld build_world(const SceneDescription& scene, int threads) {
  const std::string file = scene.scene_file.string();
  std::string err;
  if (!scene.IsValid(&err)) throw ConfigError(file, "", 0, err);
  WorldSetup setup = scene.setup;
  if (threads >= 0) setup.options.threads = threads;
  std::optional<World> world;
  try {
    world.emplace(std::move(setup));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(file, "", 0, std::string("the scene is not a valid world: ") + e.what());
  }
  int64_t made = 0;
  if (scene.bonds) {
    try {
      made = world->create_bonds(*scene.bonds);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(file, scene.bonds_location.key, scene.bonds_location.line, e.what());
    }
    if (made == 0)
      throw ConfigError(file, scene.bonds_location.key, scene.bonds_location.line,
                        "the bond rule matches no pair of particles: no two particles of the "
                        "listed groups (inside the region, if given) are within gap_tolerance "
                        "of touching");
  }
  const double critical = world->critical_time_step();
  const TimeStepControl& ts = scene.time_step;
  double dt = ts.dt;
  if (ts.dt_safety > 0.0) {
    if (!std::isfinite(critical))
      throw ConfigError(file, ts.location.key, ts.location.line,
                        "there is no free particle to estimate the critical time step from; "
                        "give dt [s] instead of dt_safety");
    dt = ts.dt_safety * critical;
  }
  if (std::isfinite(critical) && dt > ts.max_dt_ratio * critical) {
    std::ostringstream m;
    m.precision(6);
    m << "dt = " << seconds(dt) << " is above max_dt_ratio x the critical time step estimate ("
      << ts.max_dt_ratio << " x " << seconds(critical) << " = " << seconds(ts.max_dt_ratio * critical)
      << "; dt/dt_critical = " << dt / critical
      << "); reduce the time step or raise simulation.max_dt_ratio";
    throw ConfigError(file, ts.location.key, ts.location.line, m.str());
  }
  world->set_time_step(dt);
  return PreparedWorld{std::move(*world), made, dt, critical};
}

}  // namespace demcal::scene
