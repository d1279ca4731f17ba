// The one neighbour loop. Every pair (a, b) closer than the support is
// visited once, with the separation x_a - x_b in metres taken as an integer
// difference (periodic image from the cell stencil, in integers) and only
// then converted to double: forces are exactly translation invariant. A
// physics term is a small body called as body(a, b, dx, r2) that adds the
// pair's share to both particles, or, if it has one, as
// body.pairs(a, batch) with a batch of such pairs (PairBatch), which lets
// it evaluate several pairs at once with the same operations per pair. The
// loop owns the threads, so terms never see them. Threads take slabs of
// cell layers, even slabs then odd ones, so no two threads touch one
// particle at once; sums are of integers, so the result does not depend on
// the order or the thread count. The slabs cover this rank's cells only
// (cells.hpp): with several ranks each visits its share of the pairs.
#pragma once

#include "revsph/cells.hpp"
#include "revsph/particles.hpp"

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace revsph {

template <int Dim, class Number>
struct Geometry {
  std::array<Number, Dim> extent{};      // box extent, state units
  std::array<Number, Dim> half_extent{}; // extent / 2, rounded down
  std::array<bool, Dim> periodic{};
  double position_quantum = 1.0;         // metres per state unit
  double support = 0.0;                  // kernel support radius R, m
  double support_squared = 0.0;

  // Separation a - b along one axis, in state units, periodic image nearest.
  Number separation(const Number& qa, const Number& qb, int axis) const {
    Number d = qa - qb; // both in [0, extent): cannot overflow
    if (periodic[axis]) {
      if (d > half_extent[axis]) d -= extent[axis];
      else if (d < -half_extent[axis]) d += extent[axis];
    }
    return d;
  }
};

// Pairs (a, b_k) within the support, in the order found (a's own cell,
// then the forward runs, b ascending in each). The separations and squared
// distances are the bits the one-pair loop computes; the batch only groups
// the pairs so a term can evaluate them lane by lane.
template <int Dim>
struct PairBatch {
  static constexpr int capacity = 64;
  int size = 0;
  std::uint32_t b[capacity];
  double dx[Dim][capacity]; // x_a - x_b per axis, m
  double r2[capacity];      // |x_a - x_b|^2, m^2
};

// n rounded up to a multiple of rounding_lanes (lattice.hpp), each
// array's entries from n on set to zero: a whole number of vectors for
// round_odd_small, none reading an unset value. The batch's capacity is a
// multiple, so the padding stays inside the arrays.
template <class... Arrays>
inline int round_up_to_lanes(int n, Arrays*... arrays) {
  static_assert(PairBatch<2>::capacity % rounding_lanes == 0 && PairBatch<3>::capacity % rounding_lanes == 0);
  for (; n % rounding_lanes != 0; ++n) ((arrays[n] = 0.0), ...);
  return n;
}

namespace detail {

// q_a minus the periodic shift of `run`: separations from it are then plain
// differences, exactly antisymmetric between a and b.
template <int Dim, class Number, class Position>
[[gnu::always_inline]] inline Position shifted_for_run(const Position& qa, const typename CellGrid<Dim>::Run& run,
                                                       const Geometry<Dim, Number>& geometry) {
  Position shifted = qa;
  for (int axis = 0; axis < Dim; ++axis) {
    if (run.wrap[axis] > 0) shifted[axis] -= geometry.extent[axis];
    else if (run.wrap[axis] < 0) shifted[axis] += geometry.extent[axis];
  }
  return shifted;
}

// Whether every separation the loop forms (|q_a - q_b| below twice the
// extent, periodic shift included) converts exactly by small_to_double.
template <int Dim, class Number>
bool separations_convert_exactly(const Geometry<Dim, Number>& geometry) {
  if constexpr (!std::is_same_v<Number, std::int64_t>) {
    return false;
  } else {
    for (int axis = 0; axis < Dim; ++axis) {
      if (geometry.extent[axis] >= (std::int64_t(1) << 49)) return false;
    }
    return true;
  }
}

template <class Body, int Dim>
[[gnu::always_inline]] inline void deliver(Body& body, std::uint32_t a, const PairBatch<Dim>& batch) {
  if constexpr (requires { body.pairs(a, batch); }) {
    body.pairs(a, batch);
  } else {
    for (int k = 0; k < batch.size; ++k) {
      std::array<double, Dim> dx;
      for (int axis = 0; axis < Dim; ++axis) dx[axis] = batch.dx[axis][k];
      body(a, batch.b[k], dx, batch.r2[k]);
    }
  }
}

// GCC on x86-64 compiles the batched loop twice, for the
// baseline instruction set and for AVX2 (four doubles a vector instead of
// two), and picks one when the program starts. The arithmetic is IEEE
// double either way and never contracted, so the bits are the same.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define REVSPH_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define REVSPH_VECTOR_CLONES
#endif

// The candidates b in [first, end) of a on the int64 lattice, in chunks:
// separations and distances for a whole chunk at once (vectorised), then
// the ones inside the support appended to `batch` without branches. The
// batch goes to the body when the next chunk might not fit. Per pair the
// operations are those of the one-pair loop below, so the bits are the same.
template <int Dim, class Position, class Body>
[[gnu::always_inline]] inline void append_pairs_with(const ParticleSet<Dim, std::int64_t>& particles,
                                                     const Geometry<Dim, std::int64_t>& geometry, const Position& qa,
                                                     std::uint32_t a, std::uint32_t first, std::uint32_t end,
                                                     PairBatch<Dim>& batch, Body& body) {
  constexpr int chunk = PairBatch<Dim>::capacity / 2;
  alignas(64) double dx[Dim][chunk];
  alignas(64) double r2[chunk];
  const double quantum = geometry.position_quantum;
  const double support_squared = geometry.support_squared;
  for (std::uint32_t base = first; base < end; base += chunk) {
    const int n = static_cast<int>(std::min<std::uint32_t>(chunk, end - base));
    for (int axis = 0; axis < Dim; ++axis) {
      const std::int64_t* q = particles.position[axis].data() + base;
      const std::int64_t q_a = qa[axis];
      for (int j = 0; j < n; ++j) dx[axis][j] = small_to_double(q_a - q[j]) * quantum;
    }
    for (int j = 0; j < n; ++j) {
      double sum = dx[0][j] * dx[0][j];
      for (int axis = 1; axis < Dim; ++axis) sum += dx[axis][j] * dx[axis][j];
      r2[j] = sum;
    }
    if (batch.size + n > PairBatch<Dim>::capacity) {
      deliver(body, a, batch);
      batch.size = 0;
    }
    int hits = batch.size;
    for (int j = 0; j < n; ++j) {
      batch.b[hits] = base + static_cast<std::uint32_t>(j);
      for (int axis = 0; axis < Dim; ++axis) batch.dx[axis][hits] = dx[axis][j];
      batch.r2[hits] = r2[j];
      hits += r2[j] < support_squared;
    }
    batch.size = hits;
  }
}

// All pairs with a in `cell` on the int64 lattice (see pairs_of_cell), a's
// pairs from its own cell and every forward run gathered into one batch.
template <int Dim, class Body>
REVSPH_VECTOR_CLONES inline void batched_pairs_of_cell(const ParticleSet<Dim, std::int64_t>& particles,
                                                       const CellGrid<Dim>& grid,
                                                       const Geometry<Dim, std::int64_t>& geometry, std::int64_t cell,
                                                       Body& body) {
  const auto* runs = grid.runs.data() + cell * CellGrid<Dim>::forward;
  const int run_count = grid.run_count[cell];
  const std::uint32_t cell_end = grid.start[cell + 1];
  PairBatch<Dim> batch;
  for (std::uint32_t a = grid.start[cell]; a < cell_end; ++a) {
    std::array<std::int64_t, Dim> qa;
    for (int axis = 0; axis < Dim; ++axis) qa[axis] = particles.position[axis][a];
    batch.size = 0;
    append_pairs_with(particles, geometry, qa, a, a + 1, cell_end, batch, body);
    for (int k = 0; k < run_count; ++k) {
      append_pairs_with(particles, geometry, shifted_for_run<Dim>(qa, runs[k], geometry), a,
                        grid.start[runs[k].first_cell], grid.start[runs[k].end_cell()], batch, body);
    }
    if (batch.size > 0) deliver(body, a, batch);
  }
}

template <int Dim, class Number, class Position, class Body>
inline void pairs_with(const ParticleSet<Dim, Number>& particles, const Geometry<Dim, Number>& geometry,
                       const Position& qa, std::uint32_t a, std::uint32_t first, std::uint32_t end, Body& body) {
  for (std::uint32_t b = first; b < end; ++b) {
    std::array<double, Dim> dx;
    double r2 = 0.0;
    for (int axis = 0; axis < Dim; ++axis) {
      dx[axis] = NumberTraits<Number>::to_double(qa[axis] - particles.position[axis][b]) * geometry.position_quantum;
      r2 += dx[axis] * dx[axis];
    }
    if (r2 < geometry.support_squared) body(a, b, dx, r2);
  }
}

// All pairs with a in `cell`: later particles of the same cell, and every
// particle of the forward neighbour cells.
template <int Dim, class Number, class Body>
inline void pairs_of_cell(const ParticleSet<Dim, Number>& particles, const CellGrid<Dim>& grid,
                          const Geometry<Dim, Number>& geometry, std::int64_t cell, Body& body, bool batched) {
  if constexpr (std::is_same_v<Number, std::int64_t>) {
    if (batched) {
      batched_pairs_of_cell(particles, grid, geometry, cell, body);
      return;
    }
  }
  const auto* runs = grid.runs.data() + cell * CellGrid<Dim>::forward;
  const int run_count = grid.run_count[cell];
  const std::uint32_t cell_end = grid.start[cell + 1];
  for (std::uint32_t a = grid.start[cell]; a < cell_end; ++a) {
    std::array<Number, Dim> qa;
    for (int axis = 0; axis < Dim; ++axis) qa[axis] = particles.position[axis][a];
    pairs_with(particles, geometry, qa, a, a + 1, cell_end, body);
    for (int k = 0; k < run_count; ++k) {
      pairs_with(particles, geometry, shifted_for_run<Dim>(qa, runs[k], geometry), a, grid.start[runs[k].first_cell],
                 grid.start[runs[k].end_cell()], body);
    }
  }
}

} // namespace detail

template <int Dim, class Number, class Body>
void for_each_pair(const ParticleSet<Dim, Number>& particles, const CellGrid<Dim>& grid,
                   const Geometry<Dim, Number>& geometry, Body& body) {
  const std::int64_t slabs = static_cast<std::int64_t>(grid.slab_first_cell.size()) - 1;
  const bool batched = detail::separations_convert_exactly(geometry);
  if (slabs <= 1) {
    for (std::int64_t cell = grid.slab_first_cell[0]; cell < grid.slab_first_cell[1]; ++cell) {
      detail::pairs_of_cell(particles, grid, geometry, cell, body, batched);
    }
    return;
  }
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t slab = parity; slab < slabs; slab += 2) {
      for (std::int64_t cell = grid.slab_first_cell[slab]; cell < grid.slab_first_cell[slab + 1]; ++cell) {
        detail::pairs_of_cell(particles, grid, geometry, cell, body, batched);
      }
    }
  }
}

} // namespace revsph
