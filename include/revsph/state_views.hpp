// The one state hash and the one state comparison, over id-ordered views of
// a state. A view has size(), dimension(), position(axis, id),
// momentum(axis, id) (a lattice number or a float) and buffers_x(),
// buffers_z() (the dissipation buffers by id; empty when the state has
// none). The engine's live state, the roundtrip's saved start and a
// snapshot's record are all seen through views, so `run`, `roundtrip`,
// `diff` and the snapshot check hash and compare the same way.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice.hpp"
#include "revsph/state_hash.hpp"

#include <cmath>
#include <sstream>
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

// The buffer of `id`, or the empty buffer when the view holds fewer.
inline const InformationBuffer& buffer_at(const std::vector<InformationBuffer>& buffers, std::size_t id) {
  static const InformationBuffer empty;
  return id < buffers.size() ? buffers[id] : empty;
}

} // namespace detail

// FNV-1a 64 (state_hash.hpp) over (q, p) per axis of every particle in id
// order, then every dissipation buffer in id order, x then z per particle.
template <class View>
std::uint64_t hash_of(const View& view) {
  StateHash hash;
  for (std::size_t id = 0; id < view.size(); ++id) {
    for (int axis = 0; axis < view.dimension(); ++axis) {
      detail::mix_number(hash, view.position(axis, id));
      detail::mix_number(hash, view.momentum(axis, id));
    }
  }
  const std::vector<InformationBuffer>& x = view.buffers_x();
  const std::vector<InformationBuffer>& z = view.buffers_z();
  for (std::size_t id = 0; id < x.size(); ++id) {
    x[id].mix_into(hash);
    z[id].mix_into(hash);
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
    const bool buffers_differ = !(detail::buffer_at(a.buffers_x(), id) == detail::buffer_at(b.buffers_x(), id)) ||
                                !(detail::buffer_at(a.buffers_z(), id) == detail::buffer_at(b.buffers_z(), id));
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
  const std::vector<InformationBuffer>& buffers_x() const { return record.sponge_buffer_x; }
  const std::vector<InformationBuffer>& buffers_z() const { return record.sponge_buffer_z; }
};

// Calls visit(RecordView<int128>) for a lattice record, visit(RecordView<double>) for a float one.
template <class Visit>
decltype(auto) with_record_view(const StateRecord& record, Visit&& visit) {
  if (is_floating(record.width)) return visit(RecordView<double>{record});
  return visit(RecordView<int128>{record});
}

// The hash of a record: the engine's state hash for every width but
// double_double, whose record holds each value rounded to double.
inline std::uint64_t hash_state(const StateRecord& record) {
  return with_record_view(record, [](const auto& view) { return hash_of(view); });
}

} // namespace revsph
