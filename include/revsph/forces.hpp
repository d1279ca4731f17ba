// K(q): the impulses of one kick as a function of the positions alone.
// Summation density, pressure, the pair impulses (each rounded once and
// added to one particle and subtracted from the other in integers), gravity
// and the well-balancing lift.
#pragma once

#include "revsph/atmosphere/sounding.hpp"
#include "revsph/eos.hpp"
#include "revsph/failure.hpp"
#include "revsph/kernels.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/neighbour_loop.hpp"
#include "revsph/ranks.hpp"
#include "revsph/scene.hpp"
#include "revsph/slabs.hpp"
#include "revsph/terms/background_pressure.hpp"
#include "revsph/terms/density.hpp"
#include "revsph/terms/pressure.hpp"

#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

namespace revsph {

// Calls body(kernel) with the kernel of the given type and support radius (m).
template <int Dim, class Body>
void with_kernel(KernelType type, double support, Body&& body) {
  if (type == KernelType::wendland_c2) body(WendlandC2<Dim>(support));
  else body(CubicSpline<Dim>(support));
}

template <int Dim, class Number>
class Forces {
  using Traits = NumberTraits<Number>;
  using State = LatticeState<Dim, Number>;

public:
  Eos eos;
  KernelType kernel = KernelType::wendland_c2;
  std::array<double, Dim> gravity{}; // m/s^2
  BackgroundPressure background;
  double dt = 0;             // s
  double impulse_scale = 0;  // of the impulses evaluated last: (kick fraction of dt) dt / dp
  // A ramped flow start's body force along x, U(z) rate per unit mass, at
  // the time the positions stand at (set before each evaluation; rate 0
  // otherwise). A function of the time index and z: still K(q, t).
  struct Driving {
    BackgroundFlow flow;
    double rate = 0.0; // 1/s
  } driving;
  // The split of the state between the ranks (slabs.hpp), used while
  // state.ownership.split is set.
  Slabs<Dim, Number> slabs;

  Forces(const Scene& scene, double time_step) : eos(scene.eos), kernel(scene.kernel), dt(time_step) {
    for (int axis = 0; axis < Dim; ++axis) gravity[axis] = scene.gravity[axis];
    if (scene.background_pressure_fraction != 0.0) {
      background.fraction = scene.background_pressure_fraction;
      if (scene.sounding.enabled) {
        background.sounding = std::make_shared<const Sounding>(scene.sounding);
      } else {
        background.ground_pressure = scene.atmosphere_pressure(0.0);
        background.inverse_scale_height = 1.0 / scene.scale_height();
      }
    }
  }

  template <class Body>
  void with_scene_kernel(const State& state, Body&& body) const {
    with_kernel<Dim>(kernel, state.geometry.support, std::forward<Body>(body));
  }

  // Walls push but never pull: a wall particle's liquid pressure is floored
  // at zero (and its internal energy with it), so fluid does not stick to
  // walls. Still a function of positions only.
  double pressure_of(const State& state, std::size_t a, double rho) const {
    const double pressure = eos.pressure(rho, state.particles.eos_constant[a]);
    const bool floored = state.particles.kind[a] == Kind::wall && eos.type == EosType::liquid && pressure < 0;
    return floored ? 0.0 : pressure;
  }
  // The pressure the pair force uses: minus the well-balancing background.
  double pair_pressure_of(const State& state, std::size_t a, double rho) const {
    const double pressure = pressure_of(state, a, rho);
    return background.active() ? pressure - background.subtracted(state.real_coordinate(a, Dim - 1)) : pressure;
  }

  // Sort (unless `sorted`: the particles were sorted at these positions),
  // density, pressure and impulses at the current q, for a kick of `kick` dt.
  // On a split state the particles are exchanged first and the ghosts
  // dropped at the end (slabs.hpp); `sorted` is never set then.
  void evaluate(State& state, double kick, bool sorted, FailureSlot& failure, long long step) {
    impulse_scale = kick * dt / state.momentum_quantum;
    sort_and_density(state, sorted, failure, step);
    pressure(state, failure, step);
    impulses(state, failure, step);
    if constexpr (Slabs<Dim, Number>::supported) {
      // The cell grid keeps the sort's layout, ghosts included, until the
      // next sort: rank_load reads this rank's share of the pairs from it.
      if (state.ownership.split) slabs.drop_ghosts(state, impulse_);
    }
    state.impulses_valid = true;
  }

  // The summation density alone at the current q (the setup's): sorted,
  // and on a split state exchanged, with the ghosts' shares summed into
  // their owners and the ghosts dropped. The impulses are left invalid.
  void density_at_positions(State& state, FailureSlot& failure, long long step) {
    sort_and_density(state, false, failure, step);
    if constexpr (Slabs<Dim, Number>::supported) {
      if (state.ownership.split) slabs.drop_ghosts(state, impulse_);
    }
  }

  // The counts of `density` on this rank's pairs, summed over the ranks of a whole state.
  void density(State& state) const {
    if (state.continuity) return;
    const std::size_t count = state.size();
    const double inverse_quantum = 1.0 / state.density_quantum;
    with_scene_kernel(state, [&](const auto& kernel_function) {
      DensitySummation<std::decay_t<decltype(kernel_function)>> term{kernel_function, state.particles.mass.view(),
                                                                    inverse_quantum, state.density_count.data()};
      // The self term of this rank's particles; the sum over the ranks adds
      // every share once.
      const std::size_t first = state.grid.start[state.grid.rank_first_cell];
      const std::size_t end = state.grid.start[state.grid.rank_end_cell];
#pragma omp parallel for schedule(static)
      for (std::size_t a = 0; a < count; ++a) {
        if (a >= first && a < end) term.self(static_cast<std::uint32_t>(a));
        else state.density_count[a] = 0;
      }
      for_each_pair(state.particles, state.grid, state.geometry, term);
    });
    // A split state sums its ghosts' shares into their owners instead (evaluate).
    if (!state.ownership.split) ranks::sum(state.density_count.data(), count);
  }

  // The impulse on fluid slot a along `axis` from the last evaluation.
  const Number& impulse_on(std::size_t a, int axis) const { return impulse_[axis][a]; }
  // Where the impulses are, for the split and the gather of the state,
  // which move them with their particles.
  std::array<Number*, Dim>& impulse_arrays() { return impulse_; }

private:
  double* pressure_factor_ = nullptr;  // P / rho^2, in the state's pressure storage
  std::array<Number*, Dim> impulse_{}; // in the state's impulse storage

  // Sort (unless `sorted`) and the summation density, the ghosts' shares
  // summed into their owners and the owners' counts copied to the ghosts.
  void sort_and_density(State& state, bool sorted, FailureSlot& failure, long long step) {
    constexpr bool splittable = Slabs<Dim, Number>::supported;
    const bool split = splittable && state.ownership.split;
    if (!sorted) {
      if constexpr (splittable) {
        if (split) slabs.exchange(state, impulse_, failure, step);
      }
      state.sort_by_cell();
      if constexpr (splittable) {
        if (split) slabs.locate(state);
      }
    }
    density(state);
    if constexpr (splittable) {
      if (split) {
        slabs.sum_into_owners(state, std::array{state.density_count.data()}, failure, "lattice overflow in the density count");
        failure.raise_if_failed(step);
        slabs.copy_to_ghosts(state.density_count.data());
      }
    }
  }

  // P / rho^2 per particle. With several ranks holding the whole state
  // each computes its share of the slots and the shares are copied to all:
  // a particle's factor is the same double whichever rank computes it. A
  // split state computes its own particles' and its ghosts'.
  void pressure(State& state, FailureSlot& failure, long long step) {
    const std::size_t count = state.size();
    const bool split = state.ownership.split;
    pressure_factor_ = begin_lifetimes<double>(state.pressure_storage.get(), count);
    const ranks::Share share = split ? ranks::Share{0, count} : ranks::share_of(count);
#pragma omp parallel for schedule(static)
    for (std::size_t a = share.first; a < share.end; ++a) {
      const double rho = state.density_of(a);
      const double pressure = pair_pressure_of(state, a, rho);
      pressure_factor_[a] = pressure / (rho * rho);
      if (!std::isfinite(pressure_factor_[a]) || !(rho > 0)) {
        failure.record(state.particles.id[a], "non-finite pressure (density not positive?)");
      }
    }
    if (ranks::distributed() && !split) ranks::agree_on_failure(failure);
    failure.raise_if_failed(step);
    if (!split) ranks::share_values(pressure_factor_, count);
  }

  void impulses(State& state, FailureSlot& failure, long long step) {
    const std::size_t count = state.size();
    Number* first = reinterpret_cast<Number*>(state.impulse_storage.get());
    std::uninitialized_fill_n(first, Dim * count, Number(0));
    for (int axis = 0; axis < Dim; ++axis) impulse_[axis] = std::launder(first) + axis * count;
    auto& particles = state.particles;
    with_scene_kernel(state, [&](const auto& kernel_function) {
      using Kernel = std::decay_t<decltype(kernel_function)>;
      PressureImpulse<Kernel, Number, Dim> term{kernel_function, particles.mass.view(), pressure_factor_,
                                                particles.kind.data(), particles.id.data(), impulse_scale,
                                                impulse_, failure};
      for_each_pair(particles, state.grid, state.geometry, term);
    });
    std::size_t first_own = 0, end_own = count;
    if (state.ownership.split) {
      if constexpr (Slabs<Dim, Number>::supported) {
        slabs.sum_into_owners(state, impulse_, failure, "lattice overflow in the impulse");
        first_own = slabs.owned_first();
        end_own = slabs.owned_end();
      }
    } else if (ranks::distributed()) {
      sum_over_ranks(state, failure, step);
    }
    // Gravity: a constant impulse per particle, m g dt/2 rounded once (with
    // the well-balancing lift, a function of this particle's z and rho).
#pragma omp parallel for schedule(static)
    for (std::size_t a = first_own; a < end_own; ++a) {
      if (particles.kind[a] != Kind::fluid) continue;
      for (int axis = 0; axis < Dim; ++axis) {
        double acceleration = gravity[axis];
        if (axis == 0 && driving.rate != 0.0) acceleration += driving.flow.template at_particle<Dim>(state, a) * driving.rate;
        if (axis == Dim - 1 && background.active()) {
          const double rho = state.density_of(a);
          acceleration += background.lift(state.real_coordinate(a, axis), rho);
        }
        if (acceleration == 0.0) continue;
        Number impulse{};
        if (!Traits::from_real(particles.mass[a] * acceleration * impulse_scale, impulse) ||
            !Traits::add(impulse_[axis][a], impulse, impulse_[axis][a])) {
          failure.record(particles.id[a], "lattice overflow in the impulse");
        }
      }
    }
    failure.raise_if_failed(step);
  }

  // Each rank holds the impulses of its pairs: the sum over the ranks is
  // every pair's, in integers. A failure any rank saw stops every rank.
  void sum_over_ranks(State& state, FailureSlot& failure, long long step) {
    const std::size_t count = state.size();
    ranks::agree_on_failure(failure);
    failure.raise_if_failed(step);
    if constexpr (std::is_same_v<Number, std::int64_t> || std::is_same_v<Number, int128>) {
      for (int axis = 0; axis < Dim; ++axis) {
        ranks::sum(impulse_[axis], count);
        for (std::size_t a = 0; a < count; ++a) {
          if (impulse_[axis][a] == ranks::overflowed<Number>()) {
            failure.record(state.particles.id[a], "lattice overflow in the impulse");
          }
        }
      }
    }
    failure.raise_if_failed(step);
  }
};

} // namespace revsph
