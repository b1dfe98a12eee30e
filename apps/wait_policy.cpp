#include "wait_policy.h"

#include <unistd.h>

#include <cstdlib>

namespace demcal::cli {

void prefer_passive_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr ||
      std::getenv("DEMCAL_KEEP_WAIT_POLICY") != nullptr)
    return;
  // Set before the exec; also what stops a second one (the new image sees the variable).
  if (setenv("OMP_WAIT_POLICY", "PASSIVE", 0) != 0) return;
  execv("/proc/self/exe", argv);
  // Only reached when the exec failed (no /proc): run on with the policy libgomp already has.
}

}  // namespace demcal::cli
