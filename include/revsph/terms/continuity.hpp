// Continuity-equation density (classical WCSPH, thesis eq. 1.51a):
//   d rho_a / dt = sum_b m_b (v_a - v_b) . grad_a W_ab,
// with rho a state variable instead of a function of the positions. One
// call adds `scale` (the fraction of dt, over the density quantum) times
// the rate, rounded once per pair and particle into integer density
// counts: the sum does not depend on the pair order or the threads, and
// since the rounding is odd in the velocities, the same call with the
// velocities negated takes back exactly what it added.
#pragma once

#include "revsph/failure.hpp"
#include "revsph/lattice.hpp"
#include "revsph/particles.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace revsph {

template <class Kernel, class Number, int Dim>
struct ContinuityDensity {
  const Kernel& kernel;
  ParticleValues::View mass;
  std::array<const Number*, Dim> momentum; // state units
  const std::uint32_t* id;
  double momentum_quantum; // kg m/s per state unit
  double scale;            // (fraction of dt) dt / (kg/m^3 per count), signed
  std::int64_t* density;   // counts per particle
  FailureSlot& failure;

  void operator()(std::uint32_t a, std::uint32_t b, const std::array<double, Dim>& dx, double r2) const {
    // (v_a - v_b) . (x_a - x_b) times (1/r) dW/dr: the common factor of both shares.
    double approach = 0.0;
    for (int axis = 0; axis < Dim; ++axis) {
      const double va = NumberTraits<Number>::to_double(momentum[axis][a]) * momentum_quantum / mass[a];
      const double vb = NumberTraits<Number>::to_double(momentum[axis][b]) * momentum_quantum / mass[b];
      approach += (va - vb) * dx[axis];
    }
    const double common = approach * kernel.gradient_over_r(std::sqrt(r2)) * scale;
    const double share_a = mass[b] * common, share_b = mass[a] * common;
    if (!(std::fabs(share_a) < 1e18 && std::fabs(share_b) < 1e18)) {
      failure.record(std::min(id[a], id[b]), "non-finite or overflowing density rate");
      return;
    }
    density[a] += round_odd_to<std::int64_t>(share_a);
    density[b] += round_odd_to<std::int64_t>(share_b);
  }
};

} // namespace revsph
