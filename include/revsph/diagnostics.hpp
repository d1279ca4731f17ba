// Read-only views of a lattice state: energy, speeds, total momentum, the
// bounding box of the fluid, and the live state as a view for the state
// hash and the comparison (state_views.hpp). None of them changes a bit of
// the state; the view uses the id -> slot table, which lives in the
// pressure factors' storage (lattice_state.hpp), hence its non-const state.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/exact_sum.hpp"
#include "revsph/forces.hpp"
#include "revsph/ranks.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/state_views.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

// |p|^2 of fluid slot a in (kg m/s)^2, relative to a background flow U (or
// U(z)) along x (none: the plain momentum). The drift's speed check, max_speed and the
// stop's "most energetic particle" all read it.
template <int Dim, class Number>
double momentum_squared(const LatticeState<Dim, Number>& state, std::size_t a, const BackgroundFlow& flow = {}) {
  using Traits = NumberTraits<Number>;
  double p2 = 0;
  for (int axis = 0; axis < Dim; ++axis) {
    double p = Traits::to_double(state.particles.momentum[axis][a]) * state.momentum_quantum;
    if (axis == 0 && flow.active()) p -= state.particles.mass[a] * flow.at_particle<Dim>(state, a);
    p2 += p * p;
  }
  return p2;
}

// The energies as order-independent sums (exact_sum.hpp), so the report
// and the energy check have the same bits however the particles are
// ordered or split; `over_ranks`: this rank's particles are its share of
// the state, and the sums are taken over all ranks.
template <int Dim, class Number>
EnergyReport energy_of(const LatticeState<Dim, Number>& state, const Forces<Dim, Number>& forces, bool over_ranks = false) {
  using Traits = NumberTraits<Number>;
  ExactSum kinetic, internal_fluid, gravitational, wall, background;
  const auto& particles = state.particles;
  for (std::size_t a = 0; a < particles.size(); ++a) {
    const double mass = particles.mass[a];
    const double rho = state.density_of(a);
    double internal = mass * forces.eos.internal_energy(rho, particles.eos_constant[a]);
    if (particles.kind[a] == Kind::wall && forces.eos.type == EosType::liquid && rho < particles.eos_constant[a]) internal = 0;
    if (forces.background.active()) background.add(forces.background.energy(mass, state.real_coordinate(a, Dim - 1), rho));
    if (particles.kind[a] == Kind::wall) {
      wall.add(internal);
      continue;
    }
    internal_fluid.add(internal);
    for (int axis = 0; axis < Dim; ++axis) {
      const double x = Traits::to_double(particles.position[axis][a]) * state.position_quantum;
      gravitational.add(-(mass * forces.gravity[axis] * x));
    }
    kinetic.add(momentum_squared(state, a) / (2.0 * mass));
  }
  EnergyReport report;
  for (auto [sum, value] : {std::pair{&kinetic, &report.kinetic}, std::pair{&internal_fluid, &report.internal},
                            std::pair{&gravitational, &report.gravitational}, std::pair{&wall, &report.wall},
                            std::pair{&background, &report.background}}) {
    if (over_ranks) ranks::sum(*sum);
    *value = sum->value();
  }
  return report;
}

// Total mass of the fluid particles, kg (per metre of depth in 2D).
template <int Dim, class Number>
double fluid_mass_of(const LatticeState<Dim, Number>& state, bool over_ranks = false) {
  ExactSum mass;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] == Kind::fluid) mass.add(state.particles.mass[a]);
  }
  if (over_ranks) ranks::sum(mass);
  return mass.value();
}

// Largest fluid speed relative to the background flow, m/s.
template <int Dim, class Number>
double max_speed_of(const LatticeState<Dim, Number>& state, const BackgroundFlow& flow) {
  double largest = 0;
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    largest = std::max(largest, std::sqrt(momentum_squared(state, a, flow)) / state.particles.mass[a]);
  }
  return largest;
}

// The fluid particle of largest kinetic energy (plain momentum); ties and
// NaN go to the smallest id, whatever the slot order; `over_ranks`: of all
// ranks' shares.
template <int Dim, class Number>
std::int64_t most_energetic_particle(const LatticeState<Dim, Number>& state, bool over_ranks = false) {
  double largest = -1;
  std::int64_t found = 0;
  auto consider = [&](double kinetic, std::int64_t id) {
    if (kinetic > largest || (kinetic == largest && id < found)) {
      largest = kinetic;
      found = id;
    }
  };
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    consider(momentum_squared(state, a) / (2.0 * state.particles.mass[a]), state.particles.id[a]);
  }
  if (over_ranks) {
    struct Candidate {
      double kinetic;
      std::int64_t id;
    } mine{largest, found};
    std::vector<std::byte> all;
    ranks::gather_all_bytes(&mine, sizeof mine, all);
    largest = -1;
    found = 0;
    for (std::size_t at = 0; at + sizeof(Candidate) <= all.size(); at += sizeof(Candidate)) {
      Candidate candidate;
      std::memcpy(&candidate, all.data() + at, sizeof candidate);
      if (candidate.kinetic >= 0) consider(candidate.kinetic, candidate.id);
    }
  }
  return found;
}

// Total fluid momentum per axis: exact integers (lattice units) for the
// lattice, a double sum for the float reference (one rank only);
// `over_ranks`: of all ranks' shares.
template <int Dim, class Number>
std::vector<std::string> total_momentum_of(const LatticeState<Dim, Number>& state, bool over_ranks = false) {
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
      if (over_ranks) {
        // The ranks' sums as decimal text, one after another, each ended by a NUL.
        const std::string mine = sum.str();
        std::vector<std::byte> all;
        ranks::gather_all_bytes(mine.c_str(), mine.size() + 1, all);
        sum = 0;
        const char* text = reinterpret_cast<const char*>(all.data());
        for (std::size_t at = 0; at < all.size();) {
          const std::string part(text + at);
          sum += boost::multiprecision::cpp_int(part);
          at += part.size() + 1;
        }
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

// Bounding box of the fluid particles, m, in box coordinates (zero when
// there are none); `over_ranks`: of all ranks' shares.
template <int Dim, class Number>
std::pair<Vector3, Vector3> fluid_bounds_of(const LatticeState<Dim, Number>& state, bool over_ranks = false) {
  const double none = std::numeric_limits<double>::infinity();
  Vector3 lower{none, none, none}, upper{-none, -none, -none};
  for (std::size_t a = 0; a < state.size(); ++a) {
    if (state.particles.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      const double x = state.real_coordinate(a, axis);
      lower[axis] = std::min(lower[axis], x);
      upper[axis] = std::max(upper[axis], x);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (over_ranks) {
      lower[axis] = -ranks::largest(-lower[axis]);
      upper[axis] = ranks::largest(upper[axis]);
    }
    if (axis >= Dim || lower[axis] == none) lower[axis] = upper[axis] = 0;
  }
  return {lower, upper};
}

// The live state as an id-ordered view (state_views.hpp), with the
// dissipation buffers it carries. The id -> slot table it reads is valid
// until the next force evaluation.
template <int Dim, class Number>
struct LatticeView {
  const LatticeState<Dim, Number>& state;
  std::span<const std::uint32_t> slot;

  std::size_t size() const { return slot.size(); }
  static constexpr int dimension() { return Dim; }
  const Number& position(int axis, std::size_t id) const { return state.particles.position[axis][slot[id]]; }
  const Number& momentum(int axis, std::size_t id) const { return state.particles.momentum[axis][slot[id]]; }
  bool buffered() const { return state.buffered; }
  const InformationBuffer& buffer_x(std::size_t id) const { return state.buffer_x[slot[id]]; }
  const InformationBuffer& buffer_z(std::size_t id) const { return state.buffer_z[slot[id]]; }
};

// The live state as the parts of the state hash (state_hash_of_parts), in
// id order: the values export_state writes into a record, read in place so
// the hash needs no copy of the state.
template <int Dim, class Number>
struct LiveParts {
  const LatticeState<Dim, Number>& state;
  std::span<const std::uint32_t> slot;
  Width lattice_width;
  const Quanta& lattice_quanta;
  long long signed_step_count;
  int step_direction;
  const ConveyorTable& walls;

  static constexpr int dimension() { return Dim; }
  Width width() const { return lattice_width; }
  const Quanta& quanta() const { return lattice_quanta; }
  long long signed_steps() const { return signed_step_count; }
  int direction() const { return step_direction; }
  std::size_t size() const { return slot.size(); }
  std::int64_t id(std::size_t i) const { return state.particles.id[slot[i]]; }
  std::uint8_t kind(std::size_t i) const { return static_cast<std::uint8_t>(state.particles.kind[slot[i]]); }
  double mass(std::size_t i) const { return state.particles.mass[slot[i]]; }
  double constant(std::size_t i) const { return state.particles.eos_constant[slot[i]]; }
  bool density_is_state() const { return state.continuity; }
  double density(std::size_t i) const { return state.density_of(slot[i]); }
  const ConveyorTable& conveyor() const { return walls; }
};

template <int Dim, class Number>
LatticeView<Dim, Number> view_of(LatticeState<Dim, Number>& state) {
  return {state, state.slots_by_id()};
}

// Positions, momenta and buffers in id order: the start a roundtrip
// compares with, itself a view.
template <int Dim, class Number>
struct ReferenceState {
  std::array<std::vector<Number>, Dim> positions;
  std::array<std::vector<Number>, Dim> momenta;
  std::vector<InformationBuffer> x_buffers, z_buffers;

  void save(const LatticeView<Dim, Number>& view) {
    for (int axis = 0; axis < Dim; ++axis) {
      positions[axis].resize(view.size());
      momenta[axis].resize(view.size());
      for (std::size_t id = 0; id < view.size(); ++id) {
        positions[axis][id] = view.position(axis, id);
        momenta[axis][id] = view.momentum(axis, id);
      }
    }
    x_buffers.clear();
    z_buffers.clear();
    if (view.buffered()) {
      x_buffers.reserve(view.size());
      z_buffers.reserve(view.size());
      for (std::size_t id = 0; id < view.size(); ++id) {
        x_buffers.push_back(view.buffer_x(id));
        z_buffers.push_back(view.buffer_z(id));
      }
    }
  }

  std::size_t size() const { return positions[0].size(); }
  static constexpr int dimension() { return Dim; }
  const Number& position(int axis, std::size_t id) const { return positions[axis][id]; }
  const Number& momentum(int axis, std::size_t id) const { return momenta[axis][id]; }
  bool buffered() const { return !x_buffers.empty(); }
  const InformationBuffer& buffer_x(std::size_t id) const { return x_buffers[id]; }
  const InformationBuffer& buffer_z(std::size_t id) const { return z_buffers[id]; }
};

// The live state against a saved one (compare_states), periodic positions
// by the nearest image.
template <int Dim, class Number>
CompareReport compare_to(const LatticeView<Dim, Number>& view, const ReferenceState<Dim, Number>& reference) {
  const auto& geometry = view.state.geometry;
  return compare_states(
      view, reference, [&](int axis, const Number& q, const Number& r) { return geometry.separation(q, r, axis); },
      view.state.position_quantum);
}

} // namespace revsph
