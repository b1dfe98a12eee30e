#pragma once
// Load balance of a parallel pass over particles: one contiguous particle range per thread,
// with boundaries moved by the measured time of each thread.
//
// A static cost model (work per particle and per pair) gets the balance roughly right, but the
// true cost of a row depends on how many of its pairs touch, how many are bonded, the cache,
// and so on. So each pass keeps its boundaries as fractions of the model's cumulative cost and
// moves them, every few steps, to where the measured times say the work is equal (halfway, to
// damp the noise of the clock). Which thread computes a particle never changes its result
// (World's passes are written so), so the boundaries may depend on timing: the results stay
// bitwise identical at any thread count and from run to run.
//
// Contiguous ranges keep each thread on the same particles from step to step, so their data
// stay in that core's cache; a dynamic schedule moves them between cores.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace demcal {

class PassBalancer {
 public:
  /// Steps whose times are summed before the boundaries move.
  static constexpr int kStepsPerUpdate = 4;

  void set_threads(int threads) {
    threads_ = std::max(1, threads);
    frac_.resize(threads_ + 1);
    for (int t = 0; t <= threads_; ++t) frac_[t] = static_cast<double>(t) / threads_;
    time_.assign(static_cast<std::size_t>(threads_) * kPad, 0.0);
    steps_ = 0;
  }

  /// The cumulative cost of particles [0, i), for i = 0..n (size n + 1, non-decreasing).
  void set_costs(std::vector<int64_t> prefix) {
    prefix_ = std::move(prefix);
    place();
  }
  /// The same from the cost of each particle, cost(i) >= 0 for i = 0..n-1. With one thread the
  /// costs are not needed (its range is all particles) and cost is never called. The prefix
  /// keeps its memory from one call to the next.
  template <class Cost>
  void set_costs(int n, Cost cost) {
    if (threads_ < 2) {
      prefix_.clear();
      bounds_.assign({0, n});
      return;
    }
    prefix_.resize(static_cast<std::size_t>(n) + 1);
    prefix_[0] = 0;
    for (int i = 0; i < n; ++i) prefix_[i + 1] = prefix_[i] + cost(i);
    place();
  }

  int parts() const { return threads_; }
  const int* bounds() const { return bounds_.data(); }
  /// True when set_costs() was given n particles.
  bool covers(int n) const {
    return static_cast<int>(bounds_.size()) == threads_ + 1 && bounds_.back() == n;
  }

  /// Seconds that thread t spent on its range in this step (each thread writes its own slot).
  void record(int t, double seconds) { time_[static_cast<std::size_t>(t) * kPad] += seconds; }

  /// After each step: every kStepsPerUpdate steps, move the boundaries.
  void end_step() {
    if (threads_ < 2 || ++steps_ < kStepsPerUpdate) return;
    steps_ = 0;
    double total = 0.0;
    for (int t = 0; t < threads_; ++t) total += time_[t * kPad];
    if (total > 0.0) {
      // Measured time as a piecewise linear function of the cost fraction; the new boundary
      // k is where it reaches k / threads of the total.
      std::vector<double> target(threads_ + 1);
      target[0] = 0.0;
      target[threads_] = 1.0;
      int t = 0;
      double before = 0.0;  // time of ranges 0..t-1
      for (int k = 1; k < threads_; ++k) {
        const double goal = total * k / threads_;
        while (t < threads_ - 1 && before + time_[t * kPad] < goal) before += time_[t++ * kPad];
        const double width = frac_[t + 1] - frac_[t];
        const double tt = time_[t * kPad];
        const double inside = tt > 0.0 ? std::clamp((goal - before) / tt, 0.0, 1.0) : 0.5;
        target[k] = frac_[t] + inside * width;
      }
      for (int k = 1; k < threads_; ++k) frac_[k] += 0.5 * (target[k] - frac_[k]);
      for (int k = 1; k < threads_; ++k) frac_[k] = std::max(frac_[k], frac_[k - 1]);
      place();
    }
    for (int t = 0; t < threads_; ++t) time_[t * kPad] = 0.0;
  }

 private:
  static constexpr std::size_t kPad = 8;  // one 64-byte line per thread's slot

  void place() {
    const int n = prefix_.empty() ? 0 : static_cast<int>(prefix_.size()) - 1;
    bounds_.assign(threads_ + 1, n);
    bounds_[0] = 0;
    if (n == 0) return;
    const double total = static_cast<double>(prefix_[n]);
    for (int k = 1; k < threads_; ++k) {
      const auto goal = static_cast<int64_t>(frac_[k] * total);
      const int i = static_cast<int>(
          std::lower_bound(prefix_.begin(), prefix_.end(), goal) - prefix_.begin());
      bounds_[k] = std::clamp(i, bounds_[k - 1], n);
    }
  }

  int threads_ = 1;
  int steps_ = 0;
  std::vector<double> frac_{0.0, 1.0};
  std::vector<double> time_;
  std::vector<int64_t> prefix_;
  std::vector<int> bounds_;
};

}  // namespace demcal
