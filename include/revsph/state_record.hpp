// The lattice state to and from a StateRecord (engine.hpp), the id-ordered
// form snapshots hold: the exact integers, and derived fields for viewing.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/forces.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/math.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

namespace revsph {

// The particles' part of the record (the stepper adds its counters): the
// rows of the ids [first, end), the whole state by default (record row i is
// id first + i). The impulses must be valid: the density counts are those
// of the current q.
template <int Dim, class Number>
void export_particles(LatticeState<Dim, Number>& state, const Forces<Dim, Number>& forces, const Scene& scene,
                      StateRecord& record, std::size_t first = 0, std::size_t end = std::size_t(-1)) {
  using Traits = NumberTraits<Number>;
  const auto& particles = state.particles;
  const auto all_slots = state.slots_by_id();
  end = std::min(end, all_slots.size());
  first = std::min(first, end);
  const auto slot = all_slots.subspan(first, end - first);
  const std::size_t count = slot.size();
  record.dimension = Dim;
  record.id.resize(count);
  record.kind.resize(count);
  record.mass.resize(count);
  record.constant.resize(count);
  record.density.resize(count);
  record.pressure.resize(count);
  record.density_is_state = state.continuity;
  for (int axis = 0; axis < Dim; ++axis) {
    record.x[axis].resize(count);
    record.v[axis].resize(count);
    if constexpr (Traits::is_lattice) {
      record.position[axis].resize(count);
      record.momentum[axis].resize(count);
    } else {
      record.position_real[axis].resize(count);
      record.momentum_real[axis].resize(count);
    }
  }
  const bool gas = forces.eos.type != EosType::liquid;
  if (gas) {
    record.temperature.resize(count);
    record.potential_temperature.resize(count);
  }
  // theta = T (p0/P)^(R/cp), cp = R gamma / (gamma - 1); the isothermal gas
  // has no gamma, and takes that of air, 1.4.
  const double gamma = forces.eos.type == EosType::ideal_gas ? forces.eos.gamma : 1.4;
  const double kappa = (gamma - 1.0) / gamma;
  for (std::size_t row = 0; row < count; ++row) {
    const std::uint32_t a = slot[row];
    record.id[row] = particles.id[a];
    record.kind[row] = static_cast<std::uint8_t>(particles.kind[a]);
    record.mass[row] = particles.mass[a];
    record.constant[row] = particles.eos_constant[a];
    const double rho = state.density_of(a);
    record.density[row] = rho;
    record.pressure[row] = forces.pressure_of(state, a, rho);
    if (gas) {
      record.temperature[row] = record.pressure[row] / (rho * scene.gas_constant);
      record.potential_temperature[row] =
          record.temperature[row] * math::power(scene.reference_pressure / record.pressure[row], kappa);
    }
    for (int axis = 0; axis < Dim; ++axis) {
      const Number& q = particles.position[axis][a];
      const Number& p = particles.momentum[axis][a];
      record.x[axis][row] = state.box_lower[axis] + Traits::to_double(q) * state.position_quantum;
      record.v[axis][row] = Traits::to_double(p) * state.momentum_quantum / particles.mass[a];
      if constexpr (Traits::is_lattice) {
        record.position[axis][row] = Traits::widen(q);
        record.momentum[axis][row] = Traits::widen(p);
      } else {
        record.position_real[axis][row] = Traits::to_double(q);
        record.momentum_real[axis][row] = Traits::to_double(p);
      }
    }
  }
}

// Replaces the particles with those of a record of the same scene; throws
// InputError naming what does not match (dimension, width, quanta, count,
// ids and kinds, a position outside the box, a momentum too wide).
template <int Dim, class Number>
void import_particles(LatticeState<Dim, Number>& state, const LatticeChoice& lattice, const StateRecord& record) {
  using Traits = NumberTraits<Number>;
  const std::string where = "restart";
  if (record.dimension != Dim) {
    throw InputError(where + ": dimension " + std::to_string(record.dimension) + " does not match the scene's " + std::to_string(Dim));
  }
  if (record.width != lattice.width) {
    throw InputError(where + ": lattice width " + width_name(record.width) + " does not match the scene's " + width_name(lattice.width));
  }
  if (record.quanta.position_exponent != lattice.quanta.position_exponent ||
      record.quanta.momentum_exponent != lattice.quanta.momentum_exponent) {
    throw InputError(where + ": lattice quanta differ from the scene's");
  }
  if constexpr (std::is_same_v<Number, DoubleDouble>) {
    throw InputError(where + ": double_double states are kept in snapshots to double precision only; run the reference from the scene's start");
  }
  auto& particles = state.particles;
  const std::size_t count = state.size();
  if (record.size() != count) throw InputError(where + ": " + std::to_string(record.size()) + " particles, the scene has " + std::to_string(count));
  for (std::size_t id = 0; id < count; ++id) {
    if (record.id[id] != static_cast<std::int64_t>(id) || record.kind[id] > 1) throw InputError(where + ": particle ids or kinds are not those of the scene");
  }
  for (std::size_t a = 0; a < count; ++a) {
    particles.id[a] = static_cast<std::uint32_t>(a);
    particles.kind[a] = static_cast<Kind>(record.kind[a]);
    for (int axis = 0; axis < Dim; ++axis) {
      if constexpr (Traits::is_lattice) {
        const int128 q = record.position[axis][a];
        const int128 p = record.momentum[axis][a];
        if (q < 0 || q >= Traits::widen(state.geometry.extent[axis])) throw InputError(where + ": particle " + std::to_string(a) + " lies outside the box");
        const double limit = std::ldexp(1.0, Traits::bits - 1);
        if (static_cast<double>(p) >= limit || static_cast<double>(p) <= -limit) throw InputError(where + ": momentum of particle " + std::to_string(a) + " does not fit the lattice");
        particles.position[axis][a] = static_cast<Number>(q);
        particles.momentum[axis][a] = static_cast<Number>(p);
      } else {
        particles.position[axis][a] = record.position_real[axis][a];
        particles.momentum[axis][a] = record.momentum_real[axis][a];
      }
    }
  }
  particles.mass.assign(record.mass);
  particles.eos_constant.assign(record.constant);
  if (state.continuity) {
    // The state's density, in counts: exact, since the record's rho is a
    // count times the quantum.
    for (std::size_t a = 0; a < count; ++a) state.density_count[a] = std::llround(record.density[a] / state.density_quantum);
  }
  state.impulses_valid = false;
}

} // namespace revsph
