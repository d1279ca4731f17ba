// Summation density, rho_a = sum_b m_b W_ab (self term included), as an
// integer count of density quanta: each pair's share is rounded once, so
// the sum does not depend on the order the neighbours come in.
#pragma once

#include "revsph/lattice.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace revsph {

template <class Kernel>
struct DensitySummation {
  const Kernel& kernel;
  const double* mass;
  double inverse_quantum; // 1 / (kg/m^3 per count)
  std::int64_t sum = 0;

  template <std::size_t Dim>
  void operator()(std::uint32_t b, const std::array<double, Dim>&, double r2) {
    const double r = std::sqrt(r2);
    sum += round_odd_to<std::int64_t>(mass[b] * kernel.value(r) * inverse_quantum);
  }
};

} // namespace revsph
