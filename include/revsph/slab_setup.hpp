// A state split between the ranks from its setup on: every rank generates
// the scene's particles in the same order with the same random draws, and
// keeps those of its own slab (slabs.hpp), so no rank ever holds the whole
// state. The ranks' layers are divided before any particle is kept, from
// the candidate pairs every rank counts alike at the starting positions.
#pragma once

#include "revsph/atmosphere/conveyed_walls.hpp"
#include "revsph/lattice_setup.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/ranks.hpp"
#include "revsph/scene.hpp"
#include "revsph/setup.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace revsph {

// The lattice position a generated particle starts from: where the
// generation put it, or for a conveyed wall where the walls' placement at
// t = 0 puts it (conveyed_walls.hpp). Empty when it does not fit the lattice.
template <int Dim, class Number>
std::optional<std::array<Number, Dim>> starting_position(const Scene& scene, const LatticeState<Dim, Number>& state,
                                                         const Vector3& x, bool conveyed) {
  Vector3 at = x;
  if (conveyed) {
    const double depth = x[Dim - 1] - scene.terrain.elevation(x[0]);
    const auto placed = ConveyedWalls<Dim, Number>::placed(scene.terrain, scene.size[0], x[0], depth, 0.0);
    at[0] = placed[0];
    at[Dim - 1] = placed[1];
  }
  std::array<Number, Dim> q{};
  for (int axis = 0; axis < Dim; ++axis) {
    if (!lattice_coordinate(state, axis, at[axis], q[axis])) return std::nullopt;
  }
  return q;
}

// The ranks' first layers (and the layer count last), dividing the layers
// by the candidate pairs of the scene's particles at their starting
// positions, as Slabs::split_state divides a sorted whole state. Uses the
// state's cell grid for the count.
template <int Dim, class Number>
std::vector<std::int64_t> divide_layers_at_start(const Scene& scene, LatticeState<Dim, Number>& state, int ranks) {
  auto& grid = state.grid;
  std::fill(grid.start.begin(), grid.start.end(), 0u);
  generate_particles(scene, [&](const Vector3& x, bool conveyed) {
    // A particle off the lattice is refused later, by the rank that keeps it.
    if (const auto q = starting_position(scene, state, x, conveyed)) grid.start[static_cast<std::size_t>(grid.cell_of(*q)) + 1]++;
    return false;
  });
  for (std::size_t cell = 1; cell < grid.start.size(); ++cell) grid.start[cell] += grid.start[cell - 1];
  const std::int64_t layers = grid.count[Dim - 1], per_layer = grid.cells_per_layer();
  std::vector<std::int64_t> before(static_cast<std::size_t>(layers) + 1, 0);
  for (std::int64_t cell = 0; cell < layers * per_layer; ++cell) {
    before[static_cast<std::size_t>(cell / per_layer) + 1] += grid.pair_candidates_of(cell) + 1;
  }
  for (std::int64_t layer = 0; layer < layers; ++layer) before[layer + 1] += before[layer];
  std::vector<std::int64_t> bounds;
  CellGrid<Dim>::balanced_layers(0, layers, ranks, [&](std::int64_t layer) { return before[layer]; }, bounds);
  std::fill(grid.start.begin(), grid.start.end(), 0u);
  return bounds;
}

// Keeps the particles whose starting layer is in [first, end); rank 0 also
// keeps those off the lattice, so one rank refuses them.
template <int Dim, class Number>
SiteFilter slab_filter(const Scene& scene, const LatticeState<Dim, Number>& state, std::int64_t first, std::int64_t end) {
  return [&scene, &state, first, end](const Vector3& x, bool conveyed) {
    const auto q = starting_position(scene, state, x, conveyed);
    if (!q) return ranks::root();
    const std::int64_t layer = state.grid.index_along(Dim - 1, (*q)[Dim - 1]);
    return layer >= first && layer < end;
  };
}

// The wall band of every rank's walls: the innermost wall layers along each
// walled axis (place_particles finds them among its own particles).
template <int Dim, class Number>
void agree_on_wall_band(LatticeState<Dim, Number>& state) {
  std::array<Number, 2 * Dim> mine{};
  for (int axis = 0; axis < Dim; ++axis) {
    mine[2 * axis] = state.wall_inner_lower[axis];
    mine[2 * axis + 1] = state.wall_inner_upper[axis];
  }
  std::vector<std::byte> all;
  ranks::gather_all_bytes(mine.data(), sizeof mine, all);
  for (std::size_t at = 0; at + sizeof mine <= all.size(); at += sizeof mine) {
    std::array<Number, 2 * Dim> theirs;
    std::memcpy(theirs.data(), all.data() + at, sizeof theirs);
    for (int axis = 0; axis < Dim; ++axis) {
      state.wall_inner_lower[axis] = std::max(state.wall_inner_lower[axis], theirs[2 * axis]);
      state.wall_inner_upper[axis] = std::min(state.wall_inner_upper[axis], theirs[2 * axis + 1]);
    }
  }
}

// Runs `body` on every rank; an InputError one rank throws is thrown on
// every rank, with the text of the lowest rank that threw, so no rank waits
// for the others in the next collective step.
template <class Body>
void on_every_rank_or_none(Body&& body) {
  std::string error;
  try {
    body();
  } catch (const InputError& thrown) {
    error = thrown.what();
    if (error.empty()) error = "input error";
  }
  std::vector<std::byte> all;
  ranks::gather_all_bytes(error.c_str(), error.size() + 1, all);
  const char* text = reinterpret_cast<const char*>(all.data());
  for (std::size_t at = 0; at < all.size();) {
    const std::string part(text + at);
    if (!part.empty()) throw InputError(part);
    at += part.size() + 1;
  }
}

} // namespace revsph
