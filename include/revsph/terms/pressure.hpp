// Pressure force of the symplectic SPH Hamiltonian,
//   F_a = -sum_b m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab,
// as a half-step impulse rounded once per pair, added to a and subtracted
// from b in integers: total momentum is conserved exactly. Fixed wall
// particles push (their pressure counts) but take no impulse.
#pragma once

#include "revsph/failure.hpp"
#include "revsph/lattice.hpp"
#include "revsph/neighbour_loop.hpp"
#include "revsph/particles.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

namespace revsph {

template <class Kernel, class Number, int Dim>
struct PressureImpulse {
  const Kernel& kernel;
  ParticleValues::View mass;
  const double* pressure_factor; // P / rho^2 per particle
  const Kind* kind;
  const std::uint32_t* id;
  double impulse_scale; // (dt / 2) / dp
  std::array<Number*, Dim> impulse;
  FailureSlot& failure;

  void operator()(std::uint32_t a, std::uint32_t b, const std::array<double, Dim>& dx, double r2) const {
    const bool a_moves = kind[a] == Kind::fluid, b_moves = kind[b] == Kind::fluid;
    if (!a_moves && !b_moves) return;
    add_pair(a, b, a_moves, b_moves, pair_scalar(mass[a] * mass[b], pressure_factor[a], b, r2), dx.data(), 1);
  }

  // The same impulses for a batch of pairs: the scalar factors and shares
  // lane by lane, rounded lane by lane when every share is below 2^51 (so
  // every factor is finite), then added in integers pair by pair, in the
  // order of the one-pair form; otherwise the batch goes pair by pair. Always inlined, into
  // each instruction-set clone of the neighbour loop (neighbour_loop.hpp).
  [[gnu::always_inline]] void pairs(std::uint32_t a, const PairBatch<Dim>& batch) const {
    constexpr int capacity = PairBatch<Dim>::capacity;
    alignas(64) double scalar[capacity];
    alignas(64) double share[Dim][capacity];
    const int n = batch.size;
    const double mass_a = mass[a], factor_a = pressure_factor[a];
    if (mass.uniform()) {
      // m_a m_b is the same product for every pair.
      const double mass_product = mass_a * mass_a;
      for (int k = 0; k < n; ++k) scalar[k] = pair_scalar(mass_product, factor_a, batch.b[k], batch.r2[k]);
    } else {
      for (int k = 0; k < n; ++k) scalar[k] = pair_scalar(mass_a * mass[batch.b[k]], factor_a, batch.b[k], batch.r2[k]);
    }
    for (int axis = 0; axis < Dim; ++axis) {
      for (int k = 0; k < n; ++k) share[axis][k] = -scalar[k] * batch.dx[axis][k];
    }
    const bool a_moves = kind[a] == Kind::fluid;
    if constexpr (std::is_same_v<Number, std::int64_t>) {
      alignas(64) std::int64_t rounded[Dim][capacity];
      bool small = true;
      for (int axis = 0; axis < Dim; ++axis) {
        small &= round_odd_small(share[axis], rounded[axis], round_up_to_lanes(n, share[axis]));
      }
      if (small) {
        // a's impulse is summed in a register, in the same order of
        // additions as in memory (no b of the batch is a), so every partial
        // sum and every overflow is the one-pair form's.
        std::array<std::int64_t, Dim> on_a;
        for (int axis = 0; axis < Dim; ++axis) on_a[axis] = impulse[axis][a];
        for (int k = 0; k < n; ++k) {
          const std::uint32_t b = batch.b[k];
          const bool b_moves = kind[b] == Kind::fluid;
          if (!a_moves && !b_moves) continue;
          for (int axis = 0; axis < Dim; ++axis) {
            bool fits = true;
            if (a_moves) fits &= NumberTraits<Number>::add(on_a[axis], rounded[axis][k], on_a[axis]);
            if (b_moves) fits &= NumberTraits<Number>::sub(impulse[axis][b], rounded[axis][k], impulse[axis][b]);
            if (!fits) failure.record(std::min(id[a], id[b]), "lattice overflow in the impulse");
          }
        }
        for (int axis = 0; axis < Dim; ++axis) impulse[axis][a] = on_a[axis];
        return;
      }
    }
    for (int k = 0; k < n; ++k) {
      const std::uint32_t b = batch.b[k];
      const bool b_moves = kind[b] == Kind::fluid;
      if (!a_moves && !b_moves) continue;
      add_pair(a, b, a_moves, b_moves, scalar[k], &batch.dx[0][k], capacity);
    }
  }

private:
  // m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) W'(r)/r (dt/2)/dp, the one expression of both forms
  // (m_a m_b and a's pressure factor passed in, so a batch computes them
  // once where it can).
  [[gnu::always_inline]] double pair_scalar(double mass_product, double factor_a, std::uint32_t b, double r2) const {
    return mass_product * (factor_a + pressure_factor[b]) * kernel.gradient_over_r(std::sqrt(r2)) * impulse_scale;
  }

  // -scalar dx rounded once per axis, added to a and taken from b; dx[axis * stride] is the separation.
  void add_pair(std::uint32_t a, std::uint32_t b, bool a_moves, bool b_moves, double scalar, const double* dx,
                int stride) const {
    if (!std::isfinite(scalar)) {
      failure.record(std::min(id[a], id[b]), "non-finite force");
      return;
    }
    for (int axis = 0; axis < Dim; ++axis) {
      Number share{};
      bool fits = NumberTraits<Number>::from_real(-scalar * dx[axis * stride], share);
      if (a_moves) fits &= NumberTraits<Number>::add(impulse[axis][a], share, impulse[axis][a]);
      if (b_moves) fits &= NumberTraits<Number>::sub(impulse[axis][b], share, impulse[axis][b]);
      if (!fits) failure.record(std::min(id[a], id[b]), "lattice overflow in the impulse");
    }
  }
};

} // namespace revsph
