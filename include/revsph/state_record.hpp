// The lattice state to and from a StateRecord (engine.hpp), the id-ordered
// form snapshots hold: the exact integers, and derived fields for viewing.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/forces.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/math.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <type_traits>

namespace revsph {

// The particles' part of the record (the stepper adds its counters): the
// rows of the particles in `slot` (record row i is slot[i]'s particle; a
// run of state.slots_by_id(), so the rows are in id order). The impulses
// must be valid: the density counts are those of the current q.
template <int Dim, class Number>
void export_particles(const LatticeState<Dim, Number>& state, const Forces<Dim, Number>& forces, const Scene& scene,
                      std::span<const std::uint32_t> slot, StateRecord& record) {
  using Traits = NumberTraits<Number>;
  const auto& particles = state.particles;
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

// Replaces the particles with those of a record of the same scene, of
// `total` particles: every row, or on a state split between the ranks the
// rows whose last lattice coordinate `keep` accepts (this rank's layers),
// in id order. Returns the rows kept. Every rank checks the whole record,
// so all refuse the same record the same way: InputError naming what does
// not match (dimension, width, quanta, count, ids and kinds, a position
// outside the box, a momentum too wide). Per-particle masses and constants
// are stored once only when the whole record's are all equal, the same
// choice on every rank.
template <int Dim, class Number, class Keep>
std::vector<std::uint32_t> import_particles(LatticeState<Dim, Number>& state, const LatticeChoice& lattice,
                                            const StateRecord& record, std::size_t total, Keep&& keep) {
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
  const std::size_t count = record.size();
  if (count != total) throw InputError(where + ": " + std::to_string(count) + " particles, the scene has " + std::to_string(total));
  for (std::size_t id = 0; id < count; ++id) {
    if (record.id[id] != static_cast<std::int64_t>(id) || record.kind[id] > 1) throw InputError(where + ": particle ids or kinds are not those of the scene");
  }
  if constexpr (Traits::is_lattice) {
    const double limit = std::ldexp(1.0, Traits::bits - 1);
    for (std::size_t a = 0; a < count; ++a) {
      for (int axis = 0; axis < Dim; ++axis) {
        const int128 q = record.position[axis][a];
        const int128 p = record.momentum[axis][a];
        if (q < 0 || q >= Traits::widen(state.geometry.extent[axis])) throw InputError(where + ": particle " + std::to_string(a) + " lies outside the box");
        if (static_cast<double>(p) >= limit || static_cast<double>(p) <= -limit) throw InputError(where + ": momentum of particle " + std::to_string(a) + " does not fit the lattice");
      }
    }
  }
  auto number_of = [&](const auto& lattice_values, const auto& real_values, int axis, std::size_t row) {
    if constexpr (Traits::is_lattice) return static_cast<Number>(lattice_values[axis][row]);
    else return Number(real_values[axis][row]);
  };
  std::vector<std::uint32_t> rows;
  rows.reserve(count);
  for (std::size_t row = 0; row < count; ++row) {
    if (keep(number_of(record.position, record.position_real, Dim - 1, row))) rows.push_back(static_cast<std::uint32_t>(row));
  }
  auto& particles = state.particles;
  const std::size_t kept = rows.size();
  particles.resize(kept);
  state.density_count.resize(kept);
  std::vector<double> mass(kept), constant(kept);
  for (std::size_t a = 0; a < kept; ++a) {
    const std::uint32_t row = rows[a];
    particles.id[a] = row;
    particles.kind[a] = static_cast<Kind>(record.kind[row]);
    for (int axis = 0; axis < Dim; ++axis) {
      particles.position[axis][a] = number_of(record.position, record.position_real, axis, row);
      particles.momentum[axis][a] = number_of(record.momentum, record.momentum_real, axis, row);
    }
    mass[a] = record.mass[row];
    constant[a] = record.constant[row];
    // The continuity density, in counts: exact, since the record's rho is a
    // count times the quantum.
    if (state.continuity) state.density_count[a] = std::llround(record.density[row] / state.density_quantum);
  }
  if (ParticleValues::all_same(record.mass)) particles.mass.assign_uniform(record.mass.front());
  else particles.mass.assign_each(std::move(mass));
  if (ParticleValues::all_same(record.constant)) particles.eos_constant.assign_uniform(record.constant.front());
  else particles.eos_constant.assign_each(std::move(constant));
  state.reserve_buffers(kept);
  state.impulses_valid = false;
  return rows;
}

} // namespace revsph
