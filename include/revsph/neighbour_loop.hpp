// The one neighbour loop. A physics term is a small body called for each
// neighbour b of particle a with the separation x_a - x_b in metres, taken
// as an integer difference (periodic image from the cell stencil, in
// integers) and only then converted to double: forces are exactly translation invariant, and the
// separation seen from b is the exact negative of the one seen from a.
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

template <int Dim, class Number, class Body>
inline void for_each_neighbour(const ParticleSet<Dim, Number>& particles, const CellGrid<Dim>& grid,
                               const Geometry<Dim, Number>& geometry, std::size_t a, std::int64_t cell,
                               Body&& body) {
  const auto* runs = grid.runs.data() + cell * CellGrid<Dim>::stencil;
  const int run_count = grid.run_count[cell];
  for (int k = 0; k < run_count; ++k) {
    // q_a minus the periodic shift of this run: separations are then plain
    // differences, exactly antisymmetric between a and b.
    std::array<Number, Dim> qa;
    for (int axis = 0; axis < Dim; ++axis) {
      qa[axis] = particles.position[axis][a];
      if (runs[k].wrap[axis] > 0) qa[axis] -= geometry.extent[axis];
      else if (runs[k].wrap[axis] < 0) qa[axis] += geometry.extent[axis];
    }
    const std::uint32_t end = grid.start[runs[k].end_cell];
    for (std::uint32_t b = grid.start[runs[k].first_cell]; b < end; ++b) {
      std::array<double, Dim> dx;
      double r2 = 0.0;
      for (int axis = 0; axis < Dim; ++axis) {
        dx[axis] = NumberTraits<Number>::to_double(qa[axis] - particles.position[axis][b]) * geometry.position_quantum;
        r2 += dx[axis] * dx[axis];
      }
      if (r2 < geometry.support_squared) body(b, dx, r2);
    }
  }
}

} // namespace revsph
