// Simulation's setup and its state exchange: the constructor (the lattice
// state from the scene, the equation-of-state constants, the atmosphere and
// the dissipation terms, relaxation, the flow start), the relaxation before
// t = 0, and export/import of the id-ordered state record. Included by
// simulation.hpp, whose class it completes.
#pragma once

#include "revsph/names.hpp"
#include "revsph/simulation.hpp"
#include "revsph/slab_setup.hpp"
#include "revsph/math.hpp"

namespace revsph {

template <int Dim, class Number>
Simulation<Dim, Number>::Simulation(const Scene& scene, const LatticeChoice& lattice, EngineStart start)
    : scene_(scene), dt_(scene.time_step()), forces_(scene, scene.time_step()) {
  if constexpr (!std::is_same_v<Number, std::int64_t> && !std::is_same_v<Number, int128>) {
    if (ranks::distributed()) {
      throw SingleRankOnly(scene.source_path + ": lattice.width = " + Traits::name + " runs on one rank only: with " +
                       std::to_string(ranks::count()) + " ranks the widths are int64 and int128 (or auto), whose "
                       "integer sums over the ranks are exact");
    }
  }
  info_.lattice = lattice;
  info_.dt = dt_;
  atmosphere_.dt = dt_;
  info_.support_radius = scene.support_radius();
  if constexpr (!Traits::is_lattice) {
    info_.irreversible_terms.push_back(std::string("plain ") + Traits::name + " state (no lattice): rounding is not reversible");
  }
  substep_ = substeps(scene.integrator);
  kick_scale_ = kick_scales(scene.integrator);
  if (scene.sounding.enabled) info_.terms.push_back(describe_sounding(scene.sounding, scene.size[Dim - 1]));
  if (forces_.background.active()) {
    std::ostringstream text;
    text << "well-balanced: " << forces_.background.fraction << " of the " << (scene.sounding.enabled ? "sounding's" : "isothermal")
         << " background pressure subtracted in the pair force";
    info_.terms.push_back(text.str());
  }

  // Particles onto the lattice. The real-coordinate set is freed before the
  // step buffers are allocated, to keep the peak memory down. A run split
  // between the ranks is split from here on: each rank generates the scene
  // and keeps the particles of its own layers (slab_setup.hpp), and the
  // steps below that need the other ranks' particles combine them.
  build_lattice_geometry(scene, lattice, state_);
  choose_rank_layout(scene);
  const bool over_ranks = split_capable_;
  SiteFilter keep;
  std::vector<std::int64_t> bounds;
  if (over_ranks) {
    bounds = divide_layers_at_start(scene, state_, ranks::count());
    keep = slab_filter(scene, state_, bounds[static_cast<std::size_t>(ranks::rank())],
                       bounds[static_cast<std::size_t>(ranks::rank()) + 1]);
  }
  // A refusal some ranks meet stops every rank with the lowest one's text.
  auto agreed = [&](auto&& body) {
    if (over_ranks) on_every_rank_or_none(body);
    else body();
  };
  auto initial = std::make_unique<InitialParticles>(generate_particles(scene, keep));
  const std::size_t total = initial->generated;
  agreed([&] { place_particles(scene, lattice, *initial, state_); });
  if (over_ranks) {
    agree_on_wall_band(state_);
    forces_.slabs.start_split(state_, std::move(bounds));
  }
  drift_scale_ = dt_ * state_.momentum_quantum / state_.position_quantum;
  forces_.impulse_scale = kick_scale_.front() * dt_ / state_.momentum_quantum;
  info_.cells = state_.grid.cells();
  count_particles(over_ranks);
  if (scene.terrain.enabled) {
    atmosphere_.walls = ConveyedWalls<Dim, Number>(scene, *initial, total, over_ranks);
    // The same formula as during the run, so a roundtrip ends on the same bits.
    atmosphere_.walls.place(state_, 0.0, FlowRamp{}, 0, dt_);
  }
  set_up_dissipation(scene);
  if (atmosphere_.reversible_damping.enabled()) state_.hold_dissipation_buffers();
  const std::vector<std::uint32_t> generated_ids = std::move(initial->id);
  const GeneratedValues hydrostatic_by_id{&generated_ids, std::move(initial->hydrostatic_pressure)};
  const GeneratedValues entropy_by_id{&generated_ids, std::move(initial->entropy)};
  initial.reset();
  state_.allocate_buffers();

  // Per-particle constants from the initial SPH density on the lattice.
  // A restart takes the masses, constants and the conveyor's calibration
  // from its record, so it skips the density matching that sets them (and
  // calibrates only for a record without the table: import_calibration).
  const bool fresh = start == EngineStart::fresh;
  auto density_again = [&](LatticeState<Dim, Number>& state) { forces_.density_at_positions(state, failure_, 0); };
  density_again(state_);
  if (scene.density_matching_sweeps > 0 && fresh) {
    info_.setup_steps.push_back(match_profile_density(state_, density_again, scene, scene.density_matching_sweeps));
  }
  assign_eos_constants(scene, forces_, state_, hydrostatic_by_id, entropy_by_id);
  if (scene.terrain.enabled && fresh) atmosphere_.walls.calibrate(state_, scene.spacing, over_ranks);
  if (scene.density_method == DensityMethod::continuity) {
    // From here on the summation density at t = 0 is the state's start value.
    state_.continuity = true;
    info_.terms.push_back("continuity-equation density (classical WCSPH, thesis eq. 1.51a): rho is a state variable, "
                          "advanced by half a drift's worth before and after each drift in integer counts, so the step "
                          "stays reversible; it is not a function of the positions, so no Hamiltonian is conserved exactly");
  }
  compute_forces();
  if (scene.relaxation_steps > 0 && fresh) relax(scene.relaxation_steps, scene.relaxation_damping);
  if (scene.wave_mode.enabled) agreed([&] { info_.setup_steps.push_back(excite_wave_mode(state_, scene)); });
  if (scene.terrain.enabled) info_.terms.push_back(describe_terrain(scene.terrain, name_of(scene.terrain.shape)));
  if (scene.has_flow()) {
    agreed([&] { info_.terms.push_back(start_flow(state_, scene)); });
    atmosphere_.flow = scene.background_flow();
    atmosphere_.ramp = FlowRamp{scene.flow_ramp_time};
    atmosphere_.walls_moving = scene.terrain.enabled;
  }
  atmosphere_.positions_step = 0;
  // The floor: 1e-6 M c^2, about the internal energy of a 0.1% compression
  // of all the fluid; it matters only for scenes that start almost without energy.
  energy_floor_ = 1e-6 * fluid_mass_of(state_, split()) * scene.signal_speed() * scene.signal_speed();
  energy_watch_.tolerance = scene.energy_tolerance;
  energy_watch_.every = scene.energy_check_every;
  energy_watch_.dissipative = scene.viscosity > 0 || scene.particle_scale_damping > 0;
  energy_watch_.start(energy(), energy_floor_, steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::choose_rank_layout(const Scene& scene) {
  if (!ranks::distributed()) return;
  // The terms that read their neighbours' momenta in a fixed order, and the
  // continuity density, run on the whole state on every rank.
  std::string whole_because;
  if (!Slabs<Dim, Number>::supported) whole_because = "this lattice width runs on one rank only";
  else if (scene.viscosity > 0) whole_because = "the pair viscosity goes through its pairs in one order";
  else if (scene.particle_scale_damping > 0) whole_because = "the particle-scale damping sweeps its cells in one order";
  else if (scene.density_method == DensityMethod::continuity) whole_because = "the continuity density reads the neighbours' momenta";
  else if (!Slabs<Dim, Number>::fits(state_, ranks::count())) {
    whole_because = "fewer cell layers along the last axis (" + std::to_string(state_.grid.count[Dim - 1]) + ") than ranks";
  }
  split_capable_ = whole_because.empty();
  info_.rank_layout = split_capable_ ? "slabs" : "replicated: " + whole_because;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::count_particles(bool over_ranks) {
  std::int64_t counts[2] = {0, 0}; // fluid, wall
  for (Kind kind : state_.particles.kind) counts[kind == Kind::fluid ? 0 : 1]++;
  if (over_ranks) ranks::sum(counts, 2);
  info_.fluid_particles = counts[0];
  info_.wall_particles = counts[1];
  // The mass of particle 0 (the first generated), wherever it is.
  const bool first_here = state_.size() > 0 && state_.particles.id[0] == 0;
  double mass = first_here ? state_.particles.mass[0] : -1.0;
  if (over_ranks) mass = ranks::largest(mass);
  info_.particle_mass = mass >= 0 ? mass : 0.0;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::split_state() {
  if constexpr (Slabs<Dim, Number>::supported) {
    forces_.slabs.split_state(state_, forces_.impulse_arrays(), atmosphere_.reversible_damping.damped_steps());
  }
}

template <int Dim, class Number>
bool Simulation<Dim, Number>::gather_split(bool every_rank) {
  ensure_forces(); // collective on a split state: before the gather, so the impulses travel with it
  if constexpr (Slabs<Dim, Number>::supported) {
    if (split()) {
      const std::size_t total = static_cast<std::size_t>(info_.fluid_particles + info_.wall_particles);
      forces_.impulse_arrays() = forces_.slabs.gather_state(state_, forces_.impulse_arrays(),
                                                            atmosphere_.reversible_damping.damped_steps(), total, every_rank);
      max_speed_seen_ = ranks::largest(max_speed_seen_);
      return true;
    }
  }
  return false;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::hold_whole_on_root() {
  if (whole_held_++ > 0) return;
  gathered_to_root_ = gather_split(false);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::release_whole() {
  if (whole_held_ == 0 || --whole_held_ > 0) return;
  if constexpr (Slabs<Dim, Number>::supported) {
    if (gathered_to_root_ && ranks::root()) {
      forces_.slabs.split_again(state_, forces_.impulse_arrays(), atmosphere_.reversible_damping.damped_steps());
    }
  }
  gathered_to_root_ = false;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::broadcast_report(CompareReport& report) {
  std::int64_t counts[3] = {report.particles_differing, report.buffers_differing, report.state_differing};
  ranks::broadcast_from_root(counts, sizeof counts);
  ranks::broadcast_from_root(&report.max_position_difference, sizeof report.max_position_difference);
  std::uint8_t exact = report.exact ? 1 : 0;
  ranks::broadcast_from_root(&exact, 1);
  std::uint64_t length = report.max_lattice_difference.size();
  ranks::broadcast_from_root(&length, sizeof length);
  report.max_lattice_difference.resize(length);
  ranks::broadcast_from_root(report.max_lattice_difference.data(), length);
  report.particles_differing = counts[0];
  report.buffers_differing = counts[1];
  report.state_differing = counts[2];
  report.exact = exact != 0;
}

template <int Dim, class Number>
DissipationReport Simulation<Dim, Number>::dissipation_over_ranks(const DissipationReport& local) const {
  DissipationReport report = local;
  std::int64_t sums[2] = {static_cast<std::int64_t>(local.buffer_bits_total), local.damped_particle_steps};
  ranks::sum(sums, 2);
  report.buffer_bits_total = static_cast<std::uint64_t>(sums[0]);
  report.damped_particle_steps = sums[1];
  report.buffer_bits_max_particle = static_cast<std::uint64_t>(ranks::largest(static_cast<double>(local.buffer_bits_max_particle)));
  return report;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::set_up_dissipation(const Scene& scene) {
  atmosphere_.sponge = scene.sponge;
  atmosphere_.lateral_zones = scene.lateral_zones;
  // The floating references have no lattice to keep bits of: their damping is the irreversible one.
  const bool reversible_damping = (scene.sponge.enabled ? scene.sponge.reversible : scene.lateral_zones.reversible);
  if ((scene.sponge.enabled || scene.lateral_zones.enabled) && reversible_damping && Traits::is_lattice) {
    atmosphere_.reversible_damping = ReversibleDamping<Dim, Number>(scene.sponge, scene.lateral_zones, state_, dt_);
  }
  if (scene.viscosity > 0) {
    if (!Traits::is_lattice || Dim != 2) throw InputError("sph.viscosity: needs a 2D scene on a lattice width");
    viscosity_ = PairViscosity<Dim, Number>(scene.viscosity, scene.kernel, scene.support_radius(), scene.signal_speed(),
                                            math::whole_power(scene.spacing, Dim), dt_);
    atmosphere_.reversible_damping.hold_buffers();
    info_.terms.push_back(viscosity_.describe());
  }
  if (scene.particle_scale_damping > 0) {
    if (!Traits::is_lattice || Dim != 2) throw InputError("sph.particle_scale_damping: needs a 2D scene on a lattice width");
    particle_scale_damping_ = ParticleScaleDamping<Dim, Number>(
        scene.particle_scale_damping, scene.particle_scale_order, scene.particle_scale_radius * scene.spacing,
        scene.particle_scale_interval, dt_);
    atmosphere_.reversible_damping.hold_buffers();
    info_.terms.push_back(particle_scale_damping_.describe());
  }
  if (atmosphere_.reversible_damping.enabled()) {
    for (const std::string& line : atmosphere_.reversible_damping.describe(scene.sponge, scene.lateral_zones)) info_.terms.push_back(line);
  } else {
    if (scene.sponge.enabled) info_.irreversible_terms.push_back(describe_sponge(scene.sponge) + ": irreversible");
    if (scene.lateral_zones.enabled) info_.irreversible_terms.push_back(describe_lateral_zones(scene.lateral_zones) + ": irreversible");
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::relax(long long steps, double damping) {
  // The relaxed state at t = 0 does not depend on the particle-scale
  // damping, so a run with it starts where the run without it does.
  relaxing_ = true;
  if (split_capable_ && !split()) split_state();
  for (long long n = 0; n < steps; ++n) {
    step();
    damp_momenta(state_, damping);
  }
  ensure_forces();
  relaxing_ = false;
  std::ostringstream text;
  text << "relaxation: " << steps << " damped steps (damping " << damping << " per step), max speed left "
       << max_speed() << " m/s";
  info_.setup_steps.push_back(text.str());
  // t = 0 is the relaxed state, with empty dissipation buffers.
  atmosphere_.reversible_damping.clear(state_);
  steps_ = 0;
  signed_steps_ = 0;
  max_speed_seen_ = 0;
}

template <int Dim, class Number>
StateRecord Simulation<Dim, Number>::export_header() {
  StateRecord record;
  record.dimension = Dim;
  record.width = info_.lattice.width;
  record.quanta = info_.lattice.quanta;
  record.steps = steps_;
  record.signed_steps = signed_steps_;
  record.direction = direction_;
  record.energy_reference = energy_watch_.reference;
  record.energy_scale = energy_watch_.scale;
  record.density_is_state = state_.continuity;
  record.conveyor = atmosphere_.walls.calibration();
  record.damped_particle_steps = atmosphere_.reversible_damping.damped_particle_steps();
  return record;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::export_rows(std::size_t first, std::size_t end, StateRecord& piece) {
  if (whole_held_ == 0) gather_split(true);
  const auto all = state_.slots_by_id();
  end = std::min(end, all.size());
  first = std::min(first, end);
  const auto slot = all.subspan(first, end - first);
  export_particles(state_, forces_, scene_, slot, piece);
  atmosphere_.reversible_damping.export_buffers(state_, slot, piece);
}

template <int Dim, class Number>
StateRecord Simulation<Dim, Number>::export_state() {
  if (whole_held_ == 0) gather_split(true);
  StateRecord record = export_header();
  export_rows(0, state_.size(), record);
  return record;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::import_state(StateRecord&& record) {
  const std::size_t total = static_cast<std::size_t>(info_.fluid_particles + info_.wall_particles);
  std::vector<std::uint32_t> rows;
  bool split_import = false;
  if constexpr (Slabs<Dim, Number>::supported) {
    if (split() && whole_held_ == 0) {
      // Each rank takes the record's particles of its own layers, as
      // split_state leaves a whole state: the state is never whole here.
      forces_.slabs.drop_ghosts(state_, forces_.impulse_arrays());
      rows = import_particles(state_, info_.lattice, record, total,
                              [&](const Number& height) { return forces_.slabs.owns(state_, height); });
      split_import = true;
    }
  }
  if (!split_import) {
    gather_split(true);
    rows = import_particles(state_, info_.lattice, record, total, [](const Number&) { return true; });
  }
  import_calibration(record);
  atmosphere_.reversible_damping.import_buffers(record, state_, rows, !split_import || ranks::root());
  steps_ = record.steps;
  signed_steps_ = record.signed_steps;
  direction_ = record.direction;
  atmosphere_.positions_step = signed_steps_;
  compute_forces();
  if (std::isfinite(record.energy_reference) && record.energy_scale > 0) {
    energy_watch_.resume(record.energy_reference, record.energy_scale, steps_);
  } else {
    energy_watch_.start(energy(), energy_floor_, steps_);
  }
}

template <int Dim, class Number>
LatticeArrays Simulation<Dim, Number>::lattice_arrays() {
  using Traits = NumberTraits<Number>;
  gather_split(true);
  LatticeArrays arrays;
  auto& particles = state_.particles;
  arrays.width = info_.lattice.width;
  arrays.dimension = Dim;
  arrays.count = particles.size();
  arrays.element_bytes = (std::is_same_v<Number, std::int32_t> || std::is_same_v<Number, std::int64_t> ||
                          std::is_same_v<Number, double>) ? sizeof(Number) : 0;
  for (int axis = 0; axis < Dim; ++axis) {
    arrays.position[axis] = particles.position[axis].data();
    arrays.momentum[axis] = particles.momentum[axis].data();
    arrays.extent[axis] = Traits::to_double(state_.geometry.extent[axis]);
    arrays.periodic[axis] = state_.geometry.periodic[axis];
  }
  arrays.id = particles.id.data();
  arrays.kind = reinterpret_cast<const std::uint8_t*>(particles.kind.data());
  return arrays;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::perturb_position(std::size_t id, int axis, long long units) {
  using Traits = NumberTraits<Number>;
  if (axis < 0 || axis >= Dim) throw InputError("perturb: axis " + std::to_string(axis) + " of a " + std::to_string(Dim) + "D scene");
  gather_split(true);
  const auto slot_of = state_.slots_by_id();
  if (id >= slot_of.size()) throw InputError("perturb: no particle " + std::to_string(id) + " (" + std::to_string(slot_of.size()) + " particles)");
  Number& q = state_.particles.position[axis][slot_of[id]];
  const Number extent = state_.geometry.extent[axis];
  if constexpr (Traits::is_lattice) {
    int128 moved = Traits::widen(q) + static_cast<int128>(units);
    const int128 size = Traits::widen(extent);
    if (state_.geometry.periodic[axis]) {
      moved %= size;
      if (moved < 0) moved += size;
    } else if (moved < 0 || moved >= size) {
      throw InputError("perturb: particle " + std::to_string(id) + " would leave the box along axis " + std::to_string(axis));
    }
    q = static_cast<Number>(moved);
  } else {
    (void)q;
    (void)extent;
    throw InputError("perturb: lattice units exist on the integer lattices only, not on the float reference");
  }
  state_.impulses_valid = false;
}

} // namespace revsph
