// The Rayleigh sponge under the lid and the lateral relaxation zones:
// p -> m U + (p - m U) k on x and p -> p k on z, rounded odd, with the keep
// factor k = (1 - tau_sponge(z) dt)(1 - tau_zones(x) dt). This form is
// irreversible: it discards the bits the damping removes
// (reversible_damping.hpp keeps them).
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

inline std::string describe_lateral_zones(const LateralZones& zones) {
  std::ostringstream text;
  text << "lateral relaxation zones " << zones.width << " m wide at both channel ends (rate " << zones.rate
       << " 1/s at the ends) relax u - U and w";
  return text.str();
}

template <int Dim, class Number>
void apply_irreversible_damping(LatticeState<Dim, Number>& state, const Sponge& sponge, const LateralZones& zones,
                                const BackgroundFlow& flow, double dt) {
  using Traits = NumberTraits<Number>;
  auto& particles = state.particles;
  const std::size_t count = state.size();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    const double keep = (1.0 - sponge.damping_rate(state.real_coordinate(a, Dim - 1)) * dt) *
                        (1.0 - zones.damping_rate(state.real_coordinate(a, 0)) * dt);
    if (keep == 1.0) continue;
    const double background = particles.mass[a] * flow.at_particle<Dim>(state, a) / state.momentum_quantum;
    Number& px = particles.momentum[0][a];
    Traits::from_real(background + (Traits::to_double(px) - background) * keep, px);
    Number& pz = particles.momentum[Dim - 1][a];
    Traits::from_real(Traits::to_double(pz) * keep, pz);
  }
}

} // namespace revsph
