#include "experiments/scene/run_options.h"

namespace demcal::scene {

bool RunOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (threads < -1) return fail("threads must be >= 0 (or -1 for the scene's value)");
  if (steps < -1) return fail("steps must be >= 0 (or -1 for the scene's value)");
  if (!(progress_interval_s > 0.0)) return fail("progress_interval_s must be > 0");
  if (interrupt_every <= 0) return fail("interrupt_every must be > 0");
  return true;
}

}  // namespace demcal::scene
