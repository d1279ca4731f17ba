// The one neighbour loop. Every pair (a, b) closer than the support is
// visited once, with the separation x_a - x_b in metres taken as an integer
// difference (periodic image from the cell stencil, in integers) and only
// then converted to double: forces are exactly translation invariant. A
// physics term is a small body called as body(a, b, dx, r2) that adds the
// pair's share to both particles; the loop owns the threads, so terms never
// see them. Threads take slabs of cell layers, even slabs then odd ones, so
// no two threads touch one particle at once; sums are of integers, so the
// result does not depend on the order or the thread count.
#pragma once

#include "revsph/cells.hpp"
#include "revsph/particles.hpp"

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

namespace detail {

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
                          const Geometry<Dim, Number>& geometry, std::int64_t cell, Body& body) {
  const auto* runs = grid.runs.data() + cell * CellGrid<Dim>::forward;
  const int run_count = grid.run_count[cell];
  const std::uint32_t cell_end = grid.start[cell + 1];
  for (std::uint32_t a = grid.start[cell]; a < cell_end; ++a) {
    std::array<Number, Dim> qa;
    for (int axis = 0; axis < Dim; ++axis) qa[axis] = particles.position[axis][a];
    pairs_with(particles, geometry, qa, a, a + 1, cell_end, body);
    for (int k = 0; k < run_count; ++k) {
      // q_a minus the periodic shift of this run: separations are then
      // plain differences, exactly antisymmetric between a and b.
      std::array<Number, Dim> shifted = qa;
      for (int axis = 0; axis < Dim; ++axis) {
        if (runs[k].wrap[axis] > 0) shifted[axis] -= geometry.extent[axis];
        else if (runs[k].wrap[axis] < 0) shifted[axis] += geometry.extent[axis];
      }
      pairs_with(particles, geometry, shifted, a, grid.start[runs[k].first_cell], grid.start[runs[k].end_cell()], body);
    }
  }
}

} // namespace detail

template <int Dim, class Number, class Body>
void for_each_pair(const ParticleSet<Dim, Number>& particles, const CellGrid<Dim>& grid,
                   const Geometry<Dim, Number>& geometry, Body& body) {
  const std::int64_t slabs = static_cast<std::int64_t>(grid.slab_first_cell.size()) - 1;
  if (slabs <= 1) {
    for (std::int64_t cell = 0; cell < grid.cells(); ++cell) detail::pairs_of_cell(particles, grid, geometry, cell, body);
    return;
  }
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t slab = parity; slab < slabs; slab += 2) {
      for (std::int64_t cell = grid.slab_first_cell[slab]; cell < grid.slab_first_cell[slab + 1]; ++cell) {
        detail::pairs_of_cell(particles, grid, geometry, cell, body);
      }
    }
  }
}

} // namespace revsph
