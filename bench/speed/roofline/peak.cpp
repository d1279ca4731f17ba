// This machine's roofs for the pair loop, measured the way the program
// computes: IEEE doubles in 4-wide AVX2 vectors, multiplies and adds kept
// apart (-ffp-contract=off, as revsph is built), on every thread.
//   peak:      16 independent chains of x = x * m + c per thread: the
//              floating-point operations per second the core can issue;
//   bandwidth: a[i] = b[i] + s c[i] over arrays far larger than the
//              caches: the bytes per second memory delivers (24 bytes
//              an element: two reads and a write, write-allocate not counted).
// Prints one JSON line: GFLOP/s and GB/s, the best of five trials each.
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Floating-point operations per second over all threads.
double peak_flops(long iterations) {
  double checksum = 0;
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel reduction(+ : checksum)
  {
    constexpr int chains = 16;
    __m256d x[chains];
    for (int k = 0; k < chains; ++k) x[k] = _mm256_set1_pd(1.0 + 1e-3 * k + omp_get_thread_num());
    const __m256d m = _mm256_set1_pd(0.9999999), c = _mm256_set1_pd(1e-7);
    for (long i = 0; i < iterations; ++i) {
      for (int k = 0; k < chains; ++k) x[k] = _mm256_add_pd(_mm256_mul_pd(x[k], m), c);
    }
    alignas(32) double lanes[4];
    for (int k = 0; k < chains; ++k) {
      _mm256_store_pd(lanes, x[k]);
      checksum += lanes[0] + lanes[1] + lanes[2] + lanes[3];
    }
  }
  const double elapsed = seconds_since(start);
  if (checksum == 0.0) std::printf("#\n"); // keeps the chains live
  return 2.0 * 4.0 * 16.0 * static_cast<double>(iterations) * omp_get_max_threads() / elapsed;
}

// Bytes per second of the triad over all threads.
double triad_bandwidth(std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
  const long n = static_cast<long>(a.size());
  const double s = 1.5;
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
  return 24.0 * static_cast<double>(n) / seconds_since(start);
}

} // namespace

int main() {
  double flops = 0, bandwidth = 0;
  for (int trial = 0; trial < 5; ++trial) flops = std::max(flops, peak_flops(40000000));
  const long n = 1L << 25; // 256 MiB an array
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
  for (int trial = 0; trial < 5; ++trial) bandwidth = std::max(bandwidth, triad_bandwidth(a, b, c));
  std::printf("{\"threads\": %d, \"peak_gflops\": %.3f, \"triad_gbytes_per_second\": %.3f, \"check\": %.1f}\n",
              omp_get_max_threads(), flops / 1e9, bandwidth / 1e9, a[n / 2]);
  return 0;
}
