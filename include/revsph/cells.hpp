// Cell list over integer lattice coordinates: cells at least one support
// radius wide, periodic along any axis, particles sorted by cell (a stable
// counting sort, so the order is canonical for a given state history). Which
// cell a particle lands in never changes a result: sums over neighbours are
// integers, so their order does not matter.
#pragma once

#include "revsph/lattice.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace revsph {

template <int Dim>
struct CellGrid {
  std::array<std::int64_t, Dim> count{};   // cells per axis
  std::array<int128, Dim> extent{};        // box extent per axis, lattice units
  std::array<bool, Dim> periodic{};
  std::vector<std::uint32_t> start;        // first sorted slot of each cell, size cells + 1
  static constexpr int stencil = Dim == 2 ? 9 : 27;
  static constexpr int forward = stencil / 2; // offsets after the centre: at most this many runs a cell
  // The forward half of a cell's neighbours (stencil offsets after the
  // centre in linear order: (+1,0), (-1..+1,+1) in 2D), as runs of
  // consecutive cells, each with the periodic shift (multiples of the
  // extent, lattice units) that turns q_b into its image nearest the cell.
  // Every pair of neighbouring cells appears once: in 2D an interior cell
  // has 2 runs, of 1 and 3 cells.
  struct Run {
    // 8 bytes: a run is at most 3 cells long.
    std::int32_t first_cell = 0;
    std::uint8_t length = 0;             // cells in the run
    std::array<std::int8_t, Dim> wrap{}; // -1, 0, +1 extents added to q_b
    std::int32_t end_cell() const { return first_cell + length; } // one past the last
  };
  std::vector<Run> runs;                 // `forward` slots per cell
  std::vector<std::uint8_t> run_count;   // runs used per cell
  // Slabs of whole layers along the last axis, balanced by particle count,
  // for the threads: a cell writes to its own layer and the next, so slabs
  // of the same parity never touch the same particle.
  std::vector<std::int64_t> slab_first_cell; // size slabs + 1
  std::int64_t cells_per_layer() const { return cells() / count[Dim - 1]; }

  std::int64_t cells() const {
    std::int64_t total = 1;
    for (int axis = 0; axis < Dim; ++axis) total *= count[axis];
    return total;
  }

  // extent_quanta: box size in lattice units; support_quanta: support radius
  // in lattice units (rounded up).
  // margin: one lattice unit on the lattice, 0 for the float reference.
  void build(const std::array<double, Dim>& extent_quanta, double support_quanta,
             const std::array<bool, Dim>& periodic_axes, double margin) {
    for (int axis = 0; axis < Dim; ++axis) {
      periodic[axis] = periodic_axes[axis];
      extent[axis] = static_cast<int128>(extent_quanta[axis]);
      extent_real[axis] = extent_quanta[axis];
      // Slightly wider than R, so rounding of the cell index cannot drop a pair.
      double n = std::floor(extent_quanta[axis] / (support_quanta * (1.0 + 1e-9) + margin));
      count[axis] = std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
      cells_per_quantum[axis] = static_cast<double>(count[axis]) / extent_quanta[axis];
    }
    const std::int64_t total = cells();
    start.assign(total + 1, 0);
    runs.assign(total * forward, Run{});
    run_count.assign(total, 0);
    for (std::int64_t cell = 0; cell < total; ++cell) {
      std::array<std::int64_t, Dim> index{};
      std::int64_t rest = cell;
      for (int axis = 0; axis < Dim; ++axis) {
        index[axis] = rest % count[axis];
        rest /= count[axis];
      }
      for (int k = stencil / 2 + 1; k < stencil; ++k) {
        int code = k;
        std::int64_t linear = 0, stride = 1;
        bool inside = true;
        Run run;
        for (int axis = 0; axis < Dim; ++axis) {
          std::int64_t j = index[axis] + (code % 3) - 1;
          code /= 3;
          // The image of cell j seen from this cell: q_b + wrap * extent.
          if (j < 0 || j >= count[axis]) {
            if (periodic[axis] && count[axis] >= 3) {
              run.wrap[axis] = j < 0 ? -1 : 1;
              j = (j + count[axis]) % count[axis];
            } else {
              inside = false;
            }
          }
          linear += j * stride;
          stride *= count[axis];
        }
        // With fewer than 3 cells on a periodic axis the stencil would repeat a
        // cell; such boxes are refused by the scene check (>= 3 supports).
        if (!inside) continue;
        run.first_cell = static_cast<std::int32_t>(linear);
        run.length = 1;
        Run* runs_of_cell = &runs[cell * forward];
        std::uint8_t& used = run_count[cell];
        if (used > 0 && runs_of_cell[used - 1].end_cell() == run.first_cell && runs_of_cell[used - 1].wrap == run.wrap) {
          runs_of_cell[used - 1].length++;
        } else {
          runs_of_cell[used++] = run;
        }
      }
    }
  }

  // This rank's cells, [rank_first_cell, rank_end_cell): whole layers, the
  // layers split between the ranks by particle count (ranks.hpp), or the
  // layers a rank owns when the state is split (slabs.hpp). The pair loop
  // visits the pairs of these cells only.
  std::int64_t rank_first_cell = 0, rank_end_cell = 0;

  static constexpr std::int64_t slabs_per_thread = 8;
  // Splits this rank's layers into between 2 and slabs_per_thread slabs a
  // thread, of about equal particle counts; one slab (no threading) when
  // there are fewer layers than 2 a thread.
  // Called at every sort: the vectors keep their capacity.
  void plan_slabs(int threads, int rank = 0, int ranks = 1) {
    split_layers(0, count[Dim - 1], ranks, rank_layers_);
    plan_layers(threads, rank_layers_[rank], rank_layers_[rank + 1]);
  }
  // The same for the given layers [first, end) of this rank.
  void plan_layers(int threads, std::int64_t first, std::int64_t end) {
    const std::int64_t per_layer = cells_per_layer();
    rank_first_cell = first * per_layer;
    rank_end_cell = end * per_layer;
    // Up to slabs_per_thread slabs a thread, at least one layer each: the
    // threads take them as they finish (neighbour_loop.hpp), which evens
    // out layers of unequal cost (walls, sponge, clumps). An even count,
    // so the last slab and the first, neighbours across a periodic seam,
    // differ in parity.
    const std::int64_t fewest = 2 * static_cast<std::int64_t>(threads);
    const std::int64_t slabs = std::max(fewest, std::min(fewest * slabs_per_thread / 2, (end - first) / 2 * 2));
    if (threads <= 1 || end - first < slabs) {
      slab_first_cell.assign({rank_first_cell, rank_end_cell});
      return;
    }
    split_layers(first, end, slabs, slab_first_cell);
    for (std::int64_t& boundary : slab_first_cell) boundary *= per_layer;
  }

  // The candidate pairs the loop tests on this rank: each particle of its
  // cells with the later ones of its cell and those of the forward cells.
  std::int64_t rank_pair_candidates() const {
    std::int64_t total = 0;
    for (std::int64_t cell = rank_first_cell; cell < rank_end_cell; ++cell) total += pair_candidates_of(cell);
    return total;
  }
  // The same for one cell.
  std::int64_t pair_candidates_of(std::int64_t cell) const {
    const std::int64_t here = start[cell + 1] - start[cell];
    std::int64_t ahead = 0;
    for (int k = 0; k < run_count[cell]; ++k) {
      const Run& run = runs[cell * forward + k];
      ahead += start[run.end_cell()] - start[run.first_cell];
    }
    return here * (here - 1) / 2 + here * ahead;
  }

  // Layer boundaries (parts + 1 of them, into `bounds`) splitting layers
  // [first, end) into parts of about equal particle counts: each part at
  // least one layer when there are as many layers as parts, else some
  // parts are empty.
  void split_layers(std::int64_t first, std::int64_t end, std::int64_t parts, std::vector<std::int64_t>& bounds) const {
    const std::int64_t per_layer = cells_per_layer();
    balanced_layers(first, end, parts, [&](std::int64_t layer) { return start[layer * per_layer]; }, bounds);
  }
  // The same from `before(layer)`, the particles in the layers below `layer`.
  template <class Before>
  static void balanced_layers(std::int64_t first, std::int64_t end, std::int64_t parts, Before&& before,
                              std::vector<std::int64_t>& bounds) {
    const double low = static_cast<double>(before(first));
    const double total = static_cast<double>(before(end)) - low;
    bounds.clear();
    bounds.push_back(first);
    std::int64_t previous = first;
    for (std::int64_t s = 1; s < parts; ++s) {
      const double target = low + total * static_cast<double>(s) / static_cast<double>(parts);
      std::int64_t layer = previous;
      if (end - first >= parts) {
        // At least one layer per part, leaving one for every part after.
        layer = previous + 1;
        while (layer < end - (parts - s) && static_cast<double>(before(layer)) < target) ++layer;
      } else {
        while (layer < end && static_cast<double>(before(layer)) < target) ++layer;
      }
      bounds.push_back(layer);
      previous = layer;
    }
    bounds.push_back(end);
  }

  std::vector<std::int64_t> rank_layers_; // the ranks' layer boundaries, ranks + 1

  // Cell of a lattice coordinate q in [0, extent): floor(q * count / extent)
  // per axis, exact in 128-bit integers.
  template <class Number>
  std::int64_t cell_of(const std::array<Number, Dim>& q) const {
    std::int64_t linear = 0, stride = 1;
    for (int axis = 0; axis < Dim; ++axis) {
      linear += index_along(axis, q[axis]) * stride;
      stride *= count[axis];
    }
    return linear;
  }
  // The cell index along one axis; along the last axis, the layer.
  template <class Number>
  std::int64_t index_along(int axis, const Number& q) const {
    std::int64_t j;
    if constexpr (NumberTraits<Number>::is_lattice) {
      // floor(value * count / extent), exactly, without a 128-bit division
      // (a library call, about a tenth of the sort): a double estimate,
      // off by at most one, corrected with exact 128-bit products.
      const int128 value = NumberTraits<Number>::widen(q);
      const int128 scaled = value * count[axis];
      j = static_cast<std::int64_t>(static_cast<double>(value) * cells_per_quantum[axis]);
      while (j > 0 && static_cast<int128>(j) * extent[axis] > scaled) --j;
      while (static_cast<int128>(j + 1) * extent[axis] <= scaled) ++j;
    } else {
      j = static_cast<std::int64_t>(std::floor(NumberTraits<Number>::to_double(q) * static_cast<double>(count[axis]) /
                                               static_cast<double>(extent_real[axis])));
    }
    return std::min<std::int64_t>(std::max<std::int64_t>(j, 0), count[axis] - 1);
  }
  std::array<double, Dim> extent_real{}; // box extent in state units, for the float reference
  std::array<double, Dim> cells_per_quantum{}; // count / extent, the estimate cell_of corrects
};

} // namespace revsph
