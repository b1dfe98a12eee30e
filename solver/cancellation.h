// A process-wide request to cancel the simulations in progress: once requested, every
// World::step() fails at once with WorldState::kCancelled (nothing of that step is computed),
// so any test or run, on any thread, ends within one step, as a failed run would. The World's
// state stays whole: the scene runner and the shortening stop as interrupted, with a
// checkpoint at that step, and a World stepped again after the request is cleared goes on.
//
// The Python module requests it when Ctrl-C arrives during a laboratory test, a suite, an
// objective or a campaign (apps/python/py_interrupt.h), and clears it when the call has
// ended; the command line never does. Results made while it was requested are not results:
// SuiteObjective does not log them (calibration/objective.cpp). The check is one relaxed
// atomic load per step, before any arithmetic, so it changes no result.
#pragma once

#include <atomic>

namespace demcal {

namespace detail {
inline std::atomic<bool> cancellation_flag{false};
}  // namespace detail

inline void request_cancellation() { detail::cancellation_flag.store(true, std::memory_order_relaxed); }
inline void clear_cancellation() { detail::cancellation_flag.store(false, std::memory_order_relaxed); }
inline bool cancellation_requested() { return detail::cancellation_flag.load(std::memory_order_relaxed); }

}  // namespace demcal
