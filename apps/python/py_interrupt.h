// Ctrl-C for the module's long calls.
//
// For those that run on worker threads (a suite, laboratory tests, an
// objective, a campaign): run_interruptible(work) runs `work` on a thread of its own, with the
// GIL released, while the calling thread (Python's main thread, where signals are handled)
// asks Python for pending signals every 50 ms. On Ctrl-C it requests the cancellation of
// every simulation in progress (solver/cancellation.h: each World::step() then fails at
// once), waits for `work` to return, clears the request and raises KeyboardInterrupt. Results
// made during the cancellation are dropped by the caller; SuiteObjective never logs them.
// The request is process-wide: a demcal call running in another Python thread is cancelled
// too, raises KeyboardInterrupt as well, and the request is cleared only when the last of
// the calls under it has ended (so none of them can log or write a half-cancelled result).
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "solver/cancellation.h"

namespace demcal::python {

/// For runs on the calling thread that stop themselves at a whole step when asked (Scene.run,
/// demcal.shortening): true when Ctrl-C is pending, or an error is already kept in `raised`
/// (e.g. from a progress callback); the pending KeyboardInterrupt is fetched into `raised`.
/// Called without the GIL.
inline bool python_interrupt_pending(std::optional<pybind11::error_already_set>& raised) {
  if (raised) return true;
  pybind11::gil_scoped_acquire acquire;
  if (PyErr_CheckSignals() == 0) return false;
  raised.emplace();
  return true;
}

namespace detail {
/// The run_interruptible calls in progress, over every thread.
inline std::atomic<int> interruptible_calls{0};
}  // namespace detail

template <typename Work>
auto run_interruptible(Work&& work) -> decltype(work()) {
  namespace py = pybind11;
  using Result = decltype(work());
  ++detail::interruptible_calls;
  std::optional<Result> result;
  std::exception_ptr failure;
  std::optional<py::error_already_set> raised;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work());
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m);
      done = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        if (!raised && PyErr_CheckSignals() != 0) {
          raised.emplace();  // fetches the pending KeyboardInterrupt
          request_cancellation();
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  const bool cancelled = cancellation_requested();
  if (--detail::interruptible_calls == 0) clear_cancellation();
  if (raised) throw std::move(*raised);
  if (cancelled) {  // another call's Ctrl-C (or a callback's error) cancelled this one's work
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

}  // namespace demcal::python
