// Sums over particles whose result does not depend on the number of threads: the range is cut
// into fixed blocks of kBlock items (independent of the thread count), each block is summed in
// order, then the block sums are added in order. Max/min reductions are exact and need no care.
#pragma once

#include <cstddef>
#include <vector>

namespace demcal {

constexpr std::size_t kDeterministicBlock = 2048;

/// Sum of f(i) for i in [0, n). F: std::size_t -> double. Uses OpenMP when available, with
/// `threads` threads (the caller's thread count, e.g. World's; the result does not depend on it).
template <class F>
double deterministic_sum(std::size_t n, F&& f, int threads) {
  const std::size_t blocks = (n + kDeterministicBlock - 1) / kDeterministicBlock;
  std::vector<double> partial(blocks, 0.0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
    const std::size_t lo = static_cast<std::size_t>(b) * kDeterministicBlock;
    const std::size_t hi = lo + kDeterministicBlock < n ? lo + kDeterministicBlock : n;
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) s += f(i);
    partial[b] = s;
  }
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

}  // namespace demcal
