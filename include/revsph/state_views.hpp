// The state hashes and the one state comparison, over id-ordered views of
// a state. A view has size(), dimension(), position(axis, id),
// momentum(axis, id) (a lattice number or a float), buffered() (whether
// the state has dissipation buffers) and buffer_x(id), buffer_z(id). The engine's live state, the roundtrip's saved start and a
// snapshot's record are all seen through views, so `run`, `roundtrip`,
// `diff` and the snapshot check hash and compare the same way.
//
// Two hashes: the phase-space hash covers what a step changes (q, p and the
// dissipation buffers); the state hash covers everything the future
// trajectory depends on: the phase-space hash, every per-particle constant,
// the continuity density, the lattice and its quanta, dt, time (signed
// steps) and direction, the conveyed walls' calibration and the scene in
// canonical form. Two states with equal state hashes run on identically.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice.hpp"
#include "revsph/state_hash.hpp"

#include <cmath>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <vector>

namespace revsph {

namespace detail {

template <class Value>
void mix_number(StateHash& hash, const Value& value) {
  using Traits = NumberTraits<Value>;
  if constexpr (Traits::is_lattice) hash.mix(Traits::widen(value));
  else hash.mix(value);
}

// The buffer of `id` on axis x (z: false), or the empty buffer when the view has none.
template <class View>
const InformationBuffer& buffer_at(const View& view, std::size_t id, bool x) {
  static const InformationBuffer empty;
  if (!view.buffered()) return empty;
  return x ? view.buffer_x(id) : view.buffer_z(id);
}

} // namespace detail

// FNV-1a 64 (state_hash.hpp) over (q, p) per axis of every particle in id
// order, then every dissipation buffer in id order, x then z per particle.
template <class View>
std::uint64_t phase_space_hash_of(const View& view) {
  StateHash hash;
  for (std::size_t id = 0; id < view.size(); ++id) {
    for (int axis = 0; axis < view.dimension(); ++axis) {
      detail::mix_number(hash, view.position(axis, id));
      detail::mix_number(hash, view.momentum(axis, id));
    }
  }
  if (view.buffered()) {
    for (std::size_t id = 0; id < view.size(); ++id) {
      view.buffer_x(id).mix_into(hash);
      view.buffer_z(id).mix_into(hash);
    }
  }
  return hash.value();
}

// Particle by particle, two views of the same particles: those whose q or p
// differ, those whose buffers differ (a missing buffer is an empty one),
// those where either does, and the largest difference: lattice units (and
// metres in position) on the lattice, metres for the floats.
// `separation(axis, qa, qb)` is qa - qb (by the nearest image on a periodic
// axis when the caller knows the geometry).
template <class A, class B, class Separation>
CompareReport compare_states(const A& a, const B& b, Separation&& separation, double position_quantum) {
  using Value = std::decay_t<decltype(a.position(0, 0))>;
  using Traits = NumberTraits<Value>;
  CompareReport report;
  int128 largest = 0;
  double largest_real = 0;
  for (std::size_t id = 0; id < a.size(); ++id) {
    bool differs = false;
    for (int axis = 0; axis < a.dimension(); ++axis) {
      const Value& qa = a.position(axis, id);
      const Value& pa = a.momentum(axis, id);
      const Value& qb = b.position(axis, id);
      const Value& pb = b.momentum(axis, id);
      if constexpr (Traits::is_lattice) {
        int128 dq = Traits::widen(separation(axis, qa, qb));
        if (dq < 0) dq = -dq;
        int128 dp = Traits::widen(pa) - Traits::widen(pb);
        if (dp < 0) dp = -dp;
        largest = std::max(largest, std::max(dq, dp));
        largest_real = std::max(largest_real, static_cast<double>(dq) * position_quantum);
        differs |= dq != 0 || dp != 0;
      } else {
        const double dq = std::fabs(Traits::to_double(separation(axis, qa, qb)));
        const double dp = std::fabs(Traits::to_double(pa - pb));
        largest_real = std::max(largest_real, dq);
        differs |= dq != 0 || dp != 0;
      }
    }
    const bool buffers_differ = !(detail::buffer_at(a, id, true) == detail::buffer_at(b, id, true)) ||
                                !(detail::buffer_at(a, id, false) == detail::buffer_at(b, id, false));
    report.particles_differing += differs;
    report.buffers_differing += buffers_differ;
    report.state_differing += differs || buffers_differ;
  }
  report.exact = report.state_differing == 0;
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

// What two records of the same particles differ in besides q, p and the
// buffers (compare_states): the names of the parts of the state hash.
inline std::vector<std::string> other_differing_parts(const StateRecord& a, const StateRecord& b) {
  std::vector<std::string> parts;
  if (a.kind != b.kind) parts.push_back("particle kinds");
  if (a.mass != b.mass) parts.push_back("particle masses");
  if (a.constant != b.constant) parts.push_back("particle EOS constants (reference density or entropy)");
  if (a.density_is_state != b.density_is_state || (a.density_is_state && a.density != b.density)) {
    parts.push_back("continuity density");
  }
  if (a.width != b.width || a.quanta.position_exponent != b.quanta.position_exponent ||
      a.quanta.momentum_exponent != b.quanta.momentum_exponent) {
    parts.push_back("lattice width or quanta");
  }
  if (a.signed_steps != b.signed_steps) parts.push_back("time (signed steps)");
  if (a.direction != b.direction) parts.push_back("direction");
  if (!(a.conveyor == b.conveyor)) parts.push_back("conveyed walls' calibration");
  return parts;
}

// A StateRecord (engine.hpp) as a view: its 128-bit integers (Value int128)
// or its doubles (Value double, the float references).
template <class Value>
struct RecordView {
  const StateRecord& record;

  std::size_t size() const { return record.size(); }
  int dimension() const { return record.dimension; }
  const Value& position(int axis, std::size_t id) const {
    if constexpr (std::is_same_v<Value, double>) return record.position_real[axis][id];
    else return record.position[axis][id];
  }
  const Value& momentum(int axis, std::size_t id) const {
    if constexpr (std::is_same_v<Value, double>) return record.momentum_real[axis][id];
    else return record.momentum[axis][id];
  }
  // A record's buffers are all its particles' or none (snapshot.cpp reads them so).
  bool buffered() const { return !record.sponge_buffer_x.empty(); }
  const InformationBuffer& buffer_x(std::size_t id) const { return record.sponge_buffer_x[id]; }
  const InformationBuffer& buffer_z(std::size_t id) const { return record.sponge_buffer_z[id]; }
};

// Calls visit(RecordView<int128>) for a lattice record, visit(RecordView<double>) for a float one.
template <class Visit>
decltype(auto) with_record_view(const StateRecord& record, Visit&& visit) {
  if (is_floating(record.width)) return visit(RecordView<double>{record});
  return visit(RecordView<int128>{record});
}

// The phase-space hash of a record: the engine's for every width but
// double_double, whose record holds each value rounded to double.
inline std::uint64_t phase_space_hash(const StateRecord& record) {
  return with_record_view(record, [](const auto& view) { return phase_space_hash_of(view); });
}

// The state hash: `phase_space` (the record's phase-space hash, or the live
// engine's for double_double), then what does not change in a step and yet
// decides the steps to come. Left out: the count of steps done in either
// direction, the damped particle-steps and the energy check's reference,
// which record the run's history and decide nothing of its trajectory.
// `parts` is a record (RecordParts) or the live state seen in id order,
// with the same values either way: dimension(), width(), quanta(),
// signed_steps(), direction(), size(), and per id id(id), kind(id), mass(id),
// constant(id), density(id) (the continuity density when
// density_is_state()), and conveyor().
template <class Parts>
std::uint64_t state_hash_of_parts(const Parts& parts, std::uint64_t phase_space, double dt,
                                  std::string_view canonical_scene) {
  StateHash hash;
  hash.mix_text("revsph state hash 1");
  hash.mix_integer(static_cast<std::int64_t>(phase_space));
  hash.mix_integer(parts.dimension());
  hash.mix_text(width_name(parts.width()));
  hash.mix_integer(parts.quanta().position_exponent);
  hash.mix_integer(parts.quanta().momentum_exponent);
  hash.mix(dt);
  hash.mix_integer(parts.signed_steps());
  hash.mix_integer(parts.direction());
  const std::size_t count = parts.size();
  hash.mix_integer(static_cast<std::int64_t>(count));
  for (std::size_t id = 0; id < count; ++id) {
    hash.mix_integer(parts.id(id));
    hash.mix_integer(parts.kind(id));
    hash.mix(parts.mass(id));
    hash.mix(parts.constant(id));
  }
  hash.mix_integer(parts.density_is_state());
  if (parts.density_is_state()) {
    for (std::size_t id = 0; id < count; ++id) hash.mix(parts.density(id));
  }
  const ConveyorTable& conveyor = parts.conveyor();
  hash.mix(conveyor.spacing);
  hash.mix_integer(static_cast<std::int64_t>(conveyor.columns));
  for (std::uint32_t row : conveyor.row_of) hash.mix_integer(row);
  for (std::uint32_t column : conveyor.column_of) hash.mix_integer(column);
  for (double mass : conveyor.mass) hash.mix(mass);
  for (double constant : conveyor.constant) hash.mix(constant);
  hash.mix_text(canonical_scene);
  return hash.value();
}

// A StateRecord as the parts of the state hash.
struct RecordParts {
  const StateRecord& record;
  int dimension() const { return record.dimension; }
  Width width() const { return record.width; }
  const Quanta& quanta() const { return record.quanta; }
  long long signed_steps() const { return record.signed_steps; }
  int direction() const { return record.direction; }
  std::size_t size() const { return record.size(); }
  std::int64_t id(std::size_t i) const { return record.id[i]; }
  std::uint8_t kind(std::size_t id) const { return record.kind[id]; }
  double mass(std::size_t id) const { return record.mass[id]; }
  double constant(std::size_t id) const { return record.constant[id]; }
  bool density_is_state() const { return record.density_is_state; }
  double density(std::size_t id) const { return record.density[id]; }
  const ConveyorTable& conveyor() const { return record.conveyor; }
};

inline std::uint64_t state_hash_of(const StateRecord& record, std::uint64_t phase_space, double dt,
                                   std::string_view canonical_scene) {
  return state_hash_of_parts(RecordParts{record}, phase_space, dt, canonical_scene);
}

} // namespace revsph
