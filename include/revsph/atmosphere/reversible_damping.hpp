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
  // state's lattice, and empty buffers for each of the scene's `particles`
  // (by id: a buffer stays with its particle through sorts).
  ReversibleDamping(const Sponge& sponge, const LateralZones& zones, const State& state, double dt, std::size_t particles) {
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
    buffer_x_.resize(particles);
    buffer_z_.resize(particles);
    done_.resize(particles);
  }

  bool enabled() const { return enabled_; }

  // Empty buffers for every particle without a sponge or zones: the
  // buffers of the other reversible dissipation (pair_viscosity.hpp).
  void hold_buffers(std::size_t count) {
    if (enabled_) return;
    enabled_ = true;
    buffer_x_.resize(count);
    buffer_z_.resize(count);
    done_.resize(count);
  }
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
        if (!exchange_deviation(particles.momentum[0][a], reference, buffer_x_[id], n, reversed, unsqueezing)) {
          failure.record(id, "lattice overflow in the reversible damping");
          continue;
        }
        x_done = true;
        if (!exchange_deviation(particles.momentum[Dim - 1][a], Number(0), buffer_z_[id], n, reversed, unsqueezing)) {
          exchange_deviation(particles.momentum[0][a], reference, buffer_x_[id], n, reversed, !unsqueezing);
          failure.record(id, "lattice overflow in the reversible damping");
          continue;
        }
      } catch (const std::bad_alloc&) {
        if (x_done) exchange_deviation(particles.momentum[0][a], reference, buffer_x_[id], n, reversed, !unsqueezing);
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
        const std::uint32_t id = particles.id[a];
        exchange_deviation(particles.momentum[Dim - 1][a], Number(0), buffer_z_[id], n, reversed, !unsqueezing);
        exchange_deviation(particles.momentum[0][a], reference_of(state, a, flow), buffer_x_[id], n, reversed, !unsqueezing);
      }
      failure.raise_if_failed(step);
    }
    damped_particle_steps_ += unsqueezing ? -damped : damped;
  }

public:

  // Bits held, summed over all buffers, and the most held by one particle.
  std::uint64_t bits_total() const {
    std::uint64_t total = 0;
    for (std::size_t id = 0; id < buffer_x_.size(); ++id) total += buffer_x_[id].bit_length() + buffer_z_[id].bit_length();
    return total;
  }
  std::uint64_t bits_max_particle() const {
    std::uint64_t largest = 0;
    for (std::size_t id = 0; id < buffer_x_.size(); ++id) {
      largest = std::max<std::uint64_t>(largest, buffer_x_[id].bit_length() + buffer_z_[id].bit_length());
    }
    return largest;
  }
  long long damped_particle_steps() const { return damped_particle_steps_; }

  DissipationReport report() const {
    if (!enabled_) return {};
    return {true, bits_total(), bits_max_particle(), damped_particle_steps_};
  }

  void export_buffers(StateRecord& record) const {
    record.sponge_buffer_x = buffer_x_;
    record.sponge_buffer_z = buffer_z_;
    record.damped_particle_steps = damped_particle_steps_;
  }
  // A record without buffers (a snapshot of a scene without the reversible
  // sponge) is refused for a scene with one, and the other way round.
  void import_buffers(const StateRecord& record) {
    const std::size_t expected = enabled_ ? buffer_x_.size() : 0;
    if (record.sponge_buffer_x.size() != expected || record.sponge_buffer_z.size() != expected) {
      throw InputError(std::string("restart: ") +
                       (enabled_ ? "the scene has a reversible sponge, the state has no sponge buffers for it"
                                 : "the state holds sponge buffers, the scene has no reversible sponge"));
    }
    if (!enabled_) return;
    buffer_x_ = record.sponge_buffer_x;
    buffer_z_ = record.sponge_buffer_z;
    damped_particle_steps_ = record.damped_particle_steps;
  }

  // Empties every buffer (the state at t = 0, after the irreversible setup).
  void clear() {
    for (auto& buffer : buffer_x_) buffer = InformationBuffer();
    for (auto& buffer : buffer_z_) buffer = InformationBuffer();
    damped_particle_steps_ = 0;
  }

  // The buffers in id order, x then z: for the hash, the comparison and snapshots.
  const std::vector<InformationBuffer>& buffers_x() const { return buffer_x_; }
  const std::vector<InformationBuffer>& buffers_z() const { return buffer_z_; }
  std::vector<InformationBuffer>& buffers_x() { return buffer_x_; }
  std::vector<InformationBuffer>& buffers_z() { return buffer_z_; }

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
  std::vector<InformationBuffer> buffer_x_, buffer_z_; // by id
  std::vector<std::uint8_t> done_; // by slot: applied in the current call (for the undo of a failing one)
  long long damped_particle_steps_ = 0;
};

} // namespace revsph
