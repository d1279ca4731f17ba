// Summation density, rho_a = sum_b m_b W_ab (self term included), as an
// integer count of density quanta: each pair's share is rounded once, so
// the sum does not depend on the order the pairs come in.
#pragma once

#include "revsph/lattice.hpp"
#include "revsph/neighbour_loop.hpp"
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

  // The same shares for a batch of pairs: kernel values and shares lane by
  // lane, rounded lane by lane when every share is below 2^51 (else one
  // by one), then the integer sums. Always inlined, into each
  // instruction-set clone of the neighbour loop (neighbour_loop.hpp).
  template <int Dim>
  [[gnu::always_inline]] void pairs(std::uint32_t a, const PairBatch<Dim>& batch) const {
    constexpr int capacity = PairBatch<Dim>::capacity;
    alignas(64) double share_a[capacity], share_b[capacity];
    alignas(64) std::int64_t count_a[capacity], count_b[capacity];
    const int n = batch.size;
    const double mass_a = mass[a];
    // One mass for every particle: both shares are (m w) / quantum, rounded
    // once for both.
    const bool one_mass = mass.uniform();
    if (one_mass) {
      for (int k = 0; k < n; ++k) share_a[k] = mass_a * kernel.value(std::sqrt(batch.r2[k])) * inverse_quantum;
    } else {
      for (int k = 0; k < n; ++k) {
        const double w = kernel.value(std::sqrt(batch.r2[k]));
        share_a[k] = mass[batch.b[k]] * w * inverse_quantum;
        share_b[k] = mass_a * w * inverse_quantum;
      }
    }
    const int lanes = one_mass ? round_up_to_lanes(n, share_a) : round_up_to_lanes(n, share_a, share_b);
    if (!round_odd_small(share_a, count_a, lanes) || (!one_mass && !round_odd_small(share_b, count_b, lanes))) {
      for (int k = 0; k < n; ++k) {
        count_a[k] = round_odd_to<std::int64_t>(share_a[k]);
        if (!one_mass) count_b[k] = round_odd_to<std::int64_t>(share_b[k]);
      }
    }
    const std::int64_t* count_to_b = one_mass ? count_a : count_b;
    std::int64_t sum_a = 0;
    for (int k = 0; k < n; ++k) {
      sum_a += count_a[k];
      density[batch.b[k]] += count_to_b[k];
    }
    density[a] += sum_a;
  }
};

} // namespace revsph
