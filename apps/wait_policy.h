// OpenMP threads that sleep instead of spinning while they wait, unless the user chose.
//
// libgomp's default lets an idle thread spin for a while at every barrier. On a quiet machine
// that saves a wake-up, but with another busy program beside demcal the spinning thread takes
// the core its partner needs: the compress benchmark at 2 threads kept 24-30 % of its quiet
// speed with one busy-loop process beside it, and 50 % with OMP_WAIT_POLICY=PASSIVE
// (reports/bench/under_load.sh). On a quiet machine passive waiting cost nothing measurable on
// that benchmark (about 1 ms a step) and about 9 % on 500 m of the paper's shortening (about
// 0.5 ms a step; docs/shortening.md), where a dedicated machine may set ACTIVE. libgomp reads the
// variable once, when the program is loaded and before main() runs, so setting it later has
// no effect: the program sets it and executes itself again (same arguments, same process id).
#pragma once

namespace demcal::cli {

/// When neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set (and DEMCAL_KEEP_WAIT_POLICY is
/// not set), sets OMP_WAIT_POLICY=PASSIVE and re-executes /proc/self/exe with argv. Returns
/// only when nothing was done or the re-execution failed (the program then goes on with
/// OpenMP's default, which is correct, only slower under load). Call first in main().
void prefer_passive_wait(char** argv);

}  // namespace demcal::cli
