// Conservative well-balancing of a stratified gas (docs/foundations.md, "Well-balancing"): the energy
// gains  beta sum_a m_a B(z_a) / rho_a  with B(z) the background pressure,
// p0 exp(-z/H) in the isothermal atmosphere or p(z) of a sounding. Its
// exact force is the pair force with P_a - beta B(z_a) in place of P_a,
// plus a vertical body force beta m_a g rho_B(z_a) / rho_a (rho_B the
// background density, -dB/dz = rho_B g), both functions of positions
// only, so the step stays bit-reversible. With beta near 1 the
// pair force no longer carries the full 1e5 Pa, whose zeroth-order error
// stiffens the particle lattice against gravity waves.
#pragma once

#include "revsph/atmosphere/sounding.hpp"
#include "revsph/math.hpp"

#include <memory>

namespace revsph {

struct BackgroundPressure {
  double fraction = 0.0;        // beta; 0 switches the term off
  double ground_pressure = 0.0; // p0, Pa
  double inverse_scale_height = 0.0; // 1/H, 1/m
  std::shared_ptr<const Sounding> sounding; // B(z) = p(z) of the sounding instead, when set

  bool active() const { return fraction != 0.0; }
  // beta B(z), Pa, z the height above the ground.
  double subtracted(double z) const {
    if (sounding) return fraction * sounding->pressure(z);
    return fraction * ground_pressure * math::exponential(-z * inverse_scale_height);
  }
  // Upward acceleration beta g rho_B(z) / rho_a (isothermal: beta B(z) /
  // (H rho_a)), m/s^2: minus the z-derivative of the term, per unit mass.
  double lift(double z, double rho) const {
    if (sounding) return fraction * sounding->density(z) * sounding->gravity / rho;
    return subtracted(z) * inverse_scale_height / rho;
  }
  // The term's energy for one particle, J (per metre of depth in 2D).
  double energy(double mass, double z, double rho) const { return mass * subtracted(z) / rho; }
};

} // namespace revsph
