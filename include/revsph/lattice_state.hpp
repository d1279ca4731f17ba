// The lattice state of a run: particles, geometry, cell grid, quanta and the
// two shared per-particle buffers, with the sort that keeps particles in
// cell order. Everything the step changes lives here; the physics that reads
// it lives in forces.hpp, the step in simulation.hpp.
#pragma once

#include "revsph/cells.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice.hpp"
#include "revsph/neighbour_loop.hpp"
#include "revsph/particles.hpp"
#include "revsph/ranks.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <omp.h>
#include <span>
#include <type_traits>
#include <vector>

namespace revsph {

template <int Dim, class Number>
struct LatticeState {
  using Traits = NumberTraits<Number>;

  double position_quantum = 1; // m per state unit
  double momentum_quantum = 1; // kg m/s per state unit
  double density_quantum = 0;  // kg/m^3 per density count
  std::array<double, Dim> box_lower{}; // m: the lattice's origin
  // The wall band, state units: on a walled axis the centres of the
  // innermost wall layers; a fluid particle past them has entered the wall.
  std::array<Number, Dim> wall_inner_lower{};
  std::array<Number, Dim> wall_inner_upper{};

  Geometry<Dim, Number> geometry;
  CellGrid<Dim> grid;
  ParticleSet<Dim, Number> particles;
  // Summation: recomputed at every force evaluation. Continuity: the state
  // (set once to the summation density at t = 0, then advanced).
  std::vector<std::int64_t> density_count;
  bool continuity = false;
  // The dissipation buffers of the particles, by slot: the x component's
  // and the last axis's (information_buffer.hpp). State, like q and p: they
  // move with their particles in every sort and go with them to another
  // rank. Empty unless a buffered (reversible) dissipation term is in use.
  bool buffered = false;
  std::vector<InformationBuffer> buffer_x, buffer_z;

  // Two per-particle buffers shared by phases that never overlap. The
  // pressure factors live only from the pressure to the impulses of one
  // force evaluation; the rest of the time their storage holds the sort's
  // cell index and order, or the id -> slot table. The impulses live from
  // their evaluation to the next sort, which reorders through their storage
  // and so leaves them invalid: every sort is followed by a force evaluation.
  std::unique_ptr<std::byte[]> pressure_storage; // 8 bytes a particle
  std::unique_ptr<std::byte[]> impulse_storage;  // Dim numbers a particle
  bool impulses_valid = false;

  // The layers along the last axis this rank owns while the state is split
  // between the ranks (slabs.hpp); the pair loop visits their cells only.
  struct Ownership {
    bool split = false;
    std::int64_t first_layer = 0, end_layer = 0;
  } ownership;

  std::size_t size() const { return particles.size(); }

  void allocate_buffers() {
    density_count.resize(size());
    allocate_storage(size());
  }
  // Empty dissipation buffers for every particle (from now on every resize
  // of the state resizes them too).
  void hold_dissipation_buffers() {
    buffered = true;
    buffer_x.resize(size());
    buffer_z.resize(size());
  }
  // Room in the scratch storage for `count` slots (a split state's
  // particles and ghosts, with a quarter more when it grows, so a slab that
  // fluctuates reallocates rarely; or, `exact`, the whole state gathered
  // onto one rank). What the storage held is lost: the caller's impulses
  // are invalid.
  void reserve_buffers(std::size_t count, bool exact = false) {
    if (count > storage_slots_) allocate_storage(exact ? count : count + count / 4);
  }

  // m, in box coordinates.
  double real_coordinate(std::size_t a, int axis) const {
    return Traits::to_double(particles.position[axis][a]) * position_quantum + box_lower[axis];
  }
  // Particle (slot) a's density, kg/m^3, from its integer count.
  double density_of(std::size_t a) const { return static_cast<double>(density_count[a]) * density_quantum; }

  // Stable counting sort of the particles by cell; every per-particle array
  // moves with them (the continuity density included). Each thread counts
  // and places one contiguous range of slots; a cell's particles go in the
  // order (thread, slot), which is slot order: the result is that of the
  // one-thread sort for any thread count.
  void sort_by_cell() {
    const std::size_t count = size();
    impulses_valid = false; // the impulses' storage is the reorder buffer
    std::int32_t* cell_of_slot = begin_lifetimes<std::int32_t>(pressure_storage.get(), count);
    std::uint32_t* order = begin_lifetimes<std::uint32_t>(pressure_storage.get() + count * sizeof(std::int32_t), count);
    const std::size_t cells = grid.start.size() - 1;
    const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
    // Per thread and cell: its particles there, then where the next one goes.
    // Kept between sorts, so the step allocates nothing once it has run.
    cell_fill_.resize(threads * cells);
    std::uint32_t* fill = cell_fill_.data();
#pragma omp parallel num_threads(static_cast<int>(threads))
    {
      const std::size_t thread = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t first = count * thread / team, end = count * (thread + 1) / team;
      std::uint32_t* own = fill + thread * cells;
      std::fill(own, own + cells, 0u);
      for (std::size_t slot = first; slot < end; ++slot) {
        std::array<Number, Dim> q;
        for (int axis = 0; axis < Dim; ++axis) q[axis] = particles.position[axis][slot];
        cell_of_slot[slot] = static_cast<std::int32_t>(grid.cell_of(q));
        own[cell_of_slot[slot]]++;
      }
#pragma omp barrier
#pragma omp for schedule(static)
      for (std::size_t cell = 0; cell < cells; ++cell) {
        std::uint32_t total = 0;
        for (std::size_t t = 0; t < team; ++t) total += fill[t * cells + cell];
        grid.start[cell + 1] = total;
      }
#pragma omp single
      {
        grid.start[0] = 0;
        for (std::size_t cell = 0; cell < cells; ++cell) grid.start[cell + 1] += grid.start[cell];
      }
#pragma omp for schedule(static)
      for (std::size_t cell = 0; cell < cells; ++cell) {
        std::uint32_t next = grid.start[cell];
        for (std::size_t t = 0; t < team; ++t) {
          const std::uint32_t here = fill[t * cells + cell];
          fill[t * cells + cell] = next;
          next += here;
        }
      }
      for (std::size_t slot = first; slot < end; ++slot) order[own[cell_of_slot[slot]]++] = static_cast<std::uint32_t>(slot);
    }
    particles.permute(order, impulse_storage.get());
    if (continuity) ParticleSet<Dim, Number>::reorder(density_count, order, impulse_storage.get());
    if (buffered) {
      reorder_buffers(buffer_x, order);
      reorder_buffers(buffer_z, order);
    }
    if (ownership.split) grid.plan_layers(omp_get_max_threads(), ownership.first_layer, ownership.end_layer);
    else grid.plan_slabs(omp_get_max_threads(), ranks::rank(), ranks::count());
  }

  // The slot of every id, written into the pressure factors' storage: valid
  // until the next force evaluation, which overwrites it.
  std::span<const std::uint32_t> slots_by_id() {
    const std::size_t count = size();
    std::uint32_t* slot = begin_lifetimes<std::uint32_t>(pressure_storage.get(), count);
    for (std::size_t a = 0; a < count; ++a) slot[particles.id[a]] = static_cast<std::uint32_t>(a);
    return {slot, count};
  }

private:
  // A buffer array by `order` (new slot -> old slot), moved (a buffer may
  // own memory) through a scratch array kept between sorts.
  void reorder_buffers(std::vector<InformationBuffer>& values, const std::uint32_t* order) {
    const std::size_t count = values.size();
    buffer_scratch_.resize(count);
#pragma omp parallel for schedule(static)
    for (std::size_t slot = 0; slot < count; ++slot) buffer_scratch_[slot] = std::move(values[order[slot]]);
    values.swap(buffer_scratch_);
  }
  void allocate_storage(std::size_t count) {
    // The sort's cell index and order (2 x 4 bytes) fit the pressure factor's
    // 8; its reorder buffer (the widest array: a Number or 8 bytes) the impulses.
    static_assert(Dim * sizeof(Number) >= 8);
    static_assert(std::is_trivially_destructible_v<Number>); // storage reused without destructors
    pressure_storage = std::make_unique_for_overwrite<std::byte[]>(count * sizeof(double));
    impulse_storage = std::make_unique_for_overwrite<std::byte[]>(count * Dim * sizeof(Number));
    storage_slots_ = count;
  }
  std::size_t storage_slots_ = 0;        // the slots pressure_storage and impulse_storage hold
  std::vector<std::uint32_t> cell_fill_; // the sort's counts and fill pointers, threads x cells
  std::vector<InformationBuffer> buffer_scratch_; // the buffers' reorder storage
};

} // namespace revsph
