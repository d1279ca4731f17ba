// Time per call of revsph::portable's functions against glibc's, on the
// argument ranges the physics uses. Each measurement sums the function over
// a fixed array of arguments (independent calls: throughput, not latency),
// repeated; the figures are medians over rounds, in ns per call, and the
// median of the per-round ratios.
// Build and run (bench/math/README.md):
//   g++ -O3 -ffp-contract=off -std=c++20 -I include bench/math/math_speed.cpp -o /tmp/math_speed && /tmp/math_speed
#include "revsph/portable_math.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

constexpr int argument_count = 4096;
constexpr int passes_per_round = 50;
constexpr int rounds = 31;

volatile double sink = 0.0;

std::vector<double> uniform_arguments(double low, double high, std::uint64_t seed) {
  std::vector<double> arguments(argument_count);
  std::uint64_t state = seed;
  for (double& x : arguments) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    x = low + (high - low) * (static_cast<double>(state >> 11) * 0x1p-53);
  }
  return arguments;
}

template <class Function>
double ns_per_call(const std::vector<double>& arguments, Function function) {
  const auto start = std::chrono::steady_clock::now();
  double sum = 0.0;
  for (int pass = 0; pass < passes_per_round; ++pass)
    for (double x : arguments) sum += function(x);
  const auto stop = std::chrono::steady_clock::now();
  sink = sink + sum;
  return std::chrono::duration<double, std::nano>(stop - start).count() /
         (static_cast<double>(passes_per_round) * argument_count);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Ours and glibc's alternate within each round, so that a change of load or
// clock speed during the run falls on both.
template <class Ours, class Glibc>
void compare(const char* name, const char* range, const std::vector<double>& arguments, Ours ours, Glibc glibc) {
  std::vector<double> ours_ns, glibc_ns, ratios;
  for (int round = 0; round < rounds; ++round) {
    ours_ns.push_back(ns_per_call(arguments, ours));
    glibc_ns.push_back(ns_per_call(arguments, glibc));
    ratios.push_back(ours_ns.back() / glibc_ns.back());
  }
  std::printf("%-14s %-16s %10.2f %10.2f %8.2f\n", name, range, median(ours_ns), median(glibc_ns), median(ratios));
}

} // namespace

int main() {
  const std::vector<double> density = uniform_arguments(0.03, 1.5, 1);
  const std::vector<double> exponent = uniform_arguments(-4.0, 0.1, 2);
  const std::vector<double> positive = uniform_arguments(1e-3, 1e3, 3);
  const std::vector<double> angle = uniform_arguments(-6.283185307179586, 6.283185307179586, 4);
  const std::vector<double> large_angle = uniform_arguments(-1e4, 1e4, 5);
  std::printf("%-14s %-16s %10s %10s %8s\n", "function", "arguments", "ours ns", "glibc ns", "ratio");
  compare("pow(x, 1.4)", "[0.03, 1.5]", density, [](double x) { return revsph::portable::pow(x, 1.4); },
          [](double x) { return std::pow(x, 1.4); });
  compare("exp", "[-4, 0.1]", exponent, [](double x) { return revsph::portable::exp(x); },
          [](double x) { return std::exp(x); });
  compare("log", "[1e-3, 1e3]", positive, [](double x) { return revsph::portable::log(x); },
          [](double x) { return std::log(x); });
  compare("sin", "[-2pi, 2pi]", angle, [](double x) { return revsph::portable::sin(x); },
          [](double x) { return std::sin(x); });
  compare("cos", "[-2pi, 2pi]", angle, [](double x) { return revsph::portable::cos(x); },
          [](double x) { return std::cos(x); });
  compare("sin", "[-1e4, 1e4]", large_angle, [](double x) { return revsph::portable::sin(x); },
          [](double x) { return std::sin(x); });
  return 0;
}
