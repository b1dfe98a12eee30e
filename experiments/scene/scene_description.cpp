#include "experiments/scene/scene_description.h"

namespace demcal::scene {

bool SceneDescription::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (setup.particles.empty()) return fail("the scene has no particles");
  if (setup.materials.empty()) return fail("the scene has no material");
  if ((time_step.dt > 0.0) == (time_step.dt_safety > 0.0))
    return fail("exactly one of time_step.dt and time_step.dt_safety must be > 0");
  if (!(time_step.max_dt_ratio > 0.0)) return fail("time_step.max_dt_ratio must be > 0");
  if (!stop.any()) return fail("no stop condition (steps, end_time or a stop group)");
  if (!stop.group.empty() && !(stop.displacement > 0.0))
    return fail("stop.displacement must be > 0 [m]");
  if (output.every < 1) return fail("output.every must be >= 1");
  if (output.snapshot_every < 0 || output.checkpoint_every < 0)
    return fail("output.snapshot_every and output.checkpoint_every must be >= 0");
  if (output.dir.empty()) return fail("output.dir is empty");
  return setup.options.IsValid(error);
}

}  // namespace demcal::scene
