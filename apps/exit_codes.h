// Exit codes of the demcal command line (docs/scene-format.md, "Exit codes"). Only main() and
// the subcommand functions choose them; library code reports through exceptions and summaries.
#pragma once

namespace demcal::cli {

constexpr int kExitOk = 0;            ///< completed
constexpr int kExitError = 1;         ///< unexpected failure (e.g. an output cannot be written)
constexpr int kExitInvalidInput = 2;  ///< invalid scene, particle file, checkpoint or arguments
constexpr int kExitRunFailed = 3;     ///< the run went unstable or lost a particle

}  // namespace demcal::cli
