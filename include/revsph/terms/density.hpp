// Summation density, rho_a = sum_b m_b W_ab (self term included), as an
// integer count of density quanta: each pair's share is rounded once, so
// the sum does not depend on the order the pairs come in.
#pragma once

#include "revsph/lattice.hpp"
#include "revsph/particles.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace revsph {

template <class Kernel>
struct DensitySummation {
  const Kernel& kernel;
  ParticleValues::View mass;
  double inverse_quantum; // 1 / (kg/m^3 per count)
  std::int64_t* density;  // counts per particle

  void self(std::uint32_t a) const { density[a] = round_odd_to<std::int64_t>(mass[a] * kernel.value(0.0) * inverse_quantum); }

  template <std::size_t Dim>
  void operator()(std::uint32_t a, std::uint32_t b, const std::array<double, Dim>&, double r2) const {
    const double w = kernel.value(std::sqrt(r2));
    density[a] += round_odd_to<std::int64_t>(mass[b] * w * inverse_quantum);
    density[b] += round_odd_to<std::int64_t>(mass[a] * w * inverse_quantum);
  }
};

} // namespace revsph
