// The atmosphere's setup before t = 0: gas masses matched to the profile's
// density, and the impulsive start of the background flow.
#pragma once

#include "revsph/forces.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/ranks.hpp"
#include "revsph/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

// With rho_a = rho(z_a) and K_a from the profile, P_a is the background
// B(z_a): the pair force carries (1 - beta) B, worth (1 - beta) g, and the
// lift beta B/(H rho) is beta g, so the start is balanced (exactly at
// beta = 1; else up to the lattice's zeroth-moment error of (1 - beta) B,
// which the relaxation takes). Each sweep divides a gas mass by its density
// error (a Richardson step for rho = W m) and the walls' masses by the gas's
// mean error, so the gas beside the walls keeps a smooth density. Returns
// the line `info` prints. `density_again(state)` recomputes the density at
// the positions (on a split state with the ghosts: every rank calls it).
// The gas's mean error is summed slot by slot, this rank's after the lower
// ranks' (ranks::sum_in_rank_order): slabs of whole layers sorted by cell
// are the sorted whole state, cut, so any rank count sums in the order one
// rank does.
template <int Dim, class Number, class DensityAgain>
std::string match_profile_density(LatticeState<Dim, Number>& state, DensityAgain&& density_again, const Scene& scene,
                                  long long sweeps) {
  auto& particles = state.particles;
  const std::size_t count = state.size();
  std::vector<double> mass(count), ratios;
  ratios.reserve(count);
  for (std::size_t a = 0; a < count; ++a) mass[a] = particles.mass[a];
  const bool over_ranks = state.ownership.split;
  double first = 0, last = 0;
  for (long long sweep = 0;; ++sweep) {
    double worst = 0;
    std::int64_t gas = 0;
    ratios.clear();
    for (std::size_t a = 0; a < count; ++a) {
      if (particles.kind[a] != Kind::fluid) continue;
      const double rho = state.density_of(a);
      const double ratio = rho / scene.atmosphere_density(state.real_coordinate(a, Dim - 1));
      worst = std::max(worst, std::fabs(ratio - 1.0));
      ratios.push_back(ratio);
      gas += 1;
      mass[a] /= ratio;
    }
    const double sum = over_ranks ? ranks::sum_in_rank_order(ratios.data(), ratios.size())
                                  : std::accumulate(ratios.begin(), ratios.end(), 0.0);
    if (over_ranks) {
      ranks::sum(&gas, 1);
      worst = ranks::largest(worst);
    }
    const double mean_ratio = gas > 0 ? sum / static_cast<double>(gas) : 1.0;
    for (std::size_t a = 0; a < count; ++a) {
      if (particles.kind[a] != Kind::fluid) mass[a] /= mean_ratio;
    }
    if (sweep == 0) first = worst;
    last = worst;
    if (sweep == sweeps) break;
    particles.mass.assign(mass);
    density_again(state);
  }
  std::ostringstream text;
  text << "density matching: " << sweeps << " sweeps of the masses, max |rho/rho(z) - 1| from " << first << " to " << last;
  return text.str();
}

// Impulsive start at t = 0: every gas particle gains m U along x, U(z) at
// its height for a sounding's wind. A ramped start leaves the gas at rest
// (the forces bring it to U). Returns the line `info` prints.
template <int Dim, class Number>
std::string start_flow(LatticeState<Dim, Number>& state, const Scene& scene) {
  using Traits = NumberTraits<Number>;
  auto& particles = state.particles;
  const BackgroundFlow flow = scene.background_flow();
  const bool ramped = scene.flow_ramp_time > 0;
  for (std::size_t a = 0; a < state.size() && !ramped; ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    Number& p = particles.momentum[0][a];
    if (!Traits::from_real(Traits::to_double(p) + particles.mass[a] * flow.at_particle<Dim>(state, a) / state.momentum_quantum, p)) {
      throw InputError(scene.source_path + ": flow.velocity: the flow's momentum does not fit the lattice");
    }
  }
  std::ostringstream text;
  std::ostringstream start;
  if (ramped) {
    start << "from rest at t = 0, driven to it by a body force U(z) s'(t), s = sin^2(pi t / 2T) up to T = "
          << scene.flow_ramp_time << " s (external work: the energy grows by the flow's kinetic energy)";
  } else {
    start << "from t = 0 (impulsive)";
  }
  if (flow.profile) text << "flow: U(z) of the sounding along x " << start.str() << ", " << flow.at(0.0) << " m/s at z = 0";
  else text << "flow: U = " << scene.flow_velocity << " m/s along x " << start.str();
  text
       << (scene.terrain.enabled ? "; wall particles under the terrain conveyed with it, each with the mass and K the wall "
                                   "had at its present place at t = 0"
                                 : "");
  return text.str();
}

} // namespace revsph
