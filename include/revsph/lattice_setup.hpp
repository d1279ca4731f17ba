// Generic setup of a lattice state from a scene: quanta, geometry and cell
// grid, the initial particles converted to lattice integers, the wall band,
// the equation-of-state constants, and the damping of the relaxation steps.
#pragma once

#include "revsph/forces.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/math.hpp"
#include "revsph/scene.hpp"
#include "revsph/setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <limits>
#include <string>
#include <vector>

namespace revsph {

// Quanta, box, geometry and cell grid: what the scene fixes before any
// particle is placed.
template <int Dim, class Number>
void build_lattice_geometry(const Scene& scene, const LatticeChoice& lattice, LatticeState<Dim, Number>& state) {
  using Traits = NumberTraits<Number>;
  if constexpr (Traits::is_lattice) {
    state.position_quantum = lattice.quanta.position();
    state.momentum_quantum = lattice.quanta.momentum();
  }
  // Density counts: 2^-40 of the reference density on the lattice (2^23 of
  // headroom in int64); 2^-52 for the floating states, so their density is
  // rounded no coarser than a double (2^11 of headroom, far beyond any
  // compression a weakly compressible or gas scene reaches).
  state.density_quantum =
      std::ldexp(1.0, math::floor_log2(scene.density) - (Traits::is_lattice ? 40 : 52));
  const Vector3 lower = scene.box_lower();
  const Vector3 upper = scene.box_upper();
  std::array<double, Dim> extent_quanta{};
  std::array<bool, Dim> periodic{};
  auto& geometry = state.geometry;
  for (int axis = 0; axis < Dim; ++axis) {
    state.box_lower[axis] = lower[axis];
    // Lattice: a whole number of quanta. The float reference keeps metres.
    extent_quanta[axis] = (upper[axis] - lower[axis]) / state.position_quantum;
    if constexpr (Traits::is_lattice) extent_quanta[axis] = std::round(extent_quanta[axis]);
    periodic[axis] = scene.periodic[axis];
    Traits::from_real(extent_quanta[axis], geometry.extent[axis]);
    if constexpr (Traits::is_lattice) {
      geometry.half_extent[axis] = geometry.extent[axis] / 2;
    } else {
      geometry.half_extent[axis] = geometry.extent[axis] / 2.0;
    }
    geometry.periodic[axis] = periodic[axis];
  }
  geometry.position_quantum = state.position_quantum;
  geometry.support = scene.support_radius();
  geometry.support_squared = geometry.support * geometry.support;
  state.grid.build(extent_quanta, geometry.support / state.position_quantum, periodic, Traits::is_lattice ? 1.0 : 0.0);
}

// The lattice coordinate of a real one (m, absolute) along `axis`; false
// when it does not fit the lattice.
template <int Dim, class Number>
bool lattice_coordinate(const LatticeState<Dim, Number>& state, int axis, double x, Number& q) {
  return NumberTraits<Number>::from_real((x - state.box_lower[axis]) / state.position_quantum, q);
}

// The particles of `initial` on the lattice of build_lattice_geometry
// (their ids those of `initial`, their masses moved out of it) and the
// wall band of these particles. Throws InputError when a particle does not
// fit the lattice.
template <int Dim, class Number>
void place_particles(const Scene& scene, const LatticeChoice& lattice, InitialParticles& initial,
                     LatticeState<Dim, Number>& state) {
  using Traits = NumberTraits<Number>;
  const auto& geometry = state.geometry;
  if (initial.generated > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(scene.source_path + ": " + std::to_string(initial.generated) + " particles; at most 2^32 - 1 are supported");
  }
  const std::size_t count = initial.size();
  auto& particles = state.particles;
  particles.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    particles.kind[i] = initial.kind[i];
    particles.id[i] = initial.id_of(i);
    for (int axis = 0; axis < Dim; ++axis) {
      double p = initial.velocity[axis].empty() ? 0.0 : initial.mass[i] * initial.velocity[axis][i] / state.momentum_quantum;
      if (!lattice_coordinate(state, axis, initial.position[axis][i], particles.position[axis][i]) ||
          !Traits::from_real(p, particles.momentum[axis][i])) {
        throw InputError(scene.source_path + ": lattice: particle " + std::to_string(initial.id_of(i)) + " does not fit the " +
                         width_name(lattice.width) + " lattice");
      }
    }
  }
  particles.mass.assign(std::move(initial.mass)); // initial.mass is left empty

  // The wall band: on a walled axis, a fluid particle past the centres of
  // the innermost wall layer has gone into the wall. Without walls the
  // bounds are the box edges; walls along a terrain (which move with the
  // flow) are left to the box edges too.
  for (int axis = 0; axis < Dim; ++axis) {
    state.wall_inner_lower[axis] = Number(0);
    state.wall_inner_upper[axis] = geometry.extent[axis];
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (initial.kind[i] != Kind::wall || (scene.terrain.enabled && initial.conveyed[i])) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      const Number& q = particles.position[axis][i];
      if (initial.position[axis][i] < 0.0) state.wall_inner_lower[axis] = std::max(state.wall_inner_lower[axis], q);
      if (initial.position[axis][i] > scene.size[axis]) state.wall_inner_upper[axis] = std::min(state.wall_inner_upper[axis], q);
    }
  }
}

// A per-particle value of the generation (InitialParticles), by id: the
// rank's generated particles, their ids ascending (InitialParticles::id;
// empty when every particle was kept, the id being the index).
struct GeneratedValues {
  const std::vector<std::uint32_t>* ids = nullptr;
  std::vector<double> values; // empty when the scene has none
  bool empty() const { return values.empty(); }
  double operator[](std::uint32_t id) const {
    const std::vector<std::uint32_t>& all = *ids;
    if (all.empty() || (id < all.size() && all[id] == id)) return values[id]; // every particle from 0 up to id is here
    const auto at = std::lower_bound(all.begin(), all.end(), id);
    if (at == all.end() || *at != id) throw std::logic_error("setup: a particle's generated value is on another rank");
    return values[static_cast<std::size_t>(at - all.begin())];
  }
};

// The equation-of-state constant of every particle, from its SPH density at
// the initial positions, so the start has the intended pressure everywhere,
// free surfaces and walls included (the reference-density correction of
// Kincl & Pavelka 2023): a liquid's reference density rho0_a, a gas's
// entropy constant K_a. By id: the hydrostatic pressure (liquid, may be
// empty) and the profile's K (stratified gas, may be empty).
template <int Dim, class Number>
void assign_eos_constants(const Scene& scene, const Forces<Dim, Number>& forces, LatticeState<Dim, Number>& state,
                          const GeneratedValues& hydrostatic_by_id, const GeneratedValues& entropy_by_id) {
  const Eos& eos = forces.eos;
  auto& particles = state.particles;
  const bool per_particle_constant = eos.type == EosType::liquid || (eos.type == EosType::ideal_gas && !entropy_by_id.empty());
  if (eos.type == EosType::ideal_gas && !per_particle_constant) {
    particles.eos_constant.assign_uniform(scene.pressure / math::power(scene.density, eos.gamma));
  }
  if (eos.type == EosType::isothermal) particles.eos_constant.assign_uniform(0.0);
  if (!per_particle_constant) return;
  std::vector<double> constant(state.size());
  for (std::size_t slot = 0; slot < state.size(); ++slot) {
    const double rho = state.density_of(slot);
    if (eos.type == EosType::liquid) {
      const double hydrostatic = hydrostatic_by_id.empty() ? 0.0 : hydrostatic_by_id[particles.id[slot]];
      constant[slot] = rho - hydrostatic / (eos.sound_speed * eos.sound_speed);
    } else if (particles.kind[slot] == Kind::wall) {
      // Walls of the atmosphere: the background pressure at their own SPH
      // density. The outer layers see a truncated kernel (rho up to 34%
      // low): with the profile's K they would pull on the gas once the
      // well-balancing term takes the background away (docs/atmosphere.md).
      const double z = state.real_coordinate(slot, scene.dimension - 1);
      constant[slot] = scene.atmosphere_pressure(z) / math::power(rho, eos.gamma);
    } else {
      constant[slot] = entropy_by_id[particles.id[slot]];
    }
  }
  particles.eos_constant.assign(std::move(constant));
}

// One relaxation step's damping: every momentum times (1 - damping),
// rounded odd. Irreversible: a setup step before t = 0 only.
template <int Dim, class Number>
void damp_momenta(LatticeState<Dim, Number>& state, double damping) {
  using Traits = NumberTraits<Number>;
  const std::size_t count = state.size();
  for (int axis = 0; axis < Dim; ++axis) {
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < count; ++a) {
      Number& p = state.particles.momentum[axis][a];
      Traits::from_real(Traits::to_double(p) * (1.0 - damping), p);
    }
  }
}

} // namespace revsph
