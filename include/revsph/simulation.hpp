// The stepper: kick-drift-kick leapfrog (and its symmetric compositions) as
// integer shears on the lattice.
//   kick  p += K(q)   K: rounded pair impulses, a function of positions only
//   drift q += D(p)   D(p) = round(p dp dt / (m dq)), odd in p
// so that flip, step, flip undoes a step bit for bit. The state lives in
// lattice_state.hpp, K(q) in forces.hpp, the setup in simulation_setup.hpp,
// lattice_setup.hpp and atmosphere/, the read-only views in diagnostics.hpp.
#pragma once

#include "revsph/atmosphere/atmosphere.hpp"
#include "revsph/atmosphere/profile_setup.hpp"
#include "revsph/atmosphere/wave_mode_excitation.hpp"
#include "revsph/diagnostics.hpp"
#include "revsph/energy_watch.hpp"
#include "revsph/engine.hpp"
#include "revsph/failure.hpp"
#include "revsph/forces.hpp"
#include "revsph/integrator.hpp"
#include "revsph/lattice_setup.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/pair_viscosity.hpp"
#include "revsph/particle_scale_damping.hpp"
#include "revsph/setup.hpp"
#include "revsph/state_record.hpp"
#include "revsph/terms/continuity.hpp"

#include <csignal>
#include <memory>
#include <sstream>

namespace revsph {

template <int Dim, class Number>
class Simulation final : public Engine {
  using Traits = NumberTraits<Number>;

public:
  Simulation(const Scene& scene, const LatticeChoice& lattice, EngineStart start = EngineStart::fresh);
  // The failure checks stop being collective with the last split state.
  ~Simulation() override {
    if (split()) ranks::set_state_split(false);
  }

  void advance(long long steps, const ProgressCallback& progress) override;
  void flip_momenta() override;
  std::uint64_t state_hash() override {
    return read_on_root(std::uint64_t{0}, [&] {
      const std::uint64_t phase_space = phase_space_hash_of(live_view());
      const ConveyorTable calibration = atmosphere_.walls.calibration(); // by id, for this hash only
      const LiveParts<Dim, Number> parts{state_,        state_.slots_by_id(), info_.lattice.width,
                                         info_.lattice.quanta, signed_steps_, direction_,
                                         calibration};
      return state_hash_of_parts(parts, phase_space, dt_, scene_.canonical_text);
    });
  }
  std::uint64_t phase_space_hash() override {
    return read_on_root(std::uint64_t{0}, [&] { return phase_space_hash_of(live_view()); });
  }
  LatticeArrays lattice_arrays() override;
  void perturb_position(std::size_t id, int axis, long long units) override;
  // On a split state the reads below combine the ranks' shares (collective).
  std::vector<std::string> total_momentum() const override {
    require_slabs("total_momentum");
    return total_momentum_of(state_, split());
  }
  EnergyReport energy() override {
    require_slabs("energy");
    ensure_forces();
    return energy_of(state_, forces_, split());
  }
  double max_speed() const override {
    require_slabs("max_speed");
    const double local = max_speed_of(state_, atmosphere_.current_flow());
    return split() ? ranks::largest(local) : local;
  }
  double max_speed_seen() const override {
    require_slabs("max_speed_seen");
    return split() ? ranks::largest(max_speed_seen_) : max_speed_seen_;
  }
  DissipationReport dissipation() const override {
    require_slabs("dissipation");
    DissipationReport report = atmosphere_.reversible_damping.report(state_);
    if (split() && report.buffered) report = dissipation_over_ranks(report);
    return report;
  }
  double wave_mode_amplitude() const override {
    require_slabs("wave_mode_amplitude");
    return scene_.wave_mode.enabled ? wave_mode_amplitude_of(state_, scene_, split()) : std::nan("");
  }
  double energy_change_max() const override { return energy_watch_.largest; }
  // From the grid of the last sort, which a split state keeps with its
  // ghosts until the next one.
  RankLoad rank_load() const override {
    const auto& grid = state_.grid;
    return {static_cast<std::int64_t>(grid.start[grid.rank_end_cell] - grid.start[grid.rank_first_cell]),
            grid.rank_pair_candidates(), forces_.slabs.migrated(), forces_.slabs.migrated_across_seam()};
  }
  void check_energy() override;
  std::pair<Vector3, Vector3> fluid_bounds() const override {
    require_slabs("fluid_bounds");
    return fluid_bounds_of(state_, split());
  }
  // Rank 0 alone keeps the reference of a split state.
  void save_reference() override {
    const WholeStateOnRoot hold(*this);
    if (gathered_to_root_ && !ranks::root()) reference_ = ReferenceState<Dim, Number>{};
    else reference_.save(live_view());
  }
  CompareReport compare_to_reference() override {
    const bool collective = whole_held_ == 0 && split();
    CompareReport report = read_on_root(CompareReport{}, [&] { return compare_to(live_view(), reference_); });
    if (collective) broadcast_report(report);
    return report;
  }
  const EngineInfo& info() const override { return info_; }
  long long steps_done() const override { return steps_; }
  double time() const override { return static_cast<double>(signed_steps_) * dt_; }
  int direction() const override { return direction_; }
  StateRecord export_state() override;
  StateRecord export_header() override;
  void export_rows(std::size_t first, std::size_t end, StateRecord& piece) override;
  using Engine::import_state;
  void import_state(StateRecord&& record) override;
  void hold_whole_on_root() override;
  void release_whole() override;
  void request_stop() override { stop_ = 1; }
  void clear_stop() override { stop_ = 0; }
  bool stop_requested() const override { return stop_ != 0; }

private:
  bool split() const { return state_.ownership.split; }
  // The reads that combine the ranks' shares need every rank's own slab.
  void require_slabs(const char* read) const {
    if (gathered_to_root_) throw std::logic_error(std::string(read) + " while the whole state is held on rank 0");
  }
  // A split state gathered, with its forces, onto every rank (until the
  // next advance() splits it again) or onto rank 0 alone (until
  // release_whole); collective. Whether the state was split. The forces
  // are computed in any case.
  bool gather_split(bool every_rank);
  // `read()` of the whole state. Not held and split: collective, read on
  // rank 0 and copied to every rank (the plain value types; others get
  // `otherwise` and copy what they need). Held or not split: local.
  template <class Value, class Read>
  Value read_on_root(Value otherwise, Read&& read) {
    const bool collective = whole_held_ == 0 && split();
    WholeStateOnRoot hold(*this);
    Value value = (!collective || ranks::root()) ? read() : otherwise;
    if constexpr (std::is_arithmetic_v<Value>) {
      if (collective) ranks::broadcast_from_root(&value, sizeof value);
    }
    return value;
  }
  static void broadcast_report(CompareReport& report);
  // Whole to split (slabs.hpp), before the steps of advance(), when the
  // run can be split (split_capable_).
  void split_state();
  // Whether this run splits its state between the ranks (info_.rank_layout
  // says why not), from the scene and the cell grid.
  void choose_rank_layout(const Scene& scene);
  // The fluid and wall particles and the first particle's mass into info_,
  // over the ranks of a split setup.
  void count_particles(bool over_ranks);
  DissipationReport dissipation_over_ranks(const DissipationReport& local) const;
  // The state and its dissipation buffers in id order, for the hash and the comparison.
  LatticeView<Dim, Number> live_view() { return view_of(state_); }
  void step();
  // Forces for a kick of `kick` dt (the first kick of a step unless told
  // otherwise); `sorted` skips the sort when the particles were sorted at
  // these positions.
  void compute_forces(double kick, bool sorted = false) {
    forces_.driving = {atmosphere_.flow, atmosphere_.driving_rate()};
    forces_.evaluate(state_, kick, sorted, failure_, steps_);
  }
  void compute_forces() { compute_forces(kick_scale_.front()); }
  // The pair viscosity at the dissipation site (see step()).
  void apply_viscosity(bool reversed, bool inverse, FailureSlot& failure) {
    if constexpr (Dim == 2) {
      if (!viscosity_.enabled()) return;
      auto& damping = atmosphere_.reversible_damping;
      viscosity_.apply(state_, {&state_.buffer_x, &state_.buffer_z}, reversed, inverse, damping.damped_steps(),
                       failure, steps_);
    }
  }
  // The particle-scale damping at the dissipation site (see step()).
  void apply_particle_scale_damping(bool reversed, bool inverse, FailureSlot& failure) {
    if constexpr (Dim == 2) {
      if (!particle_scale_damping_.enabled() || relaxing_) return;
      // The time index the forward step ends at, or the reversed one starts at.
      if (!particle_scale_damping_.due(reversed ? signed_steps_ : signed_steps_ + 1)) return;
      auto& damping = atmosphere_.reversible_damping;
      particle_scale_damping_.apply(state_, {&state_.buffer_x, &state_.buffer_z}, reversed, inverse,
                                    damping.damped_steps(), failure, steps_);
    }
  }
  void ensure_forces() {
    if (!state_.impulses_valid) compute_forces();
  }
  // p += sign K; q += sign D(p) over fraction * dt. Forward (sign +1) is
  // checked for the whole set first and then applied, so a failing
  // sub-step changes nothing; sign -1 undoes one exactly.
  void kick(int sign = 1);
  void drift(double fraction, int sign = 1);
  bool displacement(std::size_t a, int axis, double scale, Number& out) const {
    return Traits::from_real(Traits::to_double(state_.particles.momentum[axis][a]) * scale, out);
  }
  // Continuity density: rho += sign (fraction dt) drho/dt at the current q
  // and p (a failing call takes back what it added before it throws).
  void apply_continuity(double fraction, int sign);
  // The step's sub-steps in order: K0, then per stage i (D_i K_i+1), with
  // the continuity density (C_i D_i C_i K_i+1). Undoes the first
  // `operations_done` of them from the end, with exact inverses.
  void undo(int operations_done);
  void negate_momenta();
  // Undoes the last `steps` whole steps: flip, step, flip.
  void rewind(long long steps);
  // The conveyor calibration a state holds is the one the run uses (a
  // restart engine calibrates none). A state without one (a snapshot
  // written before snapshots kept the table) takes the one a fresh set-up
  // of the scene calibrates, which every rank builds; the calibration comes
  // before the relaxation, so that set-up skips it.
  void import_calibration(const StateRecord& record) {
    if (record.conveyor.empty()) {
      if (scene_.terrain.enabled) {
        Scene unrelaxed = scene_;
        unrelaxed.relaxation_steps = 0;
        const Simulation fresh(unrelaxed, info_.lattice, EngineStart::fresh);
        atmosphere_.walls.use_calibration(fresh.atmosphere_.walls.calibration());
      }
      return;
    }
    if (!scene_.terrain.enabled) throw InputError("restart: the state holds a conveyor calibration, the scene has no terrain");
    atmosphere_.walls.use_calibration(record.conveyor);
  }
  // The sponge, the lateral zones and the pair viscosity, reversible
  // (buffered) or not, and the lines `info` lists them under.
  void set_up_dissipation(const Scene& scene);
  // Damped steps before t = 0 (irreversible, a setup step).
  void relax(long long steps, double damping);

  Scene scene_;
  EngineInfo info_;
  double dt_ = 0;
  std::vector<double> substep_;    // gamma_i, substep lengths in units of dt
  std::vector<double> kick_scale_; // kick lengths in units of dt (integrator.hpp)
  double drift_scale_ = 0;         // dt dp / dq, divided by the particle mass

  LatticeState<Dim, Number> state_;
  Forces<Dim, Number> forces_;
  Atmosphere<Dim, Number> atmosphere_;
  PairViscosity<Dim, Number> viscosity_; // holds its buffers in atmosphere_.reversible_damping
  ParticleScaleDamping<Dim, Number> particle_scale_damping_; // the same
  FailureSlot failure_;
  ReferenceState<Dim, Number> reference_; // the state at save_reference

  long long steps_ = 0;
  long long signed_steps_ = 0;
  int direction_ = 1;
  volatile std::sig_atomic_t stop_ = 0;
  double max_speed_seen_ = 0; // m/s
  EnergyWatch energy_watch_;
  double energy_floor_ = 0; // J, smallest scale the energy change is measured against
  bool relaxing_ = false;   // in the damped steps before t = 0: the particle-scale damping is off
  bool split_capable_ = false; // several ranks, and every term of the scene works on a split state
  int whole_held_ = 0;          // holds of the whole state on rank 0 (hold_whole_on_root), on every rank
  bool gathered_to_root_ = false; // the outermost hold gathered a split state onto rank 0
};

// ---------------------------------------------------------------------------
template <int Dim, class Number>
void Simulation<Dim, Number>::kick(int sign) {
  auto& particles = state_.particles;
  const std::size_t count = state_.size();
  if (sign > 0) {
    // Check every particle before changing any: a failing kick changes nothing.
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < count; ++a) {
      if (particles.kind[a] != Kind::fluid) continue;
      for (int axis = 0; axis < Dim; ++axis) {
        Number result{};
        if (!Traits::add(particles.momentum[axis][a], forces_.impulse_on(a, axis), result)) {
          failure_.record(particles.id[a], "lattice overflow in the momentum");
        }
      }
    }
    failure_.raise_if_failed(steps_);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      Number& p = particles.momentum[axis][a];
      if (sign > 0) Traits::add(p, forces_.impulse_on(a, axis), p);
      else Traits::sub(p, forces_.impulse_on(a, axis), p); // restores a value that was there
    }
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::drift(double fraction, int sign) {
  auto& particles = state_.particles;
  const auto& geometry = state_.geometry;
  const std::size_t count = state_.size();
  const double drift_scale = fraction * drift_scale_;
  if (sign > 0) {
    // Check every particle before moving any: a failing drift moves nothing.
    double largest_squared = 0; // fastest |p - m U|^2 / m^2 seen at this drift, (m/s)^2
    const BackgroundFlow flow = atmosphere_.current_flow();
#pragma omp parallel for schedule(static) reduction(max : largest_squared)
    for (std::size_t a = 0; a < count; ++a) {
      if (particles.kind[a] != Kind::fluid) continue;
      const double scale = drift_scale / particles.mass[a];
      const double mass = particles.mass[a];
      largest_squared = std::max(largest_squared, momentum_squared(state_, a, flow) / (mass * mass));
      for (int axis = 0; axis < Dim; ++axis) {
        Number d{}, q{};
        if (!displacement(a, axis, scale, d) || !Traits::add(particles.position[axis][a], d, q)) {
          failure_.record(particles.id[a], "lattice overflow in the position");
        } else if (!geometry.periodic[axis] && (q < Number(0) || q >= geometry.extent[axis])) {
          failure_.record(particles.id[a], "particle left the domain");
        } else if (!geometry.periodic[axis] && (q < state_.wall_inner_lower[axis] || q > state_.wall_inner_upper[axis])) {
          failure_.record(particles.id[a], "particle entered the wall");
        }
      }
    }
    failure_.raise_if_failed(steps_);
    max_speed_seen_ = std::max(max_speed_seen_, std::sqrt(largest_squared));
  }
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles.kind[a] != Kind::fluid) continue;
    const double scale = drift_scale / particles.mass[a];
    for (int axis = 0; axis < Dim; ++axis) {
      Number d{};
      displacement(a, axis, scale, d);
      Number& q = particles.position[axis][a];
      if (sign > 0) q += d;
      else q -= d;
      // Periodic axes wrap in integers: modular addition, undone exactly.
      if (geometry.periodic[axis]) {
        if (q >= geometry.extent[axis]) q -= geometry.extent[axis];
        else if (q < Number(0)) q += geometry.extent[axis];
      }
    }
  }
  // Leapfrog has one drift a step (the flow scenes refuse other
  // integrators): after it the walls stand at the step's end, after its
  // undo at its start.
  atmosphere_.after_drift(state_, sign > 0 ? signed_steps_ + direction_ : signed_steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::apply_continuity(double fraction, int sign) {
  if (sign < 0) state_.sort_by_cell(); // undoing: the positions may have moved since the last sort
  std::array<const Number*, Dim> momentum;
  for (int axis = 0; axis < Dim; ++axis) momentum[axis] = state_.particles.momentum[axis].data();
  auto apply = [&](double scale) {
    // With several ranks, rank 0 keeps the counts and the others start
    // from zero: the sum over the ranks is the counts plus every pair's share.
    const bool distributed = ranks::distributed();
    if (distributed && !ranks::root()) std::fill(state_.density_count.begin(), state_.density_count.end(), 0);
    forces_.with_scene_kernel(state_, [&](const auto& kernel) {
      ContinuityDensity<std::decay_t<decltype(kernel)>, Number, Dim> term{
          kernel, state_.particles.mass.view(), momentum, state_.particles.id.data(), state_.momentum_quantum, scale,
          state_.density_count.data(), failure_};
      for_each_pair(state_.particles, state_.grid, state_.geometry, term);
    });
    if (distributed) {
      ranks::sum(state_.density_count.data(), state_.density_count.size());
      ranks::agree_on_failure(failure_);
    }
  };
  const double scale = sign * fraction * dt_ / state_.density_quantum;
  apply(scale);
  if (failure_.failed) {
    // The failing pairs added nothing; the same pairs with -scale take the rest back.
    FailureSlot first = failure_;
    apply(-scale);
    failure_ = first;
    failure_.raise_if_failed(steps_);
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::undo(int operations_done) {
  // Every sub-step is undone at the state it was made from, which undoing
  // the later ones has restored: a kick's impulses are recomputed at the
  // positions (and continuity density) they were made at.
  const int per_stage = state_.continuity ? 4 : 2;
  while (operations_done > 0) {
    const int index = --operations_done;
    if (index == 0) {
      compute_forces(kick_scale_[0]);
      kick(-1);
      continue;
    }
    const int stage = (index - 1) / per_stage;
    const int position = (index - 1) % per_stage;
    if (position == per_stage - 1) {
      compute_forces(kick_scale_[stage + 1]);
      kick(-1);
    } else if (state_.continuity && position != 1) {
      apply_continuity(0.5 * substep_[stage], -1);
    } else {
      drift(substep_[stage], -1);
    }
  }
  compute_forces();
}

template <int Dim, class Number>
void Simulation<Dim, Number>::step() {
  // The impulses at hand are those for kick_scale_[0] at the current q.
  const bool continuity = state_.continuity;
  // Dissipation D follows the step forward: the atmosphere's damping, then
  // the pair viscosity or the particle-scale damping (the scene reader
  // refuses those two together). Reversed, D^-1 precedes the step, in the
  // opposite order; a failing part has taken itself back, and the parts
  // before it are taken back here.
  if (direction_ < 0) {
    apply_particle_scale_damping(true, false, failure_);
    try {
      apply_viscosity(true, false, failure_);
      atmosphere_.before_step(state_, direction_, failure_, steps_);
    } catch (const RunFailure&) {
      FailureSlot unused;
      apply_particle_scale_damping(true, true, unused);
      throw;
    }
  }
  int operations_done = 0;
  try {
    kick();
    ++operations_done;
    const int stages = static_cast<int>(substep_.size());
    for (int i = 0; i < stages; ++i) {
      // The continuity density goes by the trapezoidal rule around the
      // drift, with the velocities of this stage: half at the start
      // positions, half at the end ones. Reversed, the halves swap places
      // and cancel exactly (the rate is odd in the velocities).
      if (continuity) {
        apply_continuity(0.5 * substep_[i], 1);
        ++operations_done;
      }
      drift(substep_[i]);
      ++operations_done;
      if (continuity) {
        state_.sort_by_cell();
        apply_continuity(0.5 * substep_[i], 1);
        ++operations_done;
      }
      compute_forces(kick_scale_[i + 1], continuity);
      kick();
      ++operations_done;
    }
    // kick_scale_[stages] == kick_scale_[0]: the impulses stay valid for the
    // next step's first kick (dissipation changes momenta only). A failing
    // damping has taken itself back.
    atmosphere_.after_step(state_, direction_, failure_, steps_);
    if (direction_ > 0) {
      apply_viscosity(false, false, failure_);
      try {
        apply_particle_scale_damping(false, false, failure_);
      } catch (const RunFailure&) {
        FailureSlot unused;
        apply_viscosity(false, true, unused);
        atmosphere_.undo_after_step(state_, unused, steps_);
        throw;
      }
    }
  } catch (const RunFailure&) {
    // Back to the state at the start of the step (the last good data).
    undo(operations_done);
    FailureSlot unused;
    if (direction_ < 0) {
      atmosphere_.undo_before_step(state_, direction_, unused, steps_);
      apply_viscosity(true, true, unused);
      apply_particle_scale_damping(true, true, unused);
    }
    throw;
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::advance(long long steps, const ProgressCallback& progress) {
  if (whole_held_ > 0) throw std::logic_error("advance while the whole state is held on rank 0");
  if (split_capable_ && !split() && steps > 0) split_state();
  ensure_forces();
  const long long report_every = std::max(1LL, steps / 100);
  for (long long done = 0; done < steps; ++done) {
    step();
    ++steps_;
    signed_steps_ += direction_;
    if (energy_watch_.due(steps_)) check_energy();
    if (progress && ((done + 1) % report_every == 0 || done + 1 == steps)) progress(done + 1);
    // A stop request reaches the ranks at different moments: they stop
    // after the step in which any of them saw it.
    if (ranks::any(stop_ != 0)) {
      stop_ = 1;
      return;
    }
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::negate_momenta() {
  auto& particles = state_.particles;
  // Checked for every particle first: a failing flip changes nothing.
  for (int axis = 0; axis < Dim; ++axis) {
    for (std::size_t a = 0; a < state_.size(); ++a) {
      Number negated{};
      if (!Traits::negate(particles.momentum[axis][a], negated)) failure_.record(particles.id[a], "lattice overflow negating the momentum");
    }
  }
  failure_.raise_if_failed(steps_);
  for (int axis = 0; axis < Dim; ++axis) {
    for (std::size_t a = 0; a < state_.size(); ++a) Traits::negate(particles.momentum[axis][a], particles.momentum[axis][a]);
  }
  // K(q) does not depend on p: the cached impulses stay valid.
}

template <int Dim, class Number>
void Simulation<Dim, Number>::flip_momenta() {
  require_slabs("flip_momenta");
  // Checked here too, so the steps since the last good check are all in
  // one direction and a rewind can undo them.
  check_energy();
  negate_momenta();
  direction_ = -direction_;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::check_energy() {
  if (!energy_watch_.enabled()) return;
  const double relative = energy_watch_.change(energy().total());
  if (!energy_watch_.exceeded(relative)) {
    energy_watch_.last_good = steps_;
    return;
  }
  const long long step = steps_;
  const std::int64_t particle = most_energetic_particle(state_, split());
  rewind(steps_ - energy_watch_.last_good);
  throw RunFailure(energy_watch_.cause(relative), step, particle);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::rewind(long long steps) {
  // Exact on the lattice: the states visited backward are those visited
  // forward, so no check in step() can fail. The direction turns with the
  // momenta, so conveyed walls retrace their steps too. Plain double (and a
  // sponge) reverse only approximately; if a step fails there, the rewind
  // stops where it is.
  negate_momenta();
  direction_ = -direction_;
  long long done = 0;
  try {
    for (; done < steps; ++done) {
      step();
      signed_steps_ += direction_;
    }
  } catch (const RunFailure&) {
  }
  negate_momenta();
  direction_ = -direction_;
  steps_ -= done;
}

} // namespace revsph

// The constructor (setup of one run), relaxation, export and import.
#include "revsph/simulation_setup.hpp"
