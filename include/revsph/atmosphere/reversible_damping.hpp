// The Rayleigh sponge and the lateral relaxation zones made reversible:
// each damped momentum component keeps the bits its damping destroys in an
// information buffer (information_buffer.hpp), so the damping is a
// bijection on (p, B).
//
// Keep factor. n / d with d = 2^32 and n = n_z(z) n_x(x) / 2^32 (floor),
// n_z from a table of the sponge's keep factor at heights z_k = z_b + k dz
// and n_x from a table of the zones' keep factor at distances k dz from the
// nearer channel end, dz a power of two of lattice units (about 1 m). Both
// are computed once at setup from the rate profiles and interpolated
// linearly between entries in integers: no floating point and no libm at
// run time, so the factor is a function of the integer position alone and
// the reverse step sees the same factor as the forward one. Without zones
// n_x = 2^32 and n = n_z exactly; without a sponge n = n_x.
//
// Place in the step. Forward, the damping S follows the leapfrog step L:
// F = S L. The reversed step (momenta flipped, direction -1) is
// G = L (R S^-1 R), R the momentum flip: the inverse squeeze applied to the
// flipped momenta before the step, at the same positions the forward squeeze
// saw. Then R G R = F^-1, so flip, N steps, flip undoes N steps, buffers
// included.
#pragma once

#include "revsph/atmosphere/sponge.hpp"
#include "revsph/math.hpp"
#include "revsph/atmosphere/terrain.hpp"
#include "revsph/engine.hpp"
#include "revsph/failure.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice_state.hpp"

#include <algorithm>
#include <new>
#include <cmath>
#include <cstdint>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

template <int Dim, class Number>
class ReversibleDamping {
  using Traits = NumberTraits<Number>;
  using State = LatticeState<Dim, Number>;

public:
  ReversibleDamping() = default;
  // The tables for `sponge` and `zones` (either may be disabled) on the
  // state's lattice. The buffers are the state's (lattice_state.hpp): the
  // caller gives the state them when enabled().
  ReversibleDamping(const Sponge& sponge, const LateralZones& zones, const State& state, double dt) {
    if (!sponge.enabled && !zones.enabled) return;
    enabled_ = true;
    // dz: the power of two of lattice units nearest to 1 m (at least 1).
    const int exponent = std::max(0, -math::floor_log2(state.position_quantum)); // the quantum is a power of two
    shift_ = std::min(exponent, 62);
    const double dz = std::ldexp(state.position_quantum, shift_);
    if (sponge.enabled) {
      bottom_ = static_cast<int128>(std::floor((sponge.bottom - state.box_lower[Dim - 1]) / state.position_quantum));
      const double bottom = static_cast<double>(bottom_) * state.position_quantum; // m above the box's lower edge
      const auto entries = static_cast<std::size_t>(std::ceil((sponge.top - state.box_lower[Dim - 1] - bottom) / dz)) + 2;
      numerator_.resize(entries);
      for (std::size_t k = 0; k < entries; ++k) {
        const double z = state.box_lower[Dim - 1] + bottom + static_cast<double>(k) * dz;
        numerator_[k] = keep_factor_numerator(sponge.damping_rate(z) * dt);
      }
      // The profile must not damp less with height (the interpolation is
      // written for a falling n).
      for (std::size_t k = 1; k < entries; ++k) numerator_[k] = std::min(numerator_[k], numerator_[k - 1]);
    }
    if (zones.enabled) {
      if constexpr (Traits::is_lattice) extent_x_ = Traits::widen(state.geometry.extent[0]);
      const auto entries = static_cast<std::size_t>(std::ceil(zones.width / dz)) + 2;
      numerator_x_.resize(entries);
      for (std::size_t k = 0; k < entries; ++k) {
        const double distance = static_cast<double>(k) * dz; // from the nearer end, m
        numerator_x_[k] = keep_factor_numerator(zones.damping_rate(distance) * dt);
      }
      // The zones must not damp more away from the ends (the interpolation
      // is written for a rising n).
      for (std::size_t k = 1; k < entries; ++k) numerator_x_[k] = std::max(numerator_x_[k], numerator_x_[k - 1]);
    }
  }

  bool enabled() const { return enabled_; }

  // Buffers for every particle without a sponge or zones, for the other
  // reversible dissipation (pair_viscosity.hpp): enabled() from now on,
  // which the report and the snapshots follow.
  void hold_buffers() { enabled_ = true; }
  // The count the report gives as damped particle-steps; other reversible
  // dissipation adds its own damped steps to it.
  long long& damped_steps() { return damped_particle_steps_; }

  // n of the sponge's keep factor n / 2^32 at lattice height q_z.
  std::uint64_t numerator_at(int128 height) const {
    if (numerator_.empty() || height <= bottom_) return keep_factor_denominator;
    const auto offset = static_cast<std::uint64_t>(height - bottom_);
    const std::size_t k = static_cast<std::size_t>(offset >> shift_);
    if (k + 1 >= numerator_.size()) return numerator_.back();
    const std::uint64_t fraction = offset & ((std::uint64_t(1) << shift_) - 1);
    const std::uint64_t fall = numerator_[k] - numerator_[k + 1];
    const auto step = static_cast<std::uint64_t>((static_cast<uint128>(fall) * fraction) >> shift_);
    return numerator_[k] - step;
  }

  // n of the zones' keep factor n / 2^32 at lattice x position q_x in [0, extent).
  std::uint64_t zone_numerator_at(int128 position) const {
    if (numerator_x_.empty()) return keep_factor_denominator;
    const int128 distance = std::min(position, extent_x_ - position);
    const auto offset = static_cast<std::uint64_t>(std::max<int128>(distance, 0));
    const std::size_t k = static_cast<std::size_t>(offset >> shift_);
    if (k + 1 >= numerator_x_.size()) return keep_factor_denominator;
    const std::uint64_t fraction = offset & ((std::uint64_t(1) << shift_) - 1);
    const std::uint64_t rise = numerator_x_[k + 1] - numerator_x_[k];
    const auto step = static_cast<std::uint64_t>((static_cast<uint128>(rise) * fraction) >> shift_);
    return numerator_x_[k] + step;
  }

  // n of the combined keep factor n / 2^32 of the particle in slot a.
  std::uint64_t keep_numerator(const State& state, std::size_t a) const {
    const std::uint64_t height = numerator_at(Traits::widen(state.particles.position[Dim - 1][a]));
    const std::uint64_t lateral = zone_numerator_at(Traits::widen(state.particles.position[0][a]));
    if (lateral == keep_factor_denominator) return height;
    return static_cast<std::uint64_t>((static_cast<uint128>(height) * lateral) >> 32);
  }

  // One application to every fluid particle in the layer. Forward (after
  // the step): squeeze. Reversed (before the step, momenta flipped): the
  // inverse squeeze of the flipped momenta. `inverse` undoes either of them
  // (a failing step takes back what it did). The x reference of particle a
  // is round(m_a U / dp), an integer, so adding and subtracting it is exact.
  // A component that does not fit the lattice stops the run with every
  // particle as it was.
  void apply(State& state, const BackgroundFlow& flow, bool reversed, bool inverse, FailureSlot& failure, long long step) {
    if constexpr (Traits::is_lattice) {
      if (enabled_) apply_on_lattice(state, flow, reversed, inverse, failure, step);
    }
  }

private:
  void apply_on_lattice(State& state, const BackgroundFlow& flow, bool reversed, bool inverse, FailureSlot& failure,
                        long long step) {
    const bool unsqueezing = reversed != inverse;
    auto& particles = state.particles;
    const std::size_t count = state.size();
    auto& buffer_x = state.buffer_x;
    auto& buffer_z = state.buffer_z;
    done_.resize(count);
    long long damped = 0;
#pragma omp parallel for schedule(static) reduction(+ : damped)
    for (std::size_t a = 0; a < count; ++a) {
      done_[a] = 0;
      if (particles.kind[a] != Kind::fluid) continue;
      const std::uint64_t n = keep_numerator(state, a);
      if (n == keep_factor_denominator) continue;
      const std::uint32_t id = particles.id[a];
      const Number reference = reference_of(state, a, flow);
      // No exception may leave the parallel loop: a buffer that cannot grow
      // (allocation failure) stops the run like an overflow, with the
      // particle's x component taken back.
      bool x_done = false;
      try {
        if (!exchange_deviation(particles.momentum[0][a], reference, buffer_x[a], n, reversed, unsqueezing)) {
          failure.record(id, "lattice overflow in the reversible damping");
          continue;
        }
        x_done = true;
        if (!exchange_deviation(particles.momentum[Dim - 1][a], Number(0), buffer_z[a], n, reversed, unsqueezing)) {
          exchange_deviation(particles.momentum[0][a], reference, buffer_x[a], n, reversed, !unsqueezing);
          failure.record(id, "lattice overflow in the reversible damping");
          continue;
        }
      } catch (const std::bad_alloc&) {
        if (x_done) exchange_deviation(particles.momentum[0][a], reference, buffer_x[a], n, reversed, !unsqueezing);
        failure.record(id, "out of memory for the reversible damping's buffers");
        continue;
      }
      done_[a] = 1;
      ++damped;
    }
    // On a split state a failure on any rank takes the whole call back on every rank.
    if (ranks::state_split()) ranks::agree_on_failure(failure);
    if (failure.failed) {
#pragma omp parallel for schedule(static)
      for (std::size_t a = 0; a < count; ++a) {
        if (!done_[a]) continue;
        const std::uint64_t n = keep_numerator(state, a);
        exchange_deviation(particles.momentum[Dim - 1][a], Number(0), buffer_z[a], n, reversed, !unsqueezing);
        exchange_deviation(particles.momentum[0][a], reference_of(state, a, flow), buffer_x[a], n, reversed, !unsqueezing);
      }
      failure.raise_if_failed(step);
    }
    damped_particle_steps_ += unsqueezing ? -damped : damped;
  }

public:

  // Bits held, summed over the state's buffers (this rank's share on a
  // split state), and the most held by one particle.
  static std::uint64_t bits_total(const State& state) {
    std::uint64_t total = 0;
    for (std::size_t a = 0; a < state.buffer_x.size(); ++a) total += state.buffer_x[a].bit_length() + state.buffer_z[a].bit_length();
    return total;
  }
  static std::uint64_t bits_max_particle(const State& state) {
    std::uint64_t largest = 0;
    for (std::size_t a = 0; a < state.buffer_x.size(); ++a) {
      largest = std::max<std::uint64_t>(largest, state.buffer_x[a].bit_length() + state.buffer_z[a].bit_length());
    }
    return largest;
  }
  long long damped_particle_steps() const { return damped_particle_steps_; }

  DissipationReport report(const State& state) const {
    if (!enabled_) return {};
    return {true, bits_total(state), bits_max_particle(state), damped_particle_steps_};
  }

  // The buffers into the record by id; `slot` is the state's id -> slot table.
  void export_buffers(const State& state, std::span<const std::uint32_t> slot, StateRecord& record) const {
    record.sponge_buffer_x.clear();
    record.sponge_buffer_z.clear();
    if (enabled_) {
      record.sponge_buffer_x.reserve(slot.size());
      record.sponge_buffer_z.reserve(slot.size());
      for (const std::uint32_t a : slot) {
        record.sponge_buffer_x.push_back(state.buffer_x[a]);
        record.sponge_buffer_z.push_back(state.buffer_z[a]);
      }
    }
    record.damped_particle_steps = damped_particle_steps_;
  }
  // The record's buffers of `rows` (import_particles: slot a holds row
  // rows[a], each row at most once) moved into the state: those rows of
  // the record are left empty. A record without buffers (a snapshot of a
  // scene without the reversible sponge) is refused for a scene with one,
  // and the other way round. `damped_steps_here`: the record's damped
  // particle-steps count on this rank (on a split state, rank 0's share).
  void import_buffers(StateRecord& record, State& state, const std::vector<std::uint32_t>& rows, bool damped_steps_here) {
    const std::size_t expected = enabled_ ? record.size() : 0;
    if (record.sponge_buffer_x.size() != expected || record.sponge_buffer_z.size() != expected) {
      throw InputError(std::string("restart: ") +
                       (enabled_ ? "the scene has a reversible sponge, the state has no sponge buffers for it"
                                 : "the state holds sponge buffers, the scene has no reversible sponge"));
    }
    if (!enabled_) return;
    state.buffer_x.resize(rows.size());
    state.buffer_z.resize(rows.size());
    for (std::size_t a = 0; a < rows.size(); ++a) {
      state.buffer_x[a] = std::move(record.sponge_buffer_x[rows[a]]);
      state.buffer_z[a] = std::move(record.sponge_buffer_z[rows[a]]);
    }
    damped_particle_steps_ = damped_steps_here ? record.damped_particle_steps : 0;
  }

  // Empties every buffer of the state (the state at t = 0, after the irreversible setup).
  void clear(State& state) {
    for (auto& buffer : state.buffer_x) buffer = InformationBuffer();
    for (auto& buffer : state.buffer_z) buffer = InformationBuffer();
    damped_particle_steps_ = 0;
  }

  // The lines `info` lists the damping under, among the reversible terms.
  std::vector<std::string> describe(const Sponge& sponge, const LateralZones& zones) const {
    std::vector<std::string> lines;
    std::ostringstream table;
    table << ": reversible (buffered), keep factor n/2^32 tabulated every " << std::ldexp(1.0, shift_) << " lattice units";
    if (sponge.enabled) lines.push_back(describe_sponge(sponge) + table.str());
    if (zones.enabled) lines.push_back(describe_lateral_zones(zones) + table.str());
    return lines;
  }

private:
  static Number reference_of(const State& state, std::size_t a, const BackgroundFlow& flow) {
    Number reference{};
    Traits::from_real(state.particles.mass[a] * flow.at_particle<Dim>(state, a) / state.momentum_quantum, reference);
    return reference;
  }
  bool enabled_ = false;
  int shift_ = 0;            // dz = 2^shift lattice units
  int128 bottom_ = 0;        // lattice height of z_b
  std::vector<std::uint64_t> numerator_; // the sponge's n at z_b + k dz (empty: no sponge)
  int128 extent_x_ = 0;      // the periodic x extent, lattice units
  std::vector<std::uint64_t> numerator_x_; // the zones' n at k dz from the nearer end (empty: no zones)
  std::vector<std::uint8_t> done_; // by slot: applied in the current call (for the undo of a failing one)
  long long damped_particle_steps_ = 0;
};

} // namespace revsph
