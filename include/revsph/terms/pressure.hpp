// Pressure force of the symplectic SPH Hamiltonian,
//   F_a = -sum_b m_a m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab,
// turned into a half-step impulse and rounded once per pair. The scalar
// factor is symmetric in (a, b) and the separation antisymmetric, so the
// rounded impulse b receives from a is exactly minus the one a receives from
// b: total momentum is conserved in integers.
#pragma once

#include "revsph/lattice.hpp"

#include <array>
#include <cmath>

namespace revsph {

template <class Kernel, class Number, int Dim>
struct PressureImpulse {
  const Kernel& kernel;
  const double* mass;
  const double* pressure_factor; // P / rho^2 per particle
  double mass_a;
  double factor_a;
  double impulse_scale; // (dt / 2) / dp
  std::array<Number, Dim> sum{};
  bool finite = true;
  bool fits = true;

  void operator()(std::uint32_t b, const std::array<double, Dim>& dx, double r2) {
    const double r = std::sqrt(r2);
    const double scalar = (mass_a * mass[b]) * (factor_a + pressure_factor[b]) * kernel.gradient_over_r(r) * impulse_scale;
    if (!std::isfinite(scalar)) {
      finite = false;
      return;
    }
    for (int axis = 0; axis < Dim; ++axis) {
      Number impulse{};
      fits &= NumberTraits<Number>::from_real(-scalar * dx[axis], impulse);
      fits &= NumberTraits<Number>::add(sum[axis], impulse, sum[axis]);
    }
  }
};

} // namespace revsph
