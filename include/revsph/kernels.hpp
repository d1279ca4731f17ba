// Smoothing kernels with compact support R: W(r) and (1/r) dW/dr.
#pragma once

#include "revsph/math.hpp"

#include <string>

namespace revsph {

enum class KernelType { wendland_c2, cubic_spline };

bool parse_kernel(const std::string& text, KernelType& type);
std::string kernel_name(KernelType type);

struct KernelValue {
  double value;          // W
  double gradient_over_r; // (1/r) dW/dr, finite at r = 0
};

// Wendland C2 with support radius R, q = r/R in [0, 1].
template <int Dim>
struct WendlandC2 {
  double support;
  double norm_value;
  double norm_gradient;
  explicit WendlandC2(double support_radius) : support(support_radius) {
    const double R = support_radius;
    if constexpr (Dim == 2) {
      norm_value = 7.0 / (math::pi * R * R);
      norm_gradient = -140.0 / (math::pi * R * R * R * R);
    } else {
      norm_value = 21.0 / (2.0 * math::pi * R * R * R);
      norm_gradient = -210.0 / (math::pi * R * R * R * R * R);
    }
  }
  KernelValue operator()(double r) const { return {value(r), gradient_over_r(r)}; }
  double value(double r) const {
    const double q = r / support;
    const double s = 1.0 - q;
    const double s2 = s * s;
    return norm_value * (s2 * s2) * (1.0 + 4.0 * q);
  }
  double gradient_over_r(double r) const {
    const double s = 1.0 - r / support;
    return norm_gradient * (s * s * s);
  }
};

// Cubic B-spline (M4), support R = 2h.
template <int Dim>
struct CubicSpline {
  double support;
  double h;
  double sigma;
  explicit CubicSpline(double support_radius) : support(support_radius), h(support_radius / 2.0) {
    if constexpr (Dim == 2) {
      sigma = 10.0 / (7.0 * math::pi * h * h);
    } else {
      sigma = 1.0 / (math::pi * h * h * h);
    }
  }
  double value(double r) const { return (*this)(r).value; }
  double gradient_over_r(double r) const { return (*this)(r).gradient_over_r; }
  KernelValue operator()(double r) const {
    const double q = r / h;
    if (q < 1.0) {
      // dW/dr / r = sigma (-3 q + 2.25 q^2) / (h q h) = sigma (-3 + 2.25 q) / h^2
      return {sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q), sigma * (-3.0 + 2.25 * q) / (h * h)};
    }
    const double s = 2.0 - q;
    // dW/dr = -0.75 sigma s^2 / h ; divided by r = q h
    return {sigma * 0.25 * s * s * s, -0.75 * sigma * s * s / (h * h * q)};
  }
};

} // namespace revsph
