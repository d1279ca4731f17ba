// The state split between the MPI ranks: each rank owns the particles in
// its slab of whole cell layers along the last axis and holds only those,
// plus, during a force evaluation, copies (ghosts) of the layer just above
// its slab. Ownership is an exact integer test: the layer of a particle is
// floor(q K / extent) of its lattice coordinate (cells.hpp).
//
// A force evaluation on a split state:
//   exchange   particles that the drift took out of the slab go to the
//              neighbouring owner with every per-particle value (their
//              dissipation buffers included); then each rank sends a copy
//              of its lowest layer to the rank below, its ghost layer;
//   sort       by cell, ghosts included (one contiguous run of slots: the
//              layer above the slab, or layer 0 across a periodic seam);
//   pairs      each rank visits the pairs of its own cells, as the ranks of
//              a replicated state do, so every pair is visited once, by the
//              owner of its lower cell; the shares that land on ghosts are
//              sent back and added, in integers, to their owners' (the
//              density counts, then the impulses), and the owners' full
//              density counts are copied to the ghosts in between;
//   drop       the ghosts are removed before the kick.
// Both ends of a halo message see the same particles in the same order:
// the sender packs its lowest layer in slot order, the receiver appends
// them in that order, and both sort stably by the same cells. Integer sums
// do not depend on the order or the split, so the state has the same bits
// for any rank count.
#pragma once

#include "revsph/failure.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/ranks.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace revsph {

namespace slab_detail {

struct Writer {
  std::vector<std::byte>& out;
  template <class T>
  void put(const T& value) {
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &value, sizeof(T));
  }
  void put_buffer(const InformationBuffer& buffer) {
    const std::vector<std::uint8_t> bytes = buffer.to_bytes();
    put(static_cast<std::uint32_t>(bytes.size()));
    const std::size_t at = out.size();
    out.resize(at + bytes.size());
    if (!bytes.empty()) std::memcpy(out.data() + at, bytes.data(), bytes.size());
  }
};

struct Reader {
  const std::byte* at;
  const std::byte* end;
  template <class T>
  T get() {
    if (static_cast<std::size_t>(end - at) < sizeof(T)) throw std::logic_error("rank exchange: a message ends early");
    T value;
    std::memcpy(&value, at, sizeof(T));
    at += sizeof(T);
    return value;
  }
  InformationBuffer get_buffer() {
    const auto length = get<std::uint32_t>();
    if (static_cast<std::size_t>(end - at) < length) throw std::logic_error("rank exchange: a message ends early");
    const auto* first = reinterpret_cast<const std::uint8_t*>(at);
    at += length;
    return InformationBuffer::from_bytes({first, length});
  }
  bool done() const { return at == end; }
};

} // namespace slab_detail

template <int Dim, class Number>
class Slabs {
  using State = LatticeState<Dim, Number>;
  using Traits = NumberTraits<Number>;

public:
  using Impulses = std::array<Number*, Dim>;
  // The widths whose sums over the ranks are exact (the others run on one rank).
  static constexpr bool supported = std::is_same_v<Number, std::int64_t> || std::is_same_v<Number, int128>;

  // Whether a particle at last lattice coordinate `height` belongs to this rank's slab.
  bool owns(const State& state, const Number& height) const {
    const std::int64_t layer = state.grid.index_along(Dim - 1, height);
    return layer >= first_layer_ && layer < end_layer_;
  }

  // Whether the state can be split over `ranks` ranks: at least one layer a rank.
  static bool fits(const State& state, int ranks) { return state.grid.count[Dim - 1] >= ranks; }

  // Whole (every rank holds every particle, the same bits, after a gather
  // onto every rank) to split again: each rank keeps the particles of its
  // layers (the division of start_split), in slot order, with their
  // impulses when those are valid. It changes no bit, only who holds what.
  void split_state(State& state, Impulses impulses, long long& damped_steps) {
    if (bounds_.empty()) throw std::logic_error("rank exchange: a split without the division of the setup");
    take_layers(state);
    keep_.resize(state.size());
    for (std::size_t a = 0; a < state.size(); ++a) {
      const std::int64_t layer = layer_of(state, a);
      keep_[a] = layer >= first_layer_ && layer < end_layer_;
    }
    compact(state, state.impulses_valid ? &impulses : nullptr);
    if (!ranks::root()) damped_steps = 0;
    mark_split(state);
  }

  // A state built split (each rank generated the particles of its layers,
  // `bounds` being the ranks' first layers and the layer count last).
  void start_split(State& state, std::vector<std::int64_t> bounds) {
    bounds_ = std::move(bounds);
    take_layers(state);
    mark_split(state);
  }

  // Split to whole, on every rank or on rank 0 alone: the rank that
  // receives gets every particle, in id order, with its impulses when they
  // are valid (returned, laid out for the whole state), its buffers and the
  // sum of the ranks' damped particle-steps. On rank 0 alone, the other
  // ranks keep their slabs as they are and send them in pieces, which rank
  // 0 places as they come, and `split_again` gives rank 0 its own slab and
  // damped steps back.
  Impulses gather_state(State& state, Impulses impulses, long long& damped_steps, std::size_t total, bool every_rank) {
    drop_ghosts(state, impulses);
    const bool with_impulses = state.impulses_valid;
    const std::vector<std::int64_t> damped = ranks::gather_all(damped_steps);
    auto pack = [&](std::size_t first, std::size_t end) {
      out_.clear();
      out_.reserve((end - first) * (whole_record_bytes(state) + (with_impulses ? Dim * sizeof(Number) : 0)));
      slab_detail::Writer writer{out_};
      for (std::size_t a = first; a < end; ++a) {
        pack_whole(writer, state, a);
        if (with_impulses) {
          for (int axis = 0; axis < Dim; ++axis) writer.put(impulses[axis][a]);
        }
      }
    };
    if (!every_rank && !ranks::root()) {
      for (std::size_t first = 0; first < state.size(); first += piece_particles) {
        pack(first, std::min(state.size(), first + piece_particles));
        ranks::send_to_root(out_.data(), out_.size());
      }
      ranks::send_to_root(nullptr, 0); // the end of this rank's pieces
      return impulses;
    }
    pack(0, state.size()); // this rank's own, before the whole state overwrites them
    if (every_rank) ranks::gather_all_bytes(out_.data(), out_.size(), received_);
    else std::swap(out_, received_);
    own_damped_steps_ = damped_steps;
    resize(state, total);
    state.reserve_buffers(total, true); // the impulses travel in the messages
    Impulses whole{};
    Number* base = reinterpret_cast<Number*>(state.impulse_storage.get());
    for (int axis = 0; axis < Dim; ++axis) whole[axis] = base + axis * total;
    std::size_t placed = 0;
    auto place = [&](const std::vector<std::byte>& bytes) {
      slab_detail::Reader reader{bytes.data(), bytes.data() + bytes.size()};
      while (!reader.done()) {
        const std::size_t slot = unpack_whole(reader, state, [&](std::uint32_t id) {
          if (id >= total) throw std::logic_error("rank exchange: a particle id beyond the whole state");
          return static_cast<std::size_t>(id);
        });
        if (with_impulses) {
          for (int axis = 0; axis < Dim; ++axis) whole[axis][slot] = reader.get<Number>();
        }
        ++placed;
      }
    };
    place(received_);
    if (!every_rank) {
      for (int from = 1; from < ranks::count(); ++from) {
        for (ranks::receive_from(from, received_); !received_.empty(); ranks::receive_from(from, received_)) place(received_);
      }
    }
    if (placed != total) throw std::logic_error("rank exchange: the ranks' particles do not make the whole state");
    damped_steps = 0;
    for (std::int64_t part : damped) damped_steps += part;
    state.ownership.split = false;
    if (every_rank) ranks::set_state_split(false);
    return whole;
  }

  // After a gather to rank 0 alone, on rank 0: its own slab again, as
  // before the gather (local: the other ranks kept theirs).
  void split_again(State& state, Impulses impulses, long long& damped_steps) {
    split_state(state, impulses, damped_steps);
    damped_steps = own_damped_steps_;
    received_.clear();
    received_.shrink_to_fit();
  }

  // Before the sort of a force evaluation on a split state: the particles
  // that left the slab go to their owner, then the ghost layer comes from
  // the rank above. A particle that crossed more than a neighbour's slab in
  // one drift stops the run (with every particle where the drift put it).
  void exchange(State& state, Impulses& impulses, FailureSlot& failure, long long step) {
    drop_ghosts(state, impulses);
    const std::size_t count = state.size();
    destination_.resize(count);
    layer_.resize(count);
    for (std::size_t a = 0; a < count; ++a) {
      const std::int64_t layer = layer_of(state, a);
      layer_[a] = layer;
      std::uint8_t where = stay;
      if (layer < first_layer_ || layer >= end_layer_) {
        const int owner = owner_of(layer);
        if (owner == above_) where = up;
        else if (owner == below_) where = down;
        else failure.record(state.particles.id[a], "particle crossed a rank's whole slab in one step");
      }
      destination_[a] = where;
    }
    failure.raise_if_failed(step); // agreed: every rank stops before anything moves
    up_.clear();
    down_.clear();
    slab_detail::Writer to_above{up_}, to_below{down_};
    keep_.resize(count);
    for (std::size_t a = 0; a < count; ++a) {
      keep_[a] = destination_[a] == stay;
      if (destination_[a] == up) pack_whole(to_above, state, a);
      else if (destination_[a] == down) pack_whole(to_below, state, a);
      if (!keep_[a]) {
        ++migrated_;
        // Out of the last rank's top layer into layer 0, or the other way.
        const std::int64_t layer = layer_[a];
        if ((layer == 0 && end_layer_ == state.grid.count[Dim - 1]) || (first_layer_ == 0 && layer == state.grid.count[Dim - 1] - 1)) {
          ++migrated_across_seam_;
        }
      }
    }
    compact(state, nullptr);
    ranks::send_receive(above_, up_.data(), up_.size(), below_, received_);
    append_whole(state);
    ranks::send_receive(below_, down_.data(), down_.size(), above_, received_);
    append_whole(state);
    // The ghost layer: this rank's lowest layer, in slot order, to the rank below.
    out_.clear();
    slab_detail::Writer ghosts{out_};
    sent_ = 0;
    if (below_ >= 0) {
      for (std::size_t a = 0; a < state.size(); ++a) {
        if (layer_of(state, a) != first_layer_) continue;
        pack_ghost(ghosts, state, a);
        ++sent_;
      }
    }
    ranks::send_receive(below_, out_.data(), out_.size(), above_, received_);
    ghost_first_ = state.size();
    slab_detail::Reader reader{received_.data(), received_.data() + received_.size()};
    while (!reader.done()) unpack_ghost(reader, state);
    ghost_end_ = state.size();
    state.reserve_buffers(state.size()); // the impulses are about to be recomputed
  }

  // After the sort: where the ghosts and this rank's lowest layer stand.
  void locate(const State& state) {
    const auto& grid = state.grid;
    const std::int64_t per_layer = grid.cells_per_layer();
    const std::size_t ghosts = ghost_end_ - ghost_first_;
    ghost_first_ = ghost_end_ = 0;
    if (above_ >= 0 && ghosts > 0) {
      const std::int64_t layer = end_layer_ % grid.count[Dim - 1];
      ghost_first_ = grid.start[layer * per_layer];
      ghost_end_ = grid.start[(layer + 1) * per_layer];
    }
    lowest_first_ = grid.start[first_layer_ * per_layer];
    lowest_end_ = below_ >= 0 ? grid.start[(first_layer_ + 1) * per_layer] : lowest_first_;
    // The ghosts are one run of slots at the end, or at the front (layer 0,
    // across a periodic seam).
    if (ghost_end_ - ghost_first_ != ghosts || lowest_end_ - lowest_first_ != sent_ ||
        (ghosts > 0 && ghost_first_ != 0 && ghost_end_ != state.size())) {
      throw std::logic_error("rank exchange: the ghost layer is not where the sort should have put it");
    }
    owned_first_ = ghosts > 0 && ghost_first_ == 0 ? ghost_end_ : 0;
    owned_end_ = ghosts > 0 && ghost_first_ != 0 ? ghost_first_ : state.size();
  }

  // The shares the pairs added to ghosts, added to their owners' values,
  // every array of `arrays` in one message (a sum that leaves the type's
  // range is recorded as a failure of `cause` at that particle); then the
  // ghosts hold junk until copied.
  template <class Integer, std::size_t Arrays>
  void sum_into_owners(const State& state, const std::array<Integer*, Arrays>& arrays, FailureSlot& failure,
                       const char* cause) {
    const std::size_t ghosts = ghost_end_ - ghost_first_, lowest = lowest_end_ - lowest_first_;
    out_.resize(Arrays * ghosts * sizeof(Integer));
    for (std::size_t k = 0; k < Arrays; ++k) {
      if (ghosts > 0) std::memcpy(out_.data() + k * ghosts * sizeof(Integer), arrays[k] + ghost_first_, ghosts * sizeof(Integer));
    }
    received_.resize(Arrays * lowest * sizeof(Integer));
    ranks::send_receive_known(above_, out_.data(), out_.size(), below_, received_.data(), received_.size());
    for (std::size_t k = 0; k < Arrays; ++k) {
      for (std::size_t i = 0; i < lowest; ++i) {
        Integer share;
        std::memcpy(&share, received_.data() + (k * lowest + i) * sizeof(Integer), sizeof(Integer));
        Integer& value = arrays[k][lowest_first_ + i];
        Integer sum;
        if (__builtin_add_overflow(value, share, &sum)) failure.record(state.particles.id[lowest_first_ + i], cause);
        else value = sum;
      }
    }
  }

  // The owners' values of the lowest layer copied into the ghosts of the rank below.
  template <class T>
  void copy_to_ghosts(T* values) {
    ranks::send_receive_known(below_, values + lowest_first_, (lowest_end_ - lowest_first_) * sizeof(T), above_,
                              values + ghost_first_, (ghost_end_ - ghost_first_) * sizeof(T));
  }

  // This rank's own slots after the sort (the ghosts are the rest).
  std::size_t owned_first() const { return owned_first_; }
  std::size_t owned_end() const { return owned_end_; }

  // Removes the ghosts (a run at the end, or at the front across a
  // periodic seam, whose removal shifts the impulses' slots with the rest).
  void drop_ghosts(State& state, Impulses& impulses) {
    if (ghost_end_ == ghost_first_) return;
    const std::size_t first = ghost_first_, end = ghost_end_;
    ghost_first_ = ghost_end_ = 0;
    for_each_array(state, [&](auto& values) { values.erase(values.begin() + first, values.begin() + end); });
    if (first == 0) {
      for (int axis = 0; axis < Dim; ++axis) {
        if (impulses[axis]) impulses[axis] += end;
      }
    }
  }

  // Particles this rank has sent to their new owner since the engine was
  // made, and those of them that crossed the periodic seam of the last axis.
  std::int64_t migrated() const { return migrated_; }
  std::int64_t migrated_across_seam() const { return migrated_across_seam_; }


private:
  static constexpr std::uint8_t stay = 0, up = 1, down = 2;
  // The particles of one piece of a gather to rank 0 (a few MB).
  static constexpr std::size_t piece_particles = std::size_t(1) << 16;

  // The bytes of pack_whole's record without the dissipation buffers.
  static std::size_t whole_record_bytes(const State& state) {
    const auto& particles = state.particles;
    return sizeof(std::uint32_t) + sizeof(Kind) + 2 * Dim * sizeof(Number) + (particles.mass.uniform() ? 0 : sizeof(double)) +
           (particles.eos_constant.uniform() ? 0 : sizeof(double)) + sizeof(std::int64_t);
  }

  // This rank's layers and neighbours from bounds_.
  void take_layers(const State& state) {
    const int rank = ranks::rank(), count = ranks::count();
    const std::int64_t layers = state.grid.count[Dim - 1];
    first_layer_ = bounds_[rank];
    end_layer_ = bounds_[rank + 1];
    const bool periodic = state.geometry.periodic[Dim - 1];
    below_ = first_layer_ > 0 ? rank - 1 : (periodic ? count - 1 : -1);
    above_ = end_layer_ < layers ? rank + 1 : (periodic ? 0 : -1);
  }
  void mark_split(State& state) {
    state.ownership = {true, first_layer_, end_layer_};
    ghost_first_ = ghost_end_ = 0;
    ranks::set_state_split(true);
  }

  static std::int64_t layer_of(const State& state, std::size_t a) {
    return state.grid.index_along(Dim - 1, state.particles.position[Dim - 1][a]);
  }
  int owner_of(std::int64_t layer) const {
    return static_cast<int>(std::upper_bound(bounds_.begin(), bounds_.end(), layer) - bounds_.begin()) - 1;
  }

  // Every per-particle array of the state: positions, momenta, kinds, ids,
  // the per-particle masses and constants (when not uniform), the density
  // counts and the dissipation buffers (when held).
  template <class Body>
  static void for_each_array(State& state, Body&& body) {
    auto& particles = state.particles;
    for (int axis = 0; axis < Dim; ++axis) {
      body(particles.position[axis]);
      body(particles.momentum[axis]);
    }
    body(particles.kind);
    body(particles.id);
    if (!particles.mass.uniform()) body(particles.mass.values);
    if (!particles.eos_constant.uniform()) body(particles.eos_constant.values);
    body(state.density_count);
    if (state.buffered) {
      body(state.buffer_x);
      body(state.buffer_z);
    }
  }

  static void resize(State& state, std::size_t count) {
    for_each_array(state, [&](auto& values) { values.resize(count); });
  }

  // Keeps the slots with keep_[a], in order (and their impulses, in place).
  void compact(State& state, Impulses* impulses) {
    const std::size_t count = state.size();
    std::size_t kept = 0;
    for (std::size_t a = 0; a < count; ++a) {
      if (!keep_[a]) continue;
      if (kept != a) {
        for_each_array(state, [&](auto& values) { values[kept] = std::move(values[a]); });
        if (impulses) {
          for (int axis = 0; axis < Dim; ++axis) (*impulses)[axis][kept] = (*impulses)[axis][a];
        }
      }
      ++kept;
    }
    resize(state, kept);
  }

  // A particle with everything it carries.
  void pack_whole(slab_detail::Writer& writer, const State& state, std::size_t a) const {
    const auto& particles = state.particles;
    writer.put(particles.id[a]);
    writer.put(particles.kind[a]);
    for (int axis = 0; axis < Dim; ++axis) writer.put(particles.position[axis][a]);
    for (int axis = 0; axis < Dim; ++axis) writer.put(particles.momentum[axis][a]);
    if (!particles.mass.uniform()) writer.put(particles.mass.values[a]);
    if (!particles.eos_constant.uniform()) writer.put(particles.eos_constant.values[a]);
    writer.put(state.density_count[a]);
    if (state.buffered) {
      writer.put_buffer(state.buffer_x[a]);
      writer.put_buffer(state.buffer_z[a]);
    }
  }
  // Into the slot `slot_for(id)` names (which must exist); returns it.
  template <class SlotFor>
  std::size_t unpack_whole(slab_detail::Reader& reader, State& state, SlotFor&& slot_for) {
    auto& particles = state.particles;
    const auto id = reader.get<std::uint32_t>();
    const std::size_t slot = slot_for(id);
    particles.id[slot] = id;
    particles.kind[slot] = reader.get<Kind>();
    for (int axis = 0; axis < Dim; ++axis) particles.position[axis][slot] = reader.get<Number>();
    for (int axis = 0; axis < Dim; ++axis) particles.momentum[axis][slot] = reader.get<Number>();
    if (!particles.mass.uniform()) particles.mass.values[slot] = reader.get<double>();
    if (!particles.eos_constant.uniform()) particles.eos_constant.values[slot] = reader.get<double>();
    state.density_count[slot] = reader.get<std::int64_t>();
    if (state.buffered) {
      state.buffer_x[slot] = reader.get_buffer();
      state.buffer_z[slot] = reader.get_buffer();
    }
    return slot;
  }
  void append_whole(State& state) {
    slab_detail::Reader reader{received_.data(), received_.data() + received_.size()};
    while (!reader.done()) {
      unpack_whole(reader, state, [&](std::uint32_t) {
        const std::size_t slot = state.size();
        resize(state, slot + 1);
        return slot;
      });
    }
  }

  // A ghost: what the pairs read (no momentum, no buffers).
  static void pack_ghost(slab_detail::Writer& writer, const State& state, std::size_t a) {
    const auto& particles = state.particles;
    writer.put(particles.id[a]);
    writer.put(particles.kind[a]);
    for (int axis = 0; axis < Dim; ++axis) writer.put(particles.position[axis][a]);
    if (!particles.mass.uniform()) writer.put(particles.mass.values[a]);
    if (!particles.eos_constant.uniform()) writer.put(particles.eos_constant.values[a]);
  }
  static void unpack_ghost(slab_detail::Reader& reader, State& state) {
    auto& particles = state.particles;
    const std::size_t slot = state.size();
    resize(state, slot + 1);
    particles.id[slot] = reader.get<std::uint32_t>();
    particles.kind[slot] = reader.get<Kind>();
    for (int axis = 0; axis < Dim; ++axis) {
      particles.position[axis][slot] = reader.get<Number>();
      particles.momentum[axis][slot] = Number(0);
    }
    if (!particles.mass.uniform()) particles.mass.values[slot] = reader.get<double>();
    if (!particles.eos_constant.uniform()) particles.eos_constant.values[slot] = reader.get<double>();
    state.density_count[slot] = 0;
  }

  std::vector<std::int64_t> bounds_; // the ranks' first layers, and the layer count last
  std::int64_t first_layer_ = 0, end_layer_ = 0;
  int below_ = -1, above_ = -1; // the owners of the layers just below and just above this slab
  std::size_t ghost_first_ = 0, ghost_end_ = 0;   // the ghosts' slots
  std::size_t lowest_first_ = 0, lowest_end_ = 0; // this rank's lowest layer after the sort, as sent
  std::size_t sent_ = 0;                          // particles of that layer sent as ghosts
  std::size_t owned_first_ = 0, owned_end_ = 0;   // this rank's own slots after the sort
  std::int64_t migrated_ = 0, migrated_across_seam_ = 0;
  long long own_damped_steps_ = 0; // rank 0's own, while it holds the whole state
  // Kept between steps: the exchange allocates only when a message grows.
  std::vector<std::uint8_t> keep_, destination_;
  std::vector<std::int64_t> layer_; // each slot's layer after the drift
  std::vector<std::byte> up_, down_, out_, received_;
};

} // namespace revsph
