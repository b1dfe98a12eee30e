#include "calibration/batch_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>

namespace demcal::calibration {

LocalRunner::LocalRunner(int cores)
    : cores_(cores > 0 ? cores : std::max(1, static_cast<int>(std::thread::hardware_concurrency()))) {}

void LocalRunner::run(const std::vector<std::vector<double>>& points, const Simulate& simulate,
                      const Done& done) {
  run(points, simulate, done, {}, 0.0);
}

void LocalRunner::run(const std::vector<std::vector<double>>& points, const Simulate& simulate,
                      const Done& done, const std::function<void()>& idle, double idle_seconds) {
  const int b = static_cast<int>(points.size());
  if (b == 0) return;
  const int workers = std::min(b, cores_);
  const int jobs = std::max(1, cores_ / b);
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<std::pair<int, EvaluationRecord>> finished;
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      for (int k; (k = next.fetch_add(1)) < b;) {
        EvaluationRecord r = simulate(points[k], jobs);
        std::lock_guard<std::mutex> lock(mutex);
        finished.emplace_back(k, std::move(r));
        ready.notify_one();
      }
    });
  }
  // The calling thread hands each result to `done` as it arrives.
  for (int received = 0; received < b;) {
    std::unique_lock<std::mutex> lock(mutex);
    if (finished.empty()) {
      if (idle) {
        ready.wait_for(lock, std::chrono::duration<double>(idle_seconds));
        if (finished.empty()) {
          lock.unlock();
          idle();
          continue;
        }
      } else {
        ready.wait(lock, [&] { return !finished.empty(); });
      }
    }
    std::pair<int, EvaluationRecord> item = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    done(item.first, std::move(item.second));
    ++received;
  }
  for (std::thread& t : threads) t.join();
  if (idle) idle();
}

}  // namespace demcal::calibration
