// Equations of state: P(rho) and the internal energy per mass u(rho) whose
// derivative gives it, P = rho^2 du/drho. Per-particle constants: reference
// density (liquid) or entropy constant K (gas).
#pragma once

#include "revsph/math.hpp"

#include <string>

namespace revsph {

enum class EosType { liquid, ideal_gas, isothermal };

bool parse_eos(const std::string& text, EosType& type);
std::string eos_name(EosType type);

struct Eos {
  EosType type = EosType::liquid;
  double sound_speed = 0.0; // m/s; liquid: c in P = c^2 (rho - rho0_a); isothermal: P = c^2 rho
  double gamma = 1.4;       // ideal gas P = K_a rho^gamma

  // constant: rho0_a for the liquid, K_a for the ideal gas, unused isothermal.
  double pressure(double rho, double constant) const {
    switch (type) {
    case EosType::liquid: return sound_speed * sound_speed * (rho - constant);
    case EosType::ideal_gas: return constant * math::power(rho, gamma);
    case EosType::isothermal: return sound_speed * sound_speed * rho;
    }
    return 0.0;
  }
  // Internal energy per unit mass, J/kg, zero at the reference state.
  double internal_energy(double rho, double constant) const {
    switch (type) {
    case EosType::liquid: {
      const double c2 = sound_speed * sound_speed;
      return c2 * (math::logarithm(rho / constant) + constant / rho - 1.0);
    }
    case EosType::ideal_gas: return constant * math::power(rho, gamma - 1.0) / (gamma - 1.0);
    case EosType::isothermal: return sound_speed * sound_speed * math::logarithm(rho);
    }
    return 0.0;
  }
  // Local sound speed, for the time-step estimate.
  double local_sound_speed(double rho, double constant) const {
    if (type == EosType::ideal_gas) return math::square_root(gamma * constant * math::power(rho, gamma - 1.0));
    return sound_speed;
  }
};

} // namespace revsph
