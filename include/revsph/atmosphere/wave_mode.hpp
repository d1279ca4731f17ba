// One internal gravity wave mode of the isothermal atmosphere between the
// ground and a rigid lid, for the dispersion check (gravity_wave_modes):
//   w = W exp(z/2H) sin(m z) cos(k x)
//   u = -(W/k) exp(z/2H) (m cos(m z) - sin(m z)/(2H)) sin(k x)
// which satisfies the anelastic continuity d(rho u)/dx + d(rho w)/dz = 0 with
// rho = rho0 exp(-z/H), and w = 0 at z = 0 and z = D for m = n pi / D.
#pragma once

#include "revsph/math.hpp"

#include <cmath>

namespace revsph {

struct WaveMode {
  bool enabled = false;
  double horizontal_wavelength = 0.0; // m; the periodic x extent holds a whole number of them
  int vertical_mode = 1;              // n: m = n pi / D, D the domain height
  double amplitude = 0.01;            // W, m/s
};

struct WaveModeShape {
  double k = 0, m = 0, inverse_two_h = 0, amplitude = 0;

  WaveModeShape(const WaveMode& mode, double depth, double scale_height)
      : k(2.0 * math::pi / mode.horizontal_wavelength), m(mode.vertical_mode * math::pi / depth),
        inverse_two_h(0.5 / scale_height), amplitude(mode.amplitude) {}

  // exp(z/2H) sin(m z) cos(k x): w per unit W.
  double shape(double x, double z) const {
    return math::exponential(z * inverse_two_h) * math::sine(m * z) * math::cosine(k * x);
  }
  double horizontal_velocity(double x, double z) const {
    return -(amplitude / k) * math::exponential(z * inverse_two_h) *
           (m * math::cosine(m * z) - math::sine(m * z) * inverse_two_h) * math::sine(k * x);
  }
  double vertical_velocity(double x, double z) const { return amplitude * shape(x, z); }
  // omega^2 = N^2 k^2 / (k^2 + m^2 + 1/(4 H^2)), the anelastic dispersion
  // relation the issue asks to match.
  double anelastic_frequency(double buoyancy_frequency) const {
    const double k2 = k * k;
    return buoyancy_frequency * std::sqrt(k2 / (k2 + m * m + inverse_two_h * inverse_two_h));
  }
};

} // namespace revsph
