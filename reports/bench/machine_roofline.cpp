// The machine's side of the roofline (reports/bench/roofline.sh): memory bandwidth and
// double-precision arithmetic rates on this machine, at 1 and at all threads.
//
//   g++ -O3 -march=native -fopenmp machine_roofline.cpp -o machine_roofline
//   ./machine_roofline [MIB_PER_ARRAY]        (default 256; prints CSV on stdout)
//
// Bandwidth: STREAM's four kernels (copy a = b, scale a = s b, add a = b + c, triad
// a = b + s c) over arrays far larger than the caches (main memory), and the triad on arrays
// that fit the 1 MiB L2 and the L3 of one core; bytes counted as STREAM does (reads + writes,
// no write-allocate traffic), best of 10 repetitions.
// Arithmetic: independent chains of packed (AVX2) fused multiply-adds (the peak), of scalar
// multiply and add without fusion (what demcal's -ffp-contract=off scalar code can issue), and
// the throughput of scalar and packed square roots and divisions, which the pair kernel
// needs per contact. Each figure is the best of 5.
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Best seconds of `reps` runs of f() (all threads of the team run it together).
template <class F>
double best_of(int reps, F f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    f();
    best = std::min(best, now() - t0);
  }
  return best;
}

struct Stream {
  std::vector<double> a, b, c;
  explicit Stream(std::size_t n) : a(n), b(n), c(n) {
    // First touch in parallel, so that pages sit near the threads that use them.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = 1.0;
      b[i] = 2.0;
      c[i] = 0.5;
    }
  }
};

// Bandwidth [byte/s] of one STREAM kernel over arrays of n doubles, `inner` sweeps per timing.
double stream_kernel(Stream& s, int kernel, int threads, int inner) {
  const std::size_t n = s.a.size();
  double* a = s.a.data();
  const double* b = s.b.data();
  const double* c = s.c.data();
  const double q = 3.0;
  const double t = best_of(10, [&] {
#pragma omp parallel num_threads(threads)
    for (int k = 0; k < inner; ++k) {
      switch (kernel) {
        case 0:
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) a[i] = b[i];
          break;
        case 1:
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) a[i] = q * b[i];
          break;
        case 2:
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + c[i];
          break;
        default:
#pragma omp for schedule(static)
          for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + q * c[i];
          break;
      }
    }
  });
  const double words = kernel < 2 ? 2.0 : 3.0;
  if (a[n / 2] < -1.0) std::printf("#\n");  // keep the stores observable
  return words * 8.0 * static_cast<double>(n) * inner / t;
}

// Flop rate of independent chains of packed FMAs (4 doubles, 2 flops each).
double packed_fma(int threads) {
  constexpr long kIter = 50'000'000;
  double sink = 0.0;
  const double t = best_of(5, [&] {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      __m256d x[10];
      for (int k = 0; k < 10; ++k) x[k] = _mm256_set1_pd(1.0 + 1e-9 * (k + omp_get_thread_num()));
      const __m256d m = _mm256_set1_pd(0.999999999), p = _mm256_set1_pd(1e-9);
      for (long i = 0; i < kIter; ++i)
        for (int k = 0; k < 10; ++k) x[k] = _mm256_fmadd_pd(x[k], m, p);
      __m256d s = x[0];
      for (int k = 1; k < 10; ++k) s = _mm256_add_pd(s, x[k]);
      double out[4];
      _mm256_storeu_pd(out, s);
      sink += out[0] + out[1] + out[2] + out[3];
    }
  });
  if (sink == 42.0) std::printf("#\n");
  return 2.0 * 4.0 * 10.0 * kIter * threads / t;
}

// Flop rate of scalar multiplies and adds, unfused (one mul and one add per link).
double scalar_mul_add(int threads) {
  constexpr long kIter = 50'000'000;
  double sink = 0.0;
  const double t = best_of(5, [&] {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      double x[8];
      for (int k = 0; k < 8; ++k) x[k] = 1.0 + 1e-9 * (k + omp_get_thread_num());
      volatile double mv = 0.999999999, pv = 1e-9;
      const double m = mv, p = pv;
      for (long i = 0; i < kIter; ++i)
        for (int k = 0; k < 8; ++k) {
          const double y = x[k] * m;
          __asm__("" : "+x"(x[k]));  // no fusion, no vectorisation across k
          x[k] = y + p;
        }
      for (int k = 0; k < 8; ++k) sink += x[k];
    }
  });
  if (sink == 42.0) std::printf("#\n");
  return 2.0 * 8.0 * kIter * threads / t;
}

// Square roots (or divisions) per second, scalar or packed (4 per instruction), independent.
double sqrt_div_rate(int threads, bool packed, bool division) {
  constexpr long kIter = 10'000'000;
  double sink = 0.0;
  const double t = best_of(5, [&] {
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
      if (packed) {
        __m256d x[8];
        for (int k = 0; k < 8; ++k) x[k] = _mm256_set1_pd(2.0 + k);
        const __m256d one = _mm256_set1_pd(1.0), c = _mm256_set1_pd(1.0000001);
        for (long i = 0; i < kIter; ++i)
          for (int k = 0; k < 8; ++k)
            x[k] = division ? _mm256_div_pd(c, x[k]) : _mm256_add_pd(_mm256_sqrt_pd(x[k]), one);
        double out[4];
        _mm256_storeu_pd(out, x[0]);
        sink += out[0];
      } else {
        double x[8];
        for (int k = 0; k < 8; ++k) x[k] = 2.0 + k;
        for (long i = 0; i < kIter; ++i)
          for (int k = 0; k < 8; ++k) {
            x[k] = division ? 1.0000001 / x[k] : std::sqrt(x[k]) + 1.0;
            __asm__("" : "+x"(x[k]));
          }
        sink += x[0];
      }
    }
  });
  if (sink == 42.0) std::printf("#\n");
  return (packed ? 4.0 : 1.0) * 8.0 * kIter * threads / t;
}

}  // namespace

int main(int argc, char** argv) {
  const double mib = argc > 1 ? std::atof(argv[1]) : 256.0;
  const int max_threads = omp_get_max_threads();
  std::printf("measure,threads,value,unit\n");
  const char* names[] = {"stream_copy", "stream_scale", "stream_add", "stream_triad"};
  for (int threads : {1, max_threads}) {
    {
      Stream big(static_cast<std::size_t>(mib * 1024 * 1024 / 8));
      for (int k = 0; k < 4; ++k)
        std::printf("%s_memory,%d,%.4g,byte/s\n", names[k], threads, stream_kernel(big, k, threads, 1));
    }
    {
      Stream l2(static_cast<std::size_t>(512 * 1024 / 8 / 3) * threads);  // 0.5 MiB per core
      std::printf("stream_triad_l2,%d,%.4g,byte/s\n", threads, stream_kernel(l2, 3, threads, 200));
      Stream l3(static_cast<std::size_t>(6 * 1024 * 1024 / 8 / 3) * threads);  // 6 MiB per core
      std::printf("stream_triad_l3,%d,%.4g,byte/s\n", threads, stream_kernel(l3, 3, threads, 20));
    }
    std::printf("packed_fma,%d,%.4g,flop/s\n", threads, packed_fma(threads));
    std::printf("scalar_mul_add,%d,%.4g,flop/s\n", threads, scalar_mul_add(threads));
    std::printf("scalar_sqrt,%d,%.4g,1/s\n", threads, sqrt_div_rate(threads, false, false));
    std::printf("packed_sqrt,%d,%.4g,1/s\n", threads, sqrt_div_rate(threads, true, false));
    std::printf("scalar_div,%d,%.4g,1/s\n", threads, sqrt_div_rate(threads, false, true));
    std::printf("packed_div,%d,%.4g,1/s\n", threads, sqrt_div_rate(threads, true, true));
    if (max_threads == 1) break;
  }
  return 0;
}
