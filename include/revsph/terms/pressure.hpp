// Pressure force of the symplectic SPH Hamiltonian,
//   F_a = -sum_b m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab,
// as a half-step impulse rounded once per pair, added to a and subtracted
// from b in integers: total momentum is conserved exactly. Fixed wall
// particles push (their pressure counts) but take no impulse.
#pragma once

#include "revsph/failure.hpp"
#include "revsph/lattice.hpp"
#include "revsph/particles.hpp"

#include <array>
#include <cmath>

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
    const double r = std::sqrt(r2);
    const double scalar = (mass[a] * mass[b]) * (pressure_factor[a] + pressure_factor[b]) * kernel.gradient_over_r(r) * impulse_scale;
    if (!std::isfinite(scalar)) {
      failure.record(std::min(id[a], id[b]), "non-finite force");
      return;
    }
    for (int axis = 0; axis < Dim; ++axis) {
      Number share{};
      bool fits = NumberTraits<Number>::from_real(-scalar * dx[axis], share);
      if (a_moves) fits &= NumberTraits<Number>::add(impulse[axis][a], share, impulse[axis][a]);
      if (b_moves) fits &= NumberTraits<Number>::sub(impulse[axis][b], share, impulse[axis][b]);
      if (!fits) failure.record(std::min(id[a], id[b]), "lattice overflow in the impulse");
    }
  }
};

} // namespace revsph
