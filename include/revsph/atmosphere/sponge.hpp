// The Rayleigh sponge under the lid: p -> m U + (p - m U)(1 - tau(z) dt) on
// x and p -> p (1 - tau(z) dt) on z, rounded odd. Irreversible: it discards
// the bits the damping removes.
#pragma once

#include "revsph/atmosphere/terrain.hpp"
#include "revsph/lattice_state.hpp"

#include <cstddef>
#include <sstream>
#include <string>

namespace revsph {

// The line `info` lists the sponge under, among the irreversible terms.
inline std::string describe_sponge(const Sponge& sponge) {
  std::ostringstream text;
  text << "Rayleigh sponge above z = " << sponge.bottom << " m (rate " << sponge.rate << " 1/s at the lid) damps u - U and w";
  return text.str();
}

template <int Dim, class Number>
void apply_rayleigh_sponge(LatticeState<Dim, Number>& state, const Sponge& sponge, double flow_velocity, double dt) {
  using Traits = NumberTraits<Number>;
  auto& particles = state.particles;
  const std::size_t count = state.size();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    const double keep = 1.0 - sponge.damping_rate(state.real_coordinate(a, Dim - 1)) * dt;
    if (keep == 1.0) continue;
    const double background = particles.mass[a] * flow_velocity / state.momentum_quantum;
    Number& px = particles.momentum[0][a];
    Traits::from_real(background + (Traits::to_double(px) - background) * keep, px);
    Number& pz = particles.momentum[Dim - 1][a];
    Traits::from_real(Traits::to_double(pz) * keep, pz);
  }
}

} // namespace revsph
