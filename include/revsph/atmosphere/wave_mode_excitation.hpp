// One internal gravity mode (wave_mode.hpp) on the lattice state: added to
// the momenta at t = 0, and its amplitude read back as a probe.
#pragma once

#include "revsph/atmosphere/wave_mode.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/scene.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace revsph {

// Adds the mode's velocity to every gas particle's momentum; returns the
// line `info` prints for it. Part of the initial condition.
template <int Dim, class Number>
std::string excite_wave_mode(LatticeState<Dim, Number>& state, const Scene& scene) {
  using Traits = NumberTraits<Number>;
  const WaveModeShape shape(scene.wave_mode, scene.size[Dim - 1], scene.scale_height());
  auto& particles = state.particles;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    const double x = state.real_coordinate(a, 0), z = state.real_coordinate(a, Dim - 1);
    const double scale = particles.mass[a] / state.momentum_quantum;
    const double added[2] = {shape.horizontal_velocity(x, z) * scale, shape.vertical_velocity(x, z) * scale};
    const int axes[2] = {0, Dim - 1};
    for (int i = 0; i < 2; ++i) {
      Number& p = particles.momentum[axes[i]][a];
      if (!Traits::from_real(Traits::to_double(p) + added[i], p)) {
        throw InputError(scene.source_path + ": wave_mode.amplitude: the mode's momentum does not fit the lattice");
      }
    }
  }
  std::ostringstream text;
  text << "wave mode: wavelength " << scene.wave_mode.horizontal_wavelength << " m, vertical mode "
       << scene.wave_mode.vertical_mode << ", W = " << scene.wave_mode.amplitude << " m/s; anelastic period "
       << 2.0 * math::pi / shape.anelastic_frequency(scene.buoyancy_frequency()) << " s";
  return text.str();
}

// Least-squares projection of w on the mode's shape, mass-weighted, m/s: W
// when the velocity is exactly the mode at its initial phase.
// Order-independent sums (exact_sum.hpp); `over_ranks`: over the shares
// of all ranks.
template <int Dim, class Number>
double wave_mode_amplitude_of(const LatticeState<Dim, Number>& state, const Scene& scene, bool over_ranks = false) {
  using Traits = NumberTraits<Number>;
  const WaveModeShape shape(scene.wave_mode, scene.size[Dim - 1], scene.scale_height());
  ExactSum projection_sum, norm_sum;
  const auto& particles = state.particles;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    const double phi = shape.shape(state.real_coordinate(a, 0), state.real_coordinate(a, Dim - 1));
    projection_sum.add(Traits::to_double(particles.momentum[Dim - 1][a]) * state.momentum_quantum * phi);
    norm_sum.add(particles.mass[a] * phi * phi);
  }
  if (over_ranks) {
    ranks::sum(projection_sum);
    ranks::sum(norm_sum);
  }
  const double projection = projection_sum.value(), norm = norm_sum.value();
  return norm > 0 ? projection / norm : 0.0;
}

} // namespace revsph
