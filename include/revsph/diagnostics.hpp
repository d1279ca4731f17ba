// Read-only views of a lattice state: energy, speeds, total momentum, the
// bounding box of the fluid, the state hash and the comparison of two
// states. None of them changes a bit of the state; the hash and the
// comparison use the id -> slot table, which lives in the pressure factors'
// storage (lattice_state.hpp), hence their non-const state.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/forces.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/state_hash.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

// |p|^2 of fluid slot a in (kg m/s)^2, relative to a background flow U along
// x (0: the plain momentum). The drift's speed check, max_speed and the
// stop's "most energetic particle" all read it.
template <int Dim, class Number>
double momentum_squared(const LatticeState<Dim, Number>& state, std::size_t a, double flow_velocity = 0.0) {
  using Traits = NumberTraits<Number>;
  double p2 = 0;
  for (int axis = 0; axis < Dim; ++axis) {
    double p = Traits::to_double(state.particles.momentum[axis][a]) * state.momentum_quantum;
    if (axis == 0 && flow_velocity != 0.0) p -= state.particles.mass[a] * flow_velocity;
    p2 += p * p;
  }
  return p2;
}

template <int Dim, class Number>
EnergyReport energy_of(const LatticeState<Dim, Number>& state, const Forces<Dim, Number>& forces) {
  using Traits = NumberTraits<Number>;
  EnergyReport report;
  const auto& particles = state.particles;
  for (std::size_t a = 0; a < particles.size(); ++a) {
    const double mass = particles.mass[a];
    const double rho = state.density_of(a);
    double internal = mass * forces.eos.internal_energy(rho, particles.eos_constant[a]);
    if (particles.kind[a] == Kind::wall && forces.eos.type == EosType::liquid && rho < particles.eos_constant[a]) internal = 0;
    if (forces.background.active()) report.background += forces.background.energy(mass, state.real_coordinate(a, Dim - 1), rho);
    if (particles.kind[a] == Kind::wall) {
      report.wall += internal;
      continue;
    }
    report.internal += internal;
    for (int axis = 0; axis < Dim; ++axis) {
      const double x = Traits::to_double(particles.position[axis][a]) * state.position_quantum;
      report.gravitational -= mass * forces.gravity[axis] * x;
    }
    report.kinetic += momentum_squared(state, a) / (2.0 * mass);
  }
  return report;
}

// Total mass of the fluid particles, kg (per metre of depth in 2D).
template <int Dim, class Number>
double fluid_mass_of(const LatticeState<Dim, Number>& state) {
  double mass = 0;
  for (std::size_t a = 0; a < state.size(); ++a) mass += state.particles.kind[a] == Kind::fluid ? state.particles.mass[a] : 0.0;
  return mass;
}

// Largest fluid speed relative to the background flow, m/s.
template <int Dim, class Number>
double max_speed_of(const LatticeState<Dim, Number>& state, double flow_velocity) {
  double largest = 0;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    largest = std::max(largest, std::sqrt(momentum_squared(state, a, flow_velocity)) / state.particles.mass[a]);
  }
  return largest;
}

// The fluid particle of largest kinetic energy (plain momentum); ties and
// NaN go to the smallest id, whatever the slot order.
template <int Dim, class Number>
std::int64_t most_energetic_particle(const LatticeState<Dim, Number>& state) {
  double largest = -1;
  std::int64_t found = 0;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    const double kinetic = momentum_squared(state, a) / (2.0 * state.particles.mass[a]);
    if (kinetic > largest || (kinetic == largest && state.particles.id[a] < found)) {
      largest = kinetic;
      found = state.particles.id[a];
    }
  }
  return found;
}

// Total fluid momentum per axis: exact integers (lattice units) for the
// lattice, a double sum for the float reference.
template <int Dim, class Number>
std::vector<std::string> total_momentum_of(const LatticeState<Dim, Number>& state) {
  using Traits = NumberTraits<Number>;
  std::vector<std::string> result;
  for (int axis = 0; axis < Dim; ++axis) {
    if constexpr (Traits::is_lattice) {
      boost::multiprecision::cpp_int sum = 0;
      for (std::size_t a = 0; a < state.size(); ++a) {
        if (state.particles.kind[a] != Kind::fluid) continue;
        const int128 wide = Traits::widen(state.particles.momentum[axis][a]);
        boost::multiprecision::cpp_int value = static_cast<std::int64_t>(wide >> 64);
        value <<= 64;
        value += static_cast<std::uint64_t>(wide);
        sum += value;
      }
      result.push_back(sum.str());
    } else {
      double sum = 0;
      for (std::size_t a = 0; a < state.size(); ++a) {
        if (state.particles.kind[a] == Kind::fluid) sum += Traits::to_double(state.particles.momentum[axis][a]);
      }
      std::ostringstream text;
      text.precision(17);
      text << sum;
      result.push_back(text.str());
    }
  }
  return result;
}

// Bounding box of the fluid particles, m, in box coordinates.
template <int Dim, class Number>
std::pair<Vector3, Vector3> fluid_bounds_of(const LatticeState<Dim, Number>& state) {
  Vector3 lower{0, 0, 0}, upper{0, 0, 0};
  bool first = true;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      const double x = state.real_coordinate(a, axis);
      lower[axis] = first ? x : std::min(lower[axis], x);
      upper[axis] = first ? x : std::max(upper[axis], x);
    }
    first = false;
  }
  return {lower, upper};
}

// FNV-1a over (q, p) per axis of every particle in id order (state_hash.hpp),
// open for more state to be mixed in after them.
template <int Dim, class Number>
StateHash hash_positions_and_momenta(LatticeState<Dim, Number>& state) {
  using Traits = NumberTraits<Number>;
  StateHash hash;
  for (std::uint32_t a : state.slots_by_id()) {
    for (int axis = 0; axis < Dim; ++axis) {
      for (const Number* value : {&state.particles.position[axis][a], &state.particles.momentum[axis][a]}) {
        if constexpr (Traits::is_lattice) hash.mix(Traits::widen(*value));
        else hash.mix(*value);
      }
    }
  }
  return hash;
}

// Positions and momenta in id order: the reference a roundtrip compares with.
template <int Dim, class Number>
struct ReferenceState {
  std::array<std::vector<Number>, Dim> position;
  std::array<std::vector<Number>, Dim> momentum;

  void save(LatticeState<Dim, Number>& state) {
    const auto slot = state.slots_by_id();
    for (int axis = 0; axis < Dim; ++axis) {
      position[axis].resize(slot.size());
      momentum[axis].resize(slot.size());
      for (std::size_t id = 0; id < slot.size(); ++id) {
        position[axis][id] = state.particles.position[axis][slot[id]];
        momentum[axis][id] = state.particles.momentum[axis][slot[id]];
      }
    }
  }

  // Particles that differ and the largest difference: lattice units for the
  // lattice (periodic positions by the nearest image), metres for the float
  // reference.
  CompareReport compare(LatticeState<Dim, Number>& state) const {
    using Traits = NumberTraits<Number>;
    CompareReport report;
    const auto slot = state.slots_by_id();
    int128 largest = 0;
    double largest_real = 0;
    for (std::size_t id = 0; id < slot.size(); ++id) {
      bool differs = false;
      for (int axis = 0; axis < Dim; ++axis) {
        const Number& q = state.particles.position[axis][slot[id]];
        const Number& p = state.particles.momentum[axis][slot[id]];
        if constexpr (Traits::is_lattice) {
          int128 dq = Traits::widen(state.geometry.separation(q, position[axis][id], axis));
          if (dq < 0) dq = -dq;
          int128 dp = Traits::widen(p) - Traits::widen(momentum[axis][id]);
          if (dp < 0) dp = -dp;
          largest = std::max(largest, std::max(dq, dp));
          largest_real = std::max(largest_real, static_cast<double>(dq) * state.position_quantum);
          differs |= dq != 0 || dp != 0;
        } else {
          const double dq = std::fabs(Traits::to_double(state.geometry.separation(q, position[axis][id], axis)));
          const double dp = std::fabs(Traits::to_double(p - momentum[axis][id]));
          largest_real = std::max(largest_real, dq);
          differs |= dq != 0 || dp != 0;
        }
      }
      report.particles_differing += differs;
    }
    report.exact = report.particles_differing == 0;
    report.max_position_difference = largest_real;
    if constexpr (Traits::is_lattice) {
      report.max_lattice_difference = decimal(largest);
    } else {
      std::ostringstream text;
      text.precision(6);
      text << largest_real << " m";
      report.max_lattice_difference = text.str();
    }
    return report;
  }
};

} // namespace revsph
