// The one place the physics and the setup get transcendental functions
// from: the project's own (portable_math.hpp), built from +, -, *, / and
// exact bit operations, so that everything reaching the state is the same
// bits on every libc, compiler and CPU (docs/foundations.md, invariant 6).
// Exact helpers (integer powers by repeated multiplication, binary
// logarithms of the exponent) complete the set.
#pragma once

#include "revsph/portable_math.hpp"

#include <cmath>

namespace revsph::math {

inline double power(double base, double exponent) { return portable::pow(base, exponent); }
inline double logarithm(double x) { return portable::log(x); }
inline double exponential(double x) { return portable::exp(x); }
inline double sine(double x) { return portable::sin(x); }
inline double cosine(double x) { return portable::cos(x); }
inline double cube_root(double x) { return portable::cbrt(x); }
inline double square_root(double x) { return std::sqrt(x); } // IEEE correctly rounded, portable

// x^n for a small whole n >= 0: n - 1 multiplications left to right.
inline double whole_power(double x, int n) {
  double result = 1.0;
  for (int i = 0; i < n; ++i) result *= x;
  return result;
}

// floor(log2 x) and ceil(log2 x) for finite x > 0, from the exponent
// field: exact (frexp is exact), whatever the libm.
inline int floor_log2(double x) {
  int exponent = 0;
  std::frexp(x, &exponent); // x = f 2^exponent, f in [0.5, 1)
  return exponent - 1;
}
inline int ceil_log2(double x) {
  int exponent = 0;
  const double fraction = std::frexp(x, &exponent);
  return fraction == 0.5 ? exponent - 1 : exponent;
}

constexpr double pi = 3.14159265358979323846;

} // namespace revsph::math
