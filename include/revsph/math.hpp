// The one place force code gets transcendental functions from, so that a
// portable implementation can replace libm without touching the physics
// (docs/foundations.md, invariant 6).
#pragma once

#include <cmath>

namespace revsph::math {

inline double power(double base, double exponent) { return std::pow(base, exponent); }
inline double logarithm(double x) { return std::log(x); }
inline double exponential(double x) { return std::exp(x); }
inline double square_root(double x) { return std::sqrt(x); } // IEEE exact, portable

constexpr double pi = 3.14159265358979323846;

} // namespace revsph::math
