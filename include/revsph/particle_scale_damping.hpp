// Reversible particle-scale damping (`sph.particle_scale_damping = rate`,
// 1/s): each fluid particle's momentum relaxes towards the momentum a smooth
// velocity field would give it, so only the part of the motion that no smooth
// field through its neighbours carries (rows of particles sliding or
// oscillating against each other) is damped.
//
// The reference. For particle a, the fluid neighbours b within r_f (the
// scene's `sph.particle_scale_radius` times dr), a itself excluded, in id
// order, are fitted by weighted least squares with a polynomial of degree
// P (`sph.particle_scale_order`, 2 or 4) of the separation x_b - x_a (1,
// x, z, then the products of each degree: x^2, x z, z^2, x^3, ... in 2D),
// weights (1 - r^2 / r_f^2)^2; the fit's value at x_a is the reference
// velocity v_ref, and the integer reference is R_a = round_odd(m_a v_ref /
// dp). A fit of degree P reproduces every polynomial field of that degree,
// and on a symmetric neighbourhood the odd terms above it cancel: a smooth
// wave of wavenumber k is damped as (k r_f)^(P+2), the 2 dr mode fully.
// With too few neighbours for the degree (a pivot below 1e-8 of its
// diagonal) the fit falls to degree 2, then 1; with too few for a line the
// particle is not damped.
//
// The squeeze. p_a - R_a is squeezed by the keep factor n / 2^32 =
// exp(-rate K dt) per axis every K steps (`sph.particle_scale_interval`),
// with the particle's information buffers (information_buffer.hpp) keeping
// the bits it destroys.
//
// Order and exactness. R_a depends on the neighbours' momenta, so the
// particles are updated one after another where they can see each other:
// cells at least r_f wide are coloured by the parity of their index per axis (a third colour for
// the last cell of a periodic axis with an odd count), so no two cells of a
// colour touch; colours go in order, the cells of a colour in parallel, the
// particles of a cell in id order. A particle's reference then reads only
// momenta that no other update of the same sweep changes until it is done,
// and the inverse sweep (colours, and ids within a cell, backwards) finds
// every reference as the forward sweep saw it. The colouring, the order
// and the fit depend on the positions and ids only, never on threads,
// ranks or the particles' order in memory. The fit is in double with a
// fixed order of operations and round_odd is odd, so a flipped state
// (momenta -p) gives exactly -R_a.
//
// Not conserved: total momentum. The references sum to the momenta of a
// smooth field, not exactly to the particles', so each sweep moves total
// momentum by the rounding and by what the fits miss (measured in
// docs/reversible-damping.md).
#pragma once

#include "revsph/failure.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice_state.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

template <int Dim, class Number>
class ParticleScaleDamping {
  using Traits = NumberTraits<Number>;
  using State = LatticeState<Dim, Number>;
  // The monomials of degree up to P in Dim coordinates: C(P + Dim, Dim).
  static constexpr int terms_of_degree(int degree) {
    int terms = 1;
    for (int k = 1; k <= Dim; ++k) terms = terms * (degree + k) / k;
    return terms;
  }
  static constexpr int linear_terms = terms_of_degree(1);
  static constexpr int quadratic_terms = terms_of_degree(2);
  static constexpr int quartic_terms = terms_of_degree(4);
  // The basis, degree by degree: term t of degree d >= 2 is the product
  // x_{i1} ... x_{id}, i1 <= ... <= id, in lexicographic order, formed as
  // its parent term (x_{i1} ... x_{i(d-1)}) times x_{id}.
  // axis[t] is the last (largest) index of term t's product.
  struct Monomials {
    int parent[quartic_terms] = {};
    int axis[quartic_terms] = {};
    constexpr Monomials() {
      for (int a = 0; a < Dim; ++a) axis[1 + a] = a; // parent 0: the constant
      int next = linear_terms;
      for (int degree = 2; degree <= 4; ++degree) {
        for (int t = terms_of_degree(degree - 2); t < terms_of_degree(degree - 1); ++t) {
          for (int a = axis[t]; a < Dim; ++a) {
            parent[next] = t;
            axis[next++] = a;
          }
        }
      }
    }
  };
  static constexpr Monomials monomials{};

  struct Neighbour {
    std::uint32_t id, slot;
    std::array<double, Dim> offset; // (x_b - x_a) / r_f
  };
  // Per-thread scratch, kept from sweep to sweep.
  struct Scratch {
    std::vector<Neighbour> neighbours;
  };

public:
  ParticleScaleDamping() = default;
  // rate: 1/s; radius: r_f, m; interval: steps between sweeps; dt: s.
  // order: the fit's degree, 2 or 4.
  ParticleScaleDamping(double rate, int order, double radius, long long interval, double dt)
      : enabled_(rate > 0.0), rate_(rate), order_(order), radius_(radius), interval_(interval),
        numerator_(keep_factor_numerator(rate * static_cast<double>(interval) * dt)) {}

  bool enabled() const { return enabled_; }
  // A sweep follows the forward step that ends at time index t_index (and
  // its inverse precedes the reversed step that starts there) when t_index
  // is a multiple of the interval: a function of the time alone, so the
  // reversed run finds the sweeps where the forward run put them.
  bool due(long long time_index) const { return time_index % interval_ == 0; }

  // One sweep over every fluid particle. Forward (after the step): squeeze.
  // Reversed (before the step, momenta flipped): the inverse of the flipped
  // momenta. `inverse` undoes either of them. `buffers[k]` holds axis k's
  // buffers by slot; the count of damped particles goes to `damped` (minus
  // when unsqueezing). A momentum that would leave the lattice stops the run
  // with every particle as it was.
  void apply(State& state, std::array<std::vector<InformationBuffer>*, Dim> buffers, bool reversed, bool inverse,
             long long& damped, FailureSlot& failure, long long step) {
    if constexpr (Traits::is_lattice) {
      if (!enabled_ || numerator_ == keep_factor_denominator) return;
      plan(state);
      const bool unsqueezing = reversed != inverse;
      done_.assign(state.size(), 0);
      swept_ = 0;
      const int colours = static_cast<int>(colour_start_.size()) - 1;
      int colour_reached = colours;
      for (int c = 0; c < colours; ++c) {
        const int colour = unsqueezing ? colours - 1 - c : c;
        sweep_colour(state, buffers, colour, reversed, unsqueezing, failure);
        if (failure.failed) {
          colour_reached = c;
          break;
        }
      }
      if (failure.failed) {
        // Take back what this sweep did, newest first.
        for (int c = colour_reached; c >= 0; --c) {
          const int colour = unsqueezing ? colours - 1 - c : c;
          undo_colour(state, buffers, colour, reversed, unsqueezing);
        }
        failure.raise_if_failed(step);
      }
      damped += unsqueezing ? -swept_ : swept_;
    }
  }

  std::string describe() const {
    std::ostringstream text;
    text << "particle-scale damping at " << rate_ << " 1/s of p - m v_ref, v_ref the " << (order_ == 4 ? "quartic" : "quadratic")
         << " fit of the fluid "
         << "neighbours' velocities within " << radius_ << " m, every " << interval_
         << (interval_ == 1 ? " step" : " steps") << ": reversible (buffered), coloured cells, particles in id order";
    return text.str();
  }

private:
  // The cells' fluid particles in id order, grouped by colour.
  void plan(const State& state) {
    if (!grid_built_) {
      // Cells at least r_f wide (one lattice unit of margin, as the state's grid).
      grid_.build(state.grid.extent_real, radius_ / state.position_quantum, state.grid.periodic, 1.0);
      grid_built_ = true;
      colour_cells();
    }
    const auto& grid = grid_;
    const auto& particles = state.particles;
    const std::size_t count = state.size();
    const std::int64_t cells = grid.cells();
    cell_of_slot_.resize(count);
    cell_first_.assign(static_cast<std::size_t>(cells) + 1, 0);
    for (std::size_t a = 0; a < count; ++a) {
      std::array<Number, Dim> q;
      for (int axis = 0; axis < Dim; ++axis) q[axis] = particles.position[axis][a];
      cell_of_slot_[a] = static_cast<std::int32_t>(grid.cell_of(q));
      cell_first_[static_cast<std::size_t>(cell_of_slot_[a]) + 1]++;
    }
    for (std::int64_t c = 0; c < cells; ++c) cell_first_[c + 1] += cell_first_[c];
    members_.resize(count);
    fill_.assign(cell_first_.begin(), cell_first_.end() - 1);
    for (std::size_t a = 0; a < count; ++a) members_[fill_[cell_of_slot_[a]]++] = static_cast<std::uint32_t>(a);
    // In each cell: by id (the slots' order depends on the run's history).
#pragma omp parallel for schedule(static)
    for (std::int64_t c = 0; c < cells; ++c) {
      std::sort(members_.begin() + cell_first_[c], members_.begin() + cell_first_[c + 1],
                [&](std::uint32_t x, std::uint32_t y) { return particles.id[x] < particles.id[y]; });
    }
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    if (scratch_.size() < threads) scratch_.resize(threads);
  }

  // The cells grouped by colour: parity per axis, 2 (or 3) per axis. A
  // function of the grid alone, so it is built once with it.
  void colour_cells() {
    const auto& grid = grid_;
    const std::int64_t cells = grid.cells();
    int colours = 1;
    std::array<int, Dim> colours_on{};
    for (int axis = 0; axis < Dim; ++axis) {
      colours_on[axis] = grid.periodic[axis] && grid.count[axis] % 2 == 1 && grid.count[axis] > 1 ? 3 : 2;
      colours *= colours_on[axis];
    }
    colour_start_.assign(static_cast<std::size_t>(colours) + 1, 0);
    cells_by_colour_.resize(static_cast<std::size_t>(cells));
    colour_of_cell_.resize(static_cast<std::size_t>(cells));
    for (std::int64_t c = 0; c < cells; ++c) {
      std::int64_t rest = c;
      int colour = 0, stride = 1;
      for (int axis = 0; axis < Dim; ++axis) {
        const std::int64_t index = rest % grid.count[axis];
        rest /= grid.count[axis];
        int part = static_cast<int>(index % 2);
        if (colours_on[axis] == 3 && index == grid.count[axis] - 1) part = 2;
        colour += part * stride;
        stride *= colours_on[axis];
      }
      colour_of_cell_[c] = colour;
      colour_start_[static_cast<std::size_t>(colour) + 1]++;
    }
    for (int k = 0; k < colours; ++k) colour_start_[k + 1] += colour_start_[k];
    fill_.assign(colour_start_.begin(), colour_start_.end() - 1);
    for (std::int64_t c = 0; c < cells; ++c) cells_by_colour_[fill_[colour_of_cell_[c]]++] = c;
  }

  void sweep_colour(State& state, const std::array<std::vector<InformationBuffer>*, Dim>& buffers, int colour,
                    bool reversed, bool unsqueezing, FailureSlot& failure) {
    const std::int64_t first = colour_start_[colour], end = colour_start_[colour + 1];
    long long swept = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : swept)
    for (std::int64_t k = first; k < end; ++k) {
      Scratch& scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
      const std::int64_t cell = cells_by_colour_[k];
      const std::uint32_t begin = cell_first_[cell], stop = cell_first_[cell + 1];
      for (std::uint32_t i = 0; i < stop - begin; ++i) {
        const std::uint32_t a = members_[unsqueezing ? stop - 1 - i : begin + i];
        if (state.particles.kind[a] != Kind::fluid) continue;
        std::array<Number, Dim> reference;
        if (!reference_of(state, a, reversed, scratch, reference)) continue; // no fit: not damped
        if (!exchange_particle(state, buffers, a, reference, reversed, unsqueezing)) {
          failure.record(state.particles.id[a], "lattice overflow in the particle-scale damping");
          break;
        }
        done_[a] = 1;
        ++swept;
      }
    }
    swept_ += swept;
  }

  // Takes back the particles of one colour that the failing sweep changed.
  void undo_colour(State& state, const std::array<std::vector<InformationBuffer>*, Dim>& buffers, int colour,
                   bool reversed, bool unsqueezing) {
    const std::int64_t first = colour_start_[colour], end = colour_start_[colour + 1];
#pragma omp parallel for schedule(dynamic, 4)
    for (std::int64_t k = first; k < end; ++k) {
      Scratch& scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
      const std::int64_t cell = cells_by_colour_[k];
      const std::uint32_t begin = cell_first_[cell], stop = cell_first_[cell + 1];
      // Newest first: the reverse of the sweep's order in the cell.
      for (std::uint32_t i = 0; i < stop - begin; ++i) {
        const std::uint32_t a = members_[unsqueezing ? begin + i : stop - 1 - i];
        if (!done_[a]) continue;
        std::array<Number, Dim> reference;
        if (reference_of(state, a, reversed, scratch, reference)) {
          exchange_particle(state, buffers, a, reference, reversed, !unsqueezing);
        }
        done_[a] = 0;
      }
    }
  }

  // Both axes of particle a, the later axis first when unsqueezing; false,
  // nothing changed, when a momentum would leave the lattice.
  bool exchange_particle(State& state, const std::array<std::vector<InformationBuffer>*, Dim>& buffers, std::uint32_t a,
                         const std::array<Number, Dim>& reference, bool reversed, bool unsqueezing) const {
    auto& momentum = state.particles.momentum;
    for (int step = 0; step < Dim; ++step) {
      const int axis = unsqueezing ? Dim - 1 - step : step;
      if (!exchange_deviation(momentum[axis][a], reference[axis], (*buffers[axis])[a], numerator_, reversed,
                              unsqueezing)) {
        for (int back = step; back-- > 0;) {
          const int done = unsqueezing ? Dim - 1 - back : back;
          exchange_deviation(momentum[done][a], reference[done], (*buffers[done])[a], numerator_, reversed,
                             !unsqueezing);
        }
        return false;
      }
    }
    return true;
  }

  // R_a (of the unflipped momenta); false when no fit exists.
  bool reference_of(const State& state, std::uint32_t a, bool flipped, Scratch& scratch,
                    std::array<Number, Dim>& reference) const {
    const auto& particles = state.particles;
    const auto& grid = grid_;
    const auto& geometry = state.geometry;
    const double inverse_radius = 1.0 / radius_;
    const double radius_squared = radius_ * radius_;
    auto& neighbours = scratch.neighbours;
    neighbours.clear();
    // The 3^Dim cells around a's (each once: periodic axes have >= 3 cells).
    const std::int64_t own = cell_of_slot_[a];
    std::array<std::int64_t, Dim> index{};
    {
      std::int64_t rest = own;
      for (int axis = 0; axis < Dim; ++axis) {
        index[axis] = rest % grid.count[axis];
        rest /= grid.count[axis];
      }
    }
    constexpr int stencil = Dim == 2 ? 9 : 27;
    for (int code = 0; code < stencil; ++code) {
      int rest = code;
      std::int64_t cell = 0, stride = 1;
      bool inside = true;
      for (int axis = 0; axis < Dim; ++axis) {
        std::int64_t j = index[axis] + rest % 3 - 1;
        rest /= 3;
        if (j < 0 || j >= grid.count[axis]) {
          if (grid.periodic[axis] && grid.count[axis] >= 3) j = (j + grid.count[axis]) % grid.count[axis];
          else inside = false;
        }
        cell += j * stride;
        stride *= grid.count[axis];
      }
      if (!inside) continue;
      for (std::uint32_t k = cell_first_[cell]; k < cell_first_[cell + 1]; ++k) {
        const std::uint32_t b = members_[k];
        if (b == a || particles.kind[b] != Kind::fluid) continue;
        Neighbour neighbour{particles.id[b], b, {}};
        double r2 = 0.0;
        for (int axis = 0; axis < Dim; ++axis) {
          const Number d = geometry.separation(particles.position[axis][b], particles.position[axis][a], axis);
          const double metres = Traits::to_double(d) * state.position_quantum;
          neighbour.offset[axis] = metres * inverse_radius;
          r2 += metres * metres;
        }
        if (r2 >= radius_squared) continue;
        neighbours.push_back(neighbour);
      }
    }
    std::sort(neighbours.begin(), neighbours.end(), [](const Neighbour& x, const Neighbour& y) { return x.id < y.id; });
    std::array<double, Dim> velocity{};
    const bool fitted = (order_ == 4 && fit<quartic_terms>(state, neighbours, velocity)) ||
                        fit<quadratic_terms>(state, neighbours, velocity) || fit<linear_terms>(state, neighbours, velocity);
    if (!fitted) return false;
    const double mass = particles.mass[a];
    for (int axis = 0; axis < Dim; ++axis) {
      const double value = mass * velocity[axis] / state.momentum_quantum;
      if (!Traits::from_real(value, reference[axis])) return false;
      if (flipped && !Traits::negate(reference[axis], reference[axis])) return false;
    }
    return true;
  }

  // The basis at x: 1, the coordinates, then the products of each degree
  // (monomials): x_i x_j (i <= j), then x_i x_j x_k (i <= j <= k), ...
  template <int Terms>
  static void basis(const std::array<double, Dim>& x, double (&phi)[Terms]) {
    phi[0] = 1.0;
    for (int axis = 0; axis < Dim; ++axis) phi[1 + axis] = x[axis];
    for (int t = linear_terms; t < Terms; ++t) phi[t] = phi[monomials.parent[t]] * x[monomials.axis[t]];
  }

  // The weighted least-squares fit with the first Terms basis functions of
  // the neighbours' velocities, its value at the centre; false when the
  // normal matrix is singular to 1e-8 of its diagonal.
  template <int Terms>
  static bool fit(const State& state, const std::vector<Neighbour>& neighbours, std::array<double, Dim>& velocity) {
    if (static_cast<int>(neighbours.size()) < Terms) return false;
    const auto& particles = state.particles;
    double matrix[Terms][Terms] = {};
    double right[Dim][Terms] = {};
    for (const Neighbour& b : neighbours) {
      double r2 = 0.0;
      for (int axis = 0; axis < Dim; ++axis) r2 += b.offset[axis] * b.offset[axis];
      const double fall = 1.0 - r2;
      const double weight = fall * fall;
      double phi[Terms];
      basis<Terms>(b.offset, phi);
      const double scale = state.momentum_quantum / particles.mass[b.slot];
      for (int axis = 0; axis < Dim; ++axis) {
        const double v = Traits::to_double(particles.momentum[axis][b.slot]) * scale;
        for (int t = 0; t < Terms; ++t) right[axis][t] += weight * phi[t] * v;
      }
      for (int s = 0; s < Terms; ++s) {
        for (int t = s; t < Terms; ++t) matrix[s][t] += weight * phi[s] * phi[t];
      }
    }
    // Cholesky (upper), then the two triangular solves for each axis.
    double diagonal[Terms];
    for (int s = 0; s < Terms; ++s) diagonal[s] = matrix[s][s];
    for (int s = 0; s < Terms; ++s) {
      double pivot = matrix[s][s];
      for (int k = 0; k < s; ++k) pivot -= matrix[k][s] * matrix[k][s];
      if (!(pivot > 1e-8 * diagonal[s])) return false;
      const double root = std::sqrt(pivot);
      matrix[s][s] = root;
      for (int t = s + 1; t < Terms; ++t) {
        double value = matrix[s][t];
        for (int k = 0; k < s; ++k) value -= matrix[k][s] * matrix[k][t];
        matrix[s][t] = value / root;
      }
    }
    for (int axis = 0; axis < Dim; ++axis) {
      double y[Terms];
      for (int s = 0; s < Terms; ++s) {
        double value = right[axis][s];
        for (int k = 0; k < s; ++k) value -= matrix[k][s] * y[k];
        y[s] = value / matrix[s][s];
      }
      double x[Terms];
      for (int s = Terms - 1; s >= 0; --s) {
        double value = y[s];
        for (int k = s + 1; k < Terms; ++k) value -= matrix[s][k] * x[k];
        x[s] = value / matrix[s][s];
      }
      velocity[axis] = x[0];
    }
    return true;
  }

  bool enabled_ = false;
  double rate_ = 0.0;   // 1/s
  int order_ = 2;       // the fit's degree
  double radius_ = 0.0; // r_f, m
  long long interval_ = 1; // steps from one sweep to the next
  std::uint64_t numerator_ = keep_factor_denominator;
  long long swept_ = 0; // particles damped by the current sweep
  CellGrid<Dim> grid_; // cells at least r_f wide, built at the first sweep
  bool grid_built_ = false;
  // The plan of the last sweep (positions only), kept with its capacity;
  // the colours of the cells (the grid only), built once.
  std::vector<std::int32_t> cell_of_slot_;
  std::vector<std::uint32_t> cell_first_, fill_, members_;
  std::vector<int> colour_of_cell_;
  std::vector<std::int64_t> colour_start_, cells_by_colour_;
  std::vector<std::uint8_t> done_;
  std::vector<Scratch> scratch_;
};

} // namespace revsph
