// Reversible pairwise artificial viscosity (`sph.viscosity = alpha`): every
// pair of fluid particles within the kernel support damps the difference of
// their momenta, along each axis k by the keep factor 1 - eps_k with
//     eps_k = alpha (c dt / R) V W(r) (dx_k / r)^2,
// c the signal speed, R the support, V = dr^dim the particle volume and W
// the normalised kernel (sum_b V W(r_ab) is about 1, so a particle's
// relative motion loses about alpha (c dt / R) / dim per step). The weights
// (dx_k / r)^2 damp the motion along the separation, as the diagonal of the
// projection r r^T / r^2: a component across the separation is damped only
// by the off-axis part of r.
//
// Exact bookkeeping. For the pair (a, b), lower id first, the difference
// D = p_a - p_b and the sum S = p_a + p_b per axis have the same parity r.
// The damping squeezes k = (D - r) / 2 with the information buffer of the
// lower-id particle on that axis (information_buffer.hpp) and sets
// p_a = (S + D') / 2, p_b = (S - D') / 2 with D' = 2 k' + r: S, and so the
// total momentum, is unchanged to the last bit, and the map is a bijection
// on (p_a, p_b, B).
//
// Order. Pairs that share a particle do not commute, so the pairs are
// applied one after another in the order of (lower id, higher id), which
// depends on neither the threads nor the order of the particles in memory;
// the inverse goes through the same list backwards. The pair list and the
// keep factors are functions of the positions alone, evaluated where the
// step leaves positions fixed, so the reversed step finds the same list.
// Forward the viscosity follows the step; reversed (momenta flipped), its
// inverse of the flipped momenta precedes it, as for the sponge
// (atmosphere/reversible_damping.hpp).
#pragma once

#include "revsph/failure.hpp"
#include "revsph/forces.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/kernels.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/neighbour_loop.hpp"
#include "revsph/ranks.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

template <int Dim, class Number>
class PairViscosity {
  using Traits = NumberTraits<Number>;
  using State = LatticeState<Dim, Number>;

  struct Pair {
    std::uint32_t id_low, id_high;
    std::array<std::uint64_t, Dim> numerator; // keep factor n / 2^32 per axis
  };

public:
  PairViscosity() = default;
  // alpha: the scene's sph.viscosity; c: its signal speed (m/s); volume: dr^dim (m^dim).
  PairViscosity(double alpha, KernelType kernel, double support, double signal_speed, double volume, double dt)
      : enabled_(alpha > 0.0), alpha_(alpha), kernel_(kernel),
        scale_(alpha * signal_speed * dt / support * volume) {}

  bool enabled() const { return enabled_; }

  // One application to every fluid pair. Forward (after the step): squeeze.
  // Reversed (before the step, momenta flipped): the inverse squeeze of the
  // flipped momenta. `inverse` undoes either of them with the pair list of
  // the call it undoes. `buffers[k]` holds the buffers of axis k by slot; the
  // count of damped pairs goes to `damped` (minus when unsqueezing). A pair
  // whose momenta would leave the lattice stops the run with every
  // particle as it was.
  void apply(State& state, std::array<std::vector<InformationBuffer>*, Dim> buffers, bool reversed, bool inverse,
             long long& damped, FailureSlot& failure, long long step) {
    if constexpr (Traits::is_lattice) {
      if (!enabled_) return;
      if (!inverse) gather(state);
      const bool unsqueezing = reversed != inverse;
      const std::span<const std::uint32_t> slot = state.slots_by_id();
      const std::size_t count = pairs_.size();
      for (std::size_t i = 0; i < count; ++i) {
        const Pair& pair = pairs_[unsqueezing ? count - 1 - i : i];
        if (!exchange_pair(state, slot, pair, buffers, reversed, unsqueezing)) {
          // Take back the pairs already done, newest first, then stop.
          for (std::size_t j = i; j-- > 0;) {
            exchange_pair(state, slot, pairs_[unsqueezing ? count - 1 - j : j], buffers, reversed, !unsqueezing);
          }
          failure.record(pair.id_low, "lattice overflow in the reversible viscosity");
          failure.raise_if_failed(step);
        }
      }
      damped += unsqueezing ? -static_cast<long long>(count) : static_cast<long long>(count);
    }
  }

  std::string describe() const {
    std::ostringstream text;
    text << "pairwise artificial viscosity alpha = " << alpha_
         << " damps p_a - p_b of every fluid pair along the separation: reversible (buffered), pairs in id order";
    return text.str();
  }

private:
  // Every fluid pair within the support, with its keep factors, in the
  // order of (lower id, higher id).
  void gather(const State& state) {
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    if (per_thread_.size() < threads) per_thread_.resize(threads);
    for (auto& list : per_thread_) list.clear();
    const auto& particles = state.particles;
    with_kernel<Dim>(kernel_, state.geometry.support, [&](const auto& kernel) {
      auto body = [&](std::uint32_t a, std::uint32_t b, const std::array<double, Dim>& dx, double r2) {
        if (particles.kind[a] != Kind::fluid || particles.kind[b] != Kind::fluid || r2 <= 0.0) return;
        const double weight = scale_ * kernel.value(std::sqrt(r2));
        Pair pair{std::min(particles.id[a], particles.id[b]), std::max(particles.id[a], particles.id[b]), {}};
        for (int axis = 0; axis < Dim; ++axis) pair.numerator[axis] = keep_factor_numerator(weight * (dx[axis] * dx[axis] / r2));
        per_thread_[static_cast<std::size_t>(omp_get_thread_num())].push_back(pair);
      };
      for_each_pair(particles, state.grid, state.geometry, body);
    });
    pairs_.clear();
    for (const auto& list : per_thread_) pairs_.insert(pairs_.end(), list.begin(), list.end());
    if (ranks::distributed()) {
      // Each rank found the pairs of its cells; every rank applies all of them.
      ranks::gather_all_bytes(pairs_.data(), pairs_.size() * sizeof(Pair), gathered_);
      pairs_.resize(gathered_.size() / sizeof(Pair));
      std::memcpy(pairs_.data(), gathered_.data(), gathered_.size());
    }
    std::sort(pairs_.begin(), pairs_.end(), [](const Pair& x, const Pair& y) {
      return x.id_low != y.id_low ? x.id_low < y.id_low : x.id_high < y.id_high;
    });
  }

  // The pair's squeeze (or unsqueeze) on every axis, axes in order forward
  // and backwards when unsqueezing; false (nothing changed) if a momentum
  // would leave the lattice.
  static bool exchange_pair(State& state, std::span<const std::uint32_t> slot, const Pair& pair,
                            const std::array<std::vector<InformationBuffer>*, Dim>& buffers, bool flipped,
                            bool unsqueezing) {
    auto& momentum = state.particles.momentum;
    const std::uint32_t low = slot[pair.id_low], high = slot[pair.id_high];
    for (int step = 0; step < Dim; ++step) {
      const int axis = unsqueezing ? Dim - 1 - step : step;
      if (!exchange_axis(momentum[axis][low], momentum[axis][high], (*buffers[axis])[low],
                         pair.numerator[axis], flipped, unsqueezing)) {
        for (int back = step; back-- > 0;) {
          const int done = unsqueezing ? Dim - 1 - back : back;
          exchange_axis(momentum[done][low], momentum[done][high], (*buffers[done])[low], pair.numerator[done],
                        flipped, !unsqueezing);
        }
        return false;
      }
    }
    return true;
  }

  static bool exchange_axis(Number& low, Number& high, InformationBuffer& buffer, std::uint64_t n, bool flipped,
                            bool unsqueezing) {
    namespace detail = information_buffer_detail;
    if (n == keep_factor_denominator) return true;
    int128 a = 0, b = 0;
    if (!detail::widen(low, a) || !detail::widen(high, b)) return false;
    if (flipped) {
      a = -a; // |a|, |b| < 2^127: the lattice's numbers never reach int128's edge
      b = -b;
    }
    int128 sum = 0, difference = 0;
    if (__builtin_add_overflow(a, b, &sum) || __builtin_sub_overflow(a, b, &difference)) return false;
    const int128 parity = difference & 1; // the parity of the sum too
    int128 half = (difference - parity) / 2;
    const bool fits = unsqueezing ? unsqueeze(half, buffer, n, keep_factor_denominator)
                                  : squeeze(half, buffer, n, keep_factor_denominator);
    if (!fits) return false;
    // |2 half + parity| stays within |difference| squeezing; unsqueezing it
    // may grow, so the new momenta are checked before they are stored.
    int128 changed = 0, new_a = 0, new_b = 0;
    bool ok = !__builtin_mul_overflow(half, int128(2), &changed) && !__builtin_add_overflow(changed, parity, &changed) &&
              !__builtin_add_overflow(sum, changed, &new_a) && !__builtin_sub_overflow(sum, changed, &new_b);
    Number out_low{}, out_high{};
    if (ok) {
      new_a /= 2; // exact: sum and changed have the same parity
      new_b /= 2;
      if (flipped) {
        new_a = -new_a;
        new_b = -new_b;
      }
      ok = detail::narrow(new_a, out_low) && detail::narrow(new_b, out_high);
    }
    if (!ok) {
      // The buffer goes back with the momenta untouched.
      const bool restored = unsqueezing ? squeeze(half, buffer, n, keep_factor_denominator)
                                        : unsqueeze(half, buffer, n, keep_factor_denominator);
      (void)restored;
      return false;
    }
    low = out_low;
    high = out_high;
    return true;
  }

  bool enabled_ = false;
  double alpha_ = 0.0;
  KernelType kernel_ = KernelType::wendland_c2;
  double scale_ = 0.0; // alpha c dt / R * V
  // The pair lists keep their capacity from step to step: after the first
  // steps they allocate only when the number of pairs grows past it.
  std::vector<std::vector<Pair>> per_thread_;
  std::vector<Pair> pairs_; // the list of the last gather
  std::vector<std::byte> gathered_; // every rank's pairs, when distributed
};

} // namespace revsph
