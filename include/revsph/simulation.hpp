// The stepper: kick-drift-kick leapfrog as integer shears on the lattice.
//   kick  p += K(q)   K: rounded pair impulses, a function of positions only
//   drift q += D(p)   D(p) = round(p dp dt / (m dq)), odd in p
// so that flip, step, flip undoes a step bit for bit.
#pragma once

#include "revsph/cells.hpp"
#include "revsph/conveyor.hpp"
#include "revsph/energy_watch.hpp"
#include "revsph/engine.hpp"
#include "revsph/failure.hpp"
#include "revsph/integrator.hpp"
#include "revsph/kernels.hpp"
#include "revsph/neighbour_loop.hpp"
#include "revsph/particles.hpp"
#include "revsph/setup.hpp"
#include "revsph/state_hash.hpp"
#include "revsph/terms/background_pressure.hpp"
#include "revsph/terms/continuity.hpp"
#include "revsph/terms/density.hpp"
#include "revsph/terms/pressure.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <csignal>
#include <omp.h>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <sstream>
#include <type_traits>

namespace revsph {

template <int Dim, class Number>
class Simulation final : public Engine {
  using Traits = NumberTraits<Number>;

public:
  Simulation(const Scene& scene, const LatticeChoice& lattice);

  void advance(long long steps, const ProgressCallback& progress) override;
  void flip_momenta() override;
  std::uint64_t state_hash() const override;
  std::vector<std::string> total_momentum() const override;
  EnergyReport energy() override;
  double max_speed() const override;
  double max_speed_seen() const override { return max_speed_seen_; }
  double wave_mode_amplitude() const override;
  double energy_change_max() const override { return energy_watch_.largest; }
  void check_energy() override;
  std::pair<Vector3, Vector3> fluid_bounds() const override;
  void save_reference() override;
  CompareReport compare_to_reference() const override;
  const EngineInfo& info() const override { return info_; }
  long long steps_done() const override { return steps_; }
  double time() const override { return static_cast<double>(signed_steps_) * dt_; }
  int direction() const override { return direction_; }
  StateRecord export_state() override;
  void import_state(const StateRecord& record) override;
  void request_stop() override { stop_ = 1; }
  bool stop_requested() const override { return stop_ != 0; }

private:
  void step();
  void sort_by_cell();
  void compute_density();
  void compute_pressure();
  void compute_impulses();
  // Sort, density, pressure, and impulses at the current q for a kick of
  // `kick` dt (the first kick of a step unless told otherwise); `sorted`
  // skips the sort when the particles were sorted at these positions.
  void compute_forces(double kick, bool sorted = false);
  void compute_forces() { compute_forces(kick_scale_.front()); }
  // Walls push but never pull: a wall particle's liquid pressure is floored
  // at zero (and its internal energy with it), so fluid does not stick to
  // walls. Still a function of positions only.
  double pressure_of(std::size_t a, double rho) const {
    const double pressure = eos_.pressure(rho, particles_.constant[a]);
    const bool floored = particles_.kind[a] == Kind::wall && eos_.type == EosType::liquid && pressure < 0;
    return floored ? 0.0 : pressure;
  }
  // Particle (slot) a's summation density, kg/m^3, from its integer count.
  double density_of(std::size_t a) const { return static_cast<double>(density_count_[a]) * density_quantum_; }
  // The pressure the pair force uses: minus the well-balancing background.
  double pair_pressure_of(std::size_t a, double rho) const {
    const double pressure = pressure_of(a, rho);
    return background_.active() ? pressure - background_.subtracted(real_coordinate(a, Dim - 1)) : pressure;
  }
  template <class Body>
  void with_kernel(Body&& body) const;
  // p += sign K; q += sign D(p) over fraction * dt. Forward (sign +1) is
  // checked for the whole set first and then applied, so a failing
  // sub-step changes nothing; sign -1 undoes one exactly.
  void kick(int sign = 1);
  void drift(double fraction, int sign = 1);
  bool displacement(std::size_t a, int axis, double scale, Number& out) const;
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
  std::int64_t most_energetic_particle() const; // fluid, largest kinetic energy
  // Slot of every id, in the pressure-factor storage (dead outside
  // compute_forces): valid until the next compute_forces.
  std::span<const std::uint32_t> slots_by_id() const;

  Scene scene_;
  EngineInfo info_;
  Eos eos_;
  double dt_ = 0;
  double position_quantum_ = 1; // m per state unit
  double momentum_quantum_ = 1; // kg m/s per state unit
  double impulse_scale_ = 0;    // scale of the impulses computed last: (kick fraction of dt) dt / dp
  std::vector<double> substep_;     // gamma_i, substep lengths in units of dt
  std::vector<double> kick_scale_;  // kick lengths in units of dt (integrator.hpp)
  double drift_scale_ = 0;      // dt dp / dq, divided by the particle mass
  double density_quantum_ = 0;  // kg/m^3 per density count
  std::array<double, Dim> gravity_{};
  std::array<double, Dim> box_lower_{};
  BackgroundPressure background_;
  // Wall particles under terrain, by id: their x at t = 0 and depth below
  // h(x) (m); conveyed at U along the terrain once the flow has started.
  std::vector<double> conveyed_x_, conveyed_depth_;
  std::vector<bool> conveyed_;
  WallConveyor conveyor_; // their t = 0 mass and K by place (conveyor.hpp)
  bool walls_moving_ = false;
  double flow_velocity_ = 0.0; // U, m/s
  std::array<Number, Dim> wall_inner_lower_{}; // state units: centres of the innermost wall layers
  std::array<Number, Dim> wall_inner_upper_{};

  Geometry<Dim, Number> geometry_;
  CellGrid<Dim> grid_;
  ParticleSet<Dim, Number> particles_;
  std::vector<std::int64_t> density_count_; // summation: recomputed at every force evaluation; continuity: the state
  // Two per-particle buffers shared by phases that never overlap. The
  // pressure factors live only from compute_pressure to compute_impulses;
  // the rest of the time their storage holds the sort's cell index and
  // order, or the id -> slot table. The impulses live from compute_impulses
  // to the next sort, which reorders through their storage (and so leaves
  // the forces invalid: every sort is followed by a compute_forces).
  std::unique_ptr<std::byte[]> pressure_storage_; // 8 bytes a particle
  std::unique_ptr<std::byte[]> impulse_storage_;  // Dim numbers a particle
  double* pressure_factor_ = nullptr;             // P / rho^2, in pressure_storage_
  // sph.density = "continuity": density_count_ is then the state, set once
  // (the summation density at t = 0) and advanced by apply_continuity.
  bool continuity_ = false;
  std::array<Number*, Dim> impulse_{};            // in impulse_storage_
  bool forces_valid_ = false;
  FailureSlot failure_;

  long long steps_ = 0;
  long long signed_steps_ = 0;
  int direction_ = 1;
  volatile std::sig_atomic_t stop_ = 0;
  double max_speed_seen_ = 0; // m/s
  EnergyWatch energy_watch_;
  double energy_floor_ = 0; // J, smallest scale the energy change is measured against
  void relax(long long steps, double damping);
  void match_profile_density(long long sweeps);
  void excite_wave_mode();
  void start_flow();
  void place_conveyed_walls(long long signed_step);
  void apply_sponge();
  double real_coordinate(std::size_t a, int axis) const {
    return Traits::to_double(particles_.position[axis][a]) * position_quantum_ + box_lower_[axis];
  }

  std::array<std::vector<Number>, Dim> reference_position_;
  std::array<std::vector<Number>, Dim> reference_momentum_;
};

// ---------------------------------------------------------------------------

template <int Dim, class Number>
Simulation<Dim, Number>::Simulation(const Scene& scene, const LatticeChoice& lattice)
    : scene_(scene), eos_(scene.eos) {
  info_.lattice = lattice;
  dt_ = scene.time_step();
  info_.dt = dt_;
  info_.support_radius = scene.support_radius();
  if constexpr (Traits::is_lattice) {
    position_quantum_ = lattice.quanta.position();
    momentum_quantum_ = lattice.quanta.momentum();
  } else {
    info_.irreversible_terms.push_back(std::string("plain ") + Traits::name + " state (no lattice): rounding is not reversible");
  }
  substep_ = substeps(scene.integrator);
  kick_scale_ = kick_scales(scene.integrator);
  impulse_scale_ = kick_scale_.front() * dt_ / momentum_quantum_;
  drift_scale_ = dt_ * momentum_quantum_ / position_quantum_;
  // Density counts: 2^-40 of the reference density on the lattice (2^23 of
  // headroom in int64); 2^-52 for the floating states, so their density is
  // rounded no coarser than a double (2^11 of headroom, far beyond any
  // compression a weakly compressible or gas scene reaches).
  density_quantum_ = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(scene.density))) - (Traits::is_lattice ? 40 : 52));
  for (int axis = 0; axis < Dim; ++axis) gravity_[axis] = scene.gravity[axis];
  if (scene.background_pressure_fraction != 0.0) {
    background_.fraction = scene.background_pressure_fraction;
    background_.ground_pressure = scene.atmosphere_pressure(0.0);
    background_.inverse_scale_height = 1.0 / scene.scale_height();
    std::ostringstream text;
    text << "well-balanced: " << background_.fraction << " of the isothermal background pressure subtracted in the pair force";
    info_.terms.push_back(text.str());
  }

  const Vector3 lower = scene.box_lower();
  const Vector3 upper = scene.box_upper();
  std::array<double, Dim> extent_quanta{};
  std::array<bool, Dim> periodic{};
  for (int axis = 0; axis < Dim; ++axis) {
    box_lower_[axis] = lower[axis];
    // Lattice: a whole number of quanta. The float reference keeps metres.
    extent_quanta[axis] = (upper[axis] - lower[axis]) / position_quantum_;
    if constexpr (Traits::is_lattice) extent_quanta[axis] = std::round(extent_quanta[axis]);
    periodic[axis] = scene.periodic[axis];
    Traits::from_real(extent_quanta[axis], geometry_.extent[axis]);
    if constexpr (Traits::is_lattice) {
      geometry_.half_extent[axis] = geometry_.extent[axis] / 2;
    } else {
      geometry_.half_extent[axis] = geometry_.extent[axis] / 2.0;
    }
    geometry_.periodic[axis] = periodic[axis];
  }
  geometry_.position_quantum = position_quantum_;
  geometry_.support = scene.support_radius();
  geometry_.support_squared = geometry_.support * geometry_.support;
  grid_.build(extent_quanta, geometry_.support / position_quantum_, periodic, Traits::is_lattice ? 1.0 : 0.0);
  info_.cells = grid_.cells();

  // Particles onto the lattice. The real-coordinate set is freed before the
  // step buffers are allocated, to keep the peak memory down.
  auto initial = std::make_unique<InitialParticles>(generate_particles(scene));
  const std::size_t count = initial->size();
  if (count > std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(scene.source_path + ": " + std::to_string(count) + " particles; at most 2^32 - 1 are supported");
  }
  particles_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    particles_.kind[i] = initial->kind[i];
    particles_.id[i] = static_cast<std::uint32_t>(i);
    (initial->kind[i] == Kind::fluid ? info_.fluid_particles : info_.wall_particles)++;
    for (int axis = 0; axis < Dim; ++axis) {
      double q = (initial->position[axis][i] - box_lower_[axis]) / position_quantum_;
      double p = initial->velocity[axis].empty() ? 0.0 : initial->mass[i] * initial->velocity[axis][i] / momentum_quantum_;
      if (!Traits::from_real(q, particles_.position[axis][i]) || !Traits::from_real(p, particles_.momentum[axis][i])) {
        throw InputError(scene.source_path + ": lattice: particle " + std::to_string(i) +
                         " does not fit the " + width_name(lattice.width) + " lattice");
      }
    }
  }
  particles_.mass.assign(std::move(initial->mass));
  info_.particle_mass = count ? particles_.mass[0] : 0.0;
  if (scene.terrain.enabled) {
    conveyed_ = initial->conveyed;
    conveyed_x_.assign(count, 0.0);
    conveyed_depth_.assign(count, 0.0);
    for (std::size_t i = 0; i < count; ++i) {
      if (!conveyed_[i]) continue;
      conveyed_x_[i] = initial->position[0][i];
      conveyed_depth_[i] = initial->position[Dim - 1][i] - scene.terrain.elevation(initial->position[0][i]);
    }
  }
  // The same formula as during the run, so a roundtrip ends on the same bits.
  if (scene.terrain.enabled) place_conveyed_walls(0);
  // The wall band: on a walled axis, a fluid particle past the centres of
  // the innermost wall layer has gone into the wall (drift() stops it).
  // Without walls the bounds are the box edges; walls along a terrain
  // (which moves with the flow) are left to the box edges too.
  for (int axis = 0; axis < Dim; ++axis) {
    wall_inner_lower_[axis] = Number(0);
    wall_inner_upper_[axis] = geometry_.extent[axis];
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (initial->kind[i] != Kind::wall || (scene.terrain.enabled && initial->conveyed[i])) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      const Number& q = particles_.position[axis][i];
      if (initial->position[axis][i] < 0.0) wall_inner_lower_[axis] = std::max(wall_inner_lower_[axis], q);
      if (initial->position[axis][i] > scene.size[axis]) wall_inner_upper_[axis] = std::min(wall_inner_upper_[axis], q);
    }
  }
  std::vector<double> hydrostatic_by_id = std::move(initial->hydrostatic_pressure);
  std::vector<double> entropy_by_id = std::move(initial->entropy);
  initial.reset();

  density_count_.resize(count);
  // The sort's cell index and order (2 x 4 bytes) fit the pressure factor's
  // 8; its reorder buffer (the widest array: a Number or 8 bytes) the impulses.
  static_assert(Dim * sizeof(Number) >= 8);
  static_assert(std::is_trivially_destructible_v<Number>); // storage reused without destructors
  pressure_storage_ = std::make_unique_for_overwrite<std::byte[]>(count * sizeof(double));
  impulse_storage_ = std::make_unique_for_overwrite<std::byte[]>(count * Dim * sizeof(Number));

  // Per-particle constants from the initial SPH density on the lattice, so
  // the start state has the intended pressure everywhere, free surfaces and
  // walls included (the reference-density fix of Kincl & Pavelka 2023).
  sort_by_cell();
  compute_density();
  if (scene.density_matching_sweeps > 0) match_profile_density(scene.density_matching_sweeps);
  const bool per_particle_constant = eos_.type == EosType::liquid || (eos_.type == EosType::ideal_gas && !entropy_by_id.empty());
  if (eos_.type == EosType::ideal_gas && !per_particle_constant) {
    particles_.constant.assign_uniform(scene.pressure / math::power(scene.density, eos_.gamma));
  }
  if (eos_.type == EosType::isothermal) particles_.constant.assign_uniform(0.0);
  if (per_particle_constant) {
    std::vector<double> constant(count);
    for (std::size_t slot = 0; slot < count; ++slot) {
      const double rho = density_of(slot);
      if (eos_.type == EosType::liquid) {
        const double hydrostatic = hydrostatic_by_id.empty() ? 0.0 : hydrostatic_by_id[particles_.id[slot]];
        constant[slot] = rho - hydrostatic / (eos_.sound_speed * eos_.sound_speed);
      } else if (particles_.kind[slot] == Kind::wall) {
        // Walls of the atmosphere: the background pressure at their own SPH
        // density. The outer layers see a truncated kernel (rho up to 34%
        // low) and with the profile's K they pulled on the gas once the
        // well-balancing term took the background away (docs/atmosphere.md).
        const double z = real_coordinate(slot, scene.dimension - 1);
        constant[slot] = scene.atmosphere_pressure(z) / math::power(rho, eos_.gamma);
      } else {
        constant[slot] = entropy_by_id[particles_.id[slot]];
      }
    }
    particles_.constant.assign(std::move(constant));
  }
  if (scene.terrain.enabled) {
    std::vector<WallConveyor::Site> sites;
    for (std::size_t slot = 0; slot < count; ++slot) {
      const std::size_t id = particles_.id[slot];
      if (particles_.kind[slot] != Kind::wall || !conveyed_[id]) continue;
      sites.push_back({id, conveyed_x_[id], conveyed_depth_[id], particles_.mass[slot], particles_.constant[slot]});
    }
    conveyor_ = WallConveyor(sites, count, scene.spacing, scene.size[0]);
  }
  if (scene.density_method == DensityMethod::continuity) {
    // From here on the summation density at t = 0 is the state's start value.
    continuity_ = true;
    info_.terms.push_back("continuity-equation density (classical WCSPH, thesis eq. 1.51a): rho is a state variable, "
                          "advanced by half a drift's worth before and after each drift in integer counts, so the step "
                          "stays reversible; it is not a function of the positions, so no Hamiltonian is conserved exactly");
  }
  compute_forces();
  if (scene.relaxation_steps > 0) relax(scene.relaxation_steps, scene.relaxation_damping);
  if (scene.wave_mode.enabled) excite_wave_mode();
  if (scene.flow_velocity != 0.0) start_flow();
  if (scene.sponge.enabled) {
    std::ostringstream text;
    text << "Rayleigh sponge above z = " << scene.sponge.bottom << " m (rate " << scene.sponge.rate
         << " 1/s at the lid) damps u - U and w";
    info_.irreversible_terms.push_back(text.str());
  }

  // The floor: 1e-6 M c^2, about the internal energy of a 0.1% compression
  // of all the fluid; it matters only for scenes that start almost without energy.
  double fluid_mass = 0;
  for (std::size_t a = 0; a < count; ++a) fluid_mass += particles_.kind[a] == Kind::fluid ? particles_.mass[a] : 0.0;
  energy_floor_ = 1e-6 * fluid_mass * scene.signal_speed() * scene.signal_speed();
  energy_watch_.tolerance = scene.energy_tolerance;
  energy_watch_.every = scene.energy_check_every;
  energy_watch_.start(energy(), energy_floor_, steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::start_flow() {
  // Impulsive start at t = 0: every gas particle gains m U along x, and the
  // walls under the terrain begin to move with the flow.
  flow_velocity_ = scene_.flow_velocity;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    Number& p = particles_.momentum[0][a];
    if (!Traits::from_real(Traits::to_double(p) + particles_.mass[a] * flow_velocity_ / momentum_quantum_, p)) {
      throw InputError(scene_.source_path + ": flow.velocity: the flow's momentum does not fit the lattice");
    }
  }
  walls_moving_ = scene_.terrain.enabled;
  std::ostringstream text;
  text << "flow: U = " << flow_velocity_ << " m/s along x from t = 0 (impulsive)"
       << (walls_moving_ ? "; wall particles under the terrain conveyed with it, each with the mass and K the wall had at "
                           "its present place at t = 0"
                         : "");
  info_.terms.push_back(text.str());
}

template <int Dim, class Number>
void Simulation<Dim, Number>::place_conveyed_walls(long long signed_step) {
  // A function of the step index only, so a reversed run retraces it.
  const double shift = flow_velocity_ * static_cast<double>(signed_step) * dt_;
  const double period = scene_.size[0];
  const std::size_t count = particles_.size();
  const auto calibration_shift = conveyor_.empty() ? WallConveyor::Shift{} : conveyor_.shift_of(shift);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    const auto id = static_cast<std::size_t>(particles_.id[a]);
    if (particles_.kind[a] != Kind::wall || !conveyed_[id]) continue;
    double x = std::fmod(conveyed_x_[id] + shift, period);
    if (x < 0) x += period;
    const double z = scene_.terrain.elevation(x) + conveyed_depth_[id];
    Number qx{}, qz{};
    Traits::from_real((x - box_lower_[0]) / position_quantum_, qx);
    Traits::from_real((z - box_lower_[Dim - 1]) / position_quantum_, qz);
    if (qx >= geometry_.extent[0]) qx -= geometry_.extent[0];
    particles_.position[0][a] = qx;
    particles_.position[Dim - 1][a] = qz;
    if (conveyor_.empty()) continue;
    const auto values = conveyor_.at(id, calibration_shift);
    if (!particles_.mass.uniform()) particles_.mass.values[a] = values.mass;
    if (!particles_.constant.uniform()) particles_.constant.values[a] = values.constant;
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::apply_sponge() {
  // p -> m U + (p - m U)(1 - tau dt) on x, p -> p (1 - tau dt) on z.
  const std::size_t count = particles_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    const double keep = 1.0 - scene_.sponge.damping_rate(real_coordinate(a, Dim - 1)) * dt_;
    if (keep == 1.0) continue;
    const double background = particles_.mass[a] * flow_velocity_ / momentum_quantum_;
    Number& px = particles_.momentum[0][a];
    Traits::from_real(background + (Traits::to_double(px) - background) * keep, px);
    Number& pz = particles_.momentum[Dim - 1][a];
    Traits::from_real(Traits::to_double(pz) * keep, pz);
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::excite_wave_mode() {
  // Added to the relaxed momenta at t = 0; part of the initial condition.
  const WaveModeShape shape(scene_.wave_mode, scene_.size[Dim - 1], scene_.scale_height());
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    const double x = real_coordinate(a, 0), z = real_coordinate(a, Dim - 1);
    const double scale = particles_.mass[a] / momentum_quantum_;
    const double added[2] = {shape.horizontal_velocity(x, z) * scale, shape.vertical_velocity(x, z) * scale};
    const int axes[2] = {0, Dim - 1};
    for (int i = 0; i < 2; ++i) {
      Number& p = particles_.momentum[axes[i]][a];
      if (!Traits::from_real(Traits::to_double(p) + added[i], p)) {
        throw InputError(scene_.source_path + ": wave_mode.amplitude: the mode's momentum does not fit the lattice");
      }
    }
  }
  std::ostringstream text;
  text << "wave mode: wavelength " << scene_.wave_mode.horizontal_wavelength << " m, vertical mode "
       << scene_.wave_mode.vertical_mode << ", W = " << scene_.wave_mode.amplitude << " m/s; anelastic period "
       << 2.0 * math::pi / shape.anelastic_frequency(scene_.buoyancy_frequency()) << " s";
  info_.setup_steps.push_back(text.str());
}

template <int Dim, class Number>
double Simulation<Dim, Number>::wave_mode_amplitude() const {
  // Least-squares projection of w on the mode's shape, mass-weighted: W when
  // the velocity is exactly the mode at its initial phase.
  if (!scene_.wave_mode.enabled) return std::nan("");
  const WaveModeShape shape(scene_.wave_mode, scene_.size[Dim - 1], scene_.scale_height());
  double projection = 0, norm = 0;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    const double phi = shape.shape(real_coordinate(a, 0), real_coordinate(a, Dim - 1));
    projection += Traits::to_double(particles_.momentum[Dim - 1][a]) * momentum_quantum_ * phi;
    norm += particles_.mass[a] * phi * phi;
  }
  return norm > 0 ? projection / norm : 0.0;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::match_profile_density(long long sweeps) {
  // With rho_a = rho(z_a) and K_a from the profile, P_a is the background
  // B(z_a): the pair force carries (1 - beta) B, worth (1 - beta) g, and
  // the lift beta B/(H rho) is beta g, so the start is balanced (exactly at
  // beta = 1; else up to the lattice's zeroth-moment error of (1 - beta) B,
  // which the relaxation takes). Each sweep divides a gas mass by its
  // density error (a Richardson step for rho = W m) and the walls' by the
  // gas's mean error: walls left as they were made the gas beside them
  // take a +-1% pattern row by row, which the waves' shear turned into noise.
  const std::size_t count = particles_.size();
  std::vector<double> mass(count);
  for (std::size_t a = 0; a < count; ++a) mass[a] = particles_.mass[a];
  double first = 0, last = 0;
  for (long long sweep = 0;; ++sweep) {
    double worst = 0, sum = 0, gas = 0;
    for (std::size_t a = 0; a < count; ++a) {
      if (particles_.kind[a] != Kind::fluid) continue;
      const double rho = density_of(a);
      const double ratio = rho / scene_.atmosphere_density(real_coordinate(a, Dim - 1));
      worst = std::max(worst, std::fabs(ratio - 1.0));
      sum += ratio;
      gas += 1;
      mass[a] /= ratio;
    }
    const double mean_ratio = gas > 0 ? sum / gas : 1.0;
    for (std::size_t a = 0; a < count; ++a) {
      if (particles_.kind[a] != Kind::fluid) mass[a] /= mean_ratio;
    }
    if (sweep == 0) first = worst;
    last = worst;
    if (sweep == sweeps) break;
    particles_.mass.assign(mass);
    compute_density();
  }
  std::ostringstream text;
  text << "density matching: " << sweeps << " sweeps of the masses, max |rho/rho(z) - 1| from " << first << " to " << last;
  info_.setup_steps.push_back(text.str());
}

template <int Dim, class Number>
void Simulation<Dim, Number>::relax(long long steps, double damping) {
  // Damped steps: each removes `damping` of every momentum (rounded odd, in
  // integers). Irreversible, so it is a setup step: the counters start
  // again at 0 afterwards and info() lists it.
  const std::size_t count = particles_.size();
  for (long long n = 0; n < steps; ++n) {
    step();
    for (int axis = 0; axis < Dim; ++axis) {
#pragma omp parallel for schedule(static)
      for (std::size_t a = 0; a < count; ++a) {
        Number& p = particles_.momentum[axis][a];
        Traits::from_real(Traits::to_double(p) * (1.0 - damping), p);
      }
    }
  }
  std::ostringstream text;
  text << "relaxation: " << steps << " damped steps (damping " << damping << " per step), max speed left "
       << max_speed() << " m/s";
  info_.setup_steps.push_back(text.str());
  steps_ = 0;
  signed_steps_ = 0;
  max_speed_seen_ = 0;
}

template <int Dim, class Number>
template <class Body>
void Simulation<Dim, Number>::with_kernel(Body&& body) const {
  if (scene_.kernel == KernelType::wendland_c2) body(WendlandC2<Dim>(geometry_.support));
  else body(CubicSpline<Dim>(geometry_.support));
}

template <int Dim, class Number>
void Simulation<Dim, Number>::sort_by_cell() {
  const std::size_t count = particles_.size();
  forces_valid_ = false; // the impulses' storage is the reorder buffer
  std::int32_t* cell_of_slot = begin_lifetimes<std::int32_t>(pressure_storage_.get(), count);
  std::uint32_t* order = begin_lifetimes<std::uint32_t>(pressure_storage_.get() + count * sizeof(std::int32_t), count);
#pragma omp parallel for schedule(static)
  for (std::size_t slot = 0; slot < count; ++slot) {
    std::array<Number, Dim> q;
    for (int axis = 0; axis < Dim; ++axis) q[axis] = particles_.position[axis][slot];
    cell_of_slot[slot] = static_cast<std::int32_t>(grid_.cell_of(q));
  }
  // Stable counting sort by cell.
  std::fill(grid_.start.begin(), grid_.start.end(), 0u);
  for (std::size_t slot = 0; slot < count; ++slot) grid_.start[cell_of_slot[slot] + 1]++;
  for (std::size_t cell = 0; cell + 1 < grid_.start.size(); ++cell) grid_.start[cell + 1] += grid_.start[cell];
  // Each cell's start is its fill pointer; afterwards it points at the next
  // cell's start, so the starts move up by one cell.
  for (std::size_t slot = 0; slot < count; ++slot) order[grid_.start[cell_of_slot[slot]]++] = static_cast<std::uint32_t>(slot);
  for (std::size_t cell = grid_.start.size() - 2; cell > 0; --cell) grid_.start[cell] = grid_.start[cell - 1];
  grid_.start[0] = 0;
  particles_.permute(order, impulse_storage_.get());
  if (continuity_) ParticleSet<Dim, Number>::reorder(density_count_, order, impulse_storage_.get());
  grid_.plan_slabs(omp_get_max_threads());
}

template <int Dim, class Number>
void Simulation<Dim, Number>::compute_density() {
  if (continuity_) return; // advanced by apply_continuity, not recomputed
  const std::size_t count = particles_.size();
  const double inverse_quantum = 1.0 / density_quantum_;
  with_kernel([&](const auto& kernel) {
    DensitySummation<std::decay_t<decltype(kernel)>> term{kernel, particles_.mass.view(), inverse_quantum, density_count_.data()};
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < count; ++a) term.self(static_cast<std::uint32_t>(a));
    for_each_pair(particles_, grid_, geometry_, term);
  });
}

template <int Dim, class Number>
void Simulation<Dim, Number>::compute_pressure() {
  const std::size_t count = particles_.size();
  pressure_factor_ = begin_lifetimes<double>(pressure_storage_.get(), count);
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    const double rho = density_of(a);
    const double pressure = pair_pressure_of(a, rho);
    pressure_factor_[a] = pressure / (rho * rho);
    if (!std::isfinite(pressure_factor_[a]) || !(rho > 0)) failure_.record(particles_.id[a], "non-finite pressure (density not positive?)");
  }
  failure_.raise_if_failed(steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::compute_impulses() {
  const std::size_t count = particles_.size();
  Number* first = reinterpret_cast<Number*>(impulse_storage_.get());
  std::uninitialized_fill_n(first, Dim * count, Number(0));
  for (int axis = 0; axis < Dim; ++axis) impulse_[axis] = std::launder(first) + axis * count;
  with_kernel([&](const auto& kernel) {
    using Kernel = std::decay_t<decltype(kernel)>;
    PressureImpulse<Kernel, Number, Dim> term{kernel, particles_.mass.view(), pressure_factor_, particles_.kind.data(),
                                              particles_.id.data(), impulse_scale_, impulse_, failure_};
    for_each_pair(particles_, grid_, geometry_, term);
  });
  // Gravity: a constant impulse per particle, m g dt/2 rounded once (with
  // the well-balancing lift, a function of this particle's z and rho).
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      double acceleration = gravity_[axis];
      if (axis == Dim - 1 && background_.active()) {
        const double rho = density_of(a);
        acceleration += background_.lift(real_coordinate(a, axis), rho);
      }
      if (acceleration == 0.0) continue;
      Number impulse{};
      if (!Traits::from_real(particles_.mass[a] * acceleration * impulse_scale_, impulse) ||
          !Traits::add(impulse_[axis][a], impulse, impulse_[axis][a])) {
        failure_.record(particles_.id[a], "lattice overflow in the impulse");
      }
    }
  }
  failure_.raise_if_failed(steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::compute_forces(double kick, bool sorted) {
  impulse_scale_ = kick * dt_ / momentum_quantum_;
  if (!sorted) sort_by_cell();
  compute_density();
  compute_pressure();
  compute_impulses();
  forces_valid_ = true;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::kick(int sign) {
  const std::size_t count = particles_.size();
  if (sign > 0) {
    // Check every particle before changing any: a failing kick changes nothing.
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < count; ++a) {
      if (particles_.kind[a] != Kind::fluid) continue;
      for (int axis = 0; axis < Dim; ++axis) {
        Number result{};
        if (!Traits::add(particles_.momentum[axis][a], impulse_[axis][a], result)) {
          failure_.record(particles_.id[a], "lattice overflow in the momentum");
        }
      }
    }
    failure_.raise_if_failed(steps_);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      Number& p = particles_.momentum[axis][a];
      if (sign > 0) Traits::add(p, impulse_[axis][a], p);
      else Traits::sub(p, impulse_[axis][a], p); // restores a value that was there
    }
  }
}

template <int Dim, class Number>
bool Simulation<Dim, Number>::displacement(std::size_t a, int axis, double scale, Number& out) const {
  return Traits::from_real(Traits::to_double(particles_.momentum[axis][a]) * scale, out);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::drift(double fraction, int sign) {
  const std::size_t count = particles_.size();
  const double drift_scale = fraction * drift_scale_;
  if (sign > 0) {
    // Check every particle before moving any: a failing drift moves nothing.
    double largest_squared = 0; // fastest speed^2 seen at this drift, (m/s)^2
#pragma omp parallel for schedule(static) reduction(max : largest_squared)
    for (std::size_t a = 0; a < count; ++a) {
      if (particles_.kind[a] != Kind::fluid) continue;
      const double scale = drift_scale / particles_.mass[a];
      double speed_squared = 0;
      for (int axis = 0; axis < Dim; ++axis) {
        double v = Traits::to_double(particles_.momentum[axis][a]) * momentum_quantum_ / particles_.mass[a];
        if (axis == 0) v -= flow_velocity_; // relative to the background flow
        speed_squared += v * v;
      }
      largest_squared = std::max(largest_squared, speed_squared);
      for (int axis = 0; axis < Dim; ++axis) {
        Number d{}, q{};
        if (!displacement(a, axis, scale, d) || !Traits::add(particles_.position[axis][a], d, q)) {
          failure_.record(particles_.id[a], "lattice overflow in the position");
        } else if (!geometry_.periodic[axis] && (q < Number(0) || q >= geometry_.extent[axis])) {
          failure_.record(particles_.id[a], "particle left the domain");
        } else if (!geometry_.periodic[axis] && (q < wall_inner_lower_[axis] || q > wall_inner_upper_[axis])) {
          failure_.record(particles_.id[a], "particle entered the wall");
        }
      }
    }
    failure_.raise_if_failed(steps_);
    max_speed_seen_ = std::max(max_speed_seen_, std::sqrt(largest_squared));
  }
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < count; ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    const double scale = drift_scale / particles_.mass[a];
    for (int axis = 0; axis < Dim; ++axis) {
      Number d{};
      displacement(a, axis, scale, d);
      Number& q = particles_.position[axis][a];
      if (sign > 0) q += d;
      else q -= d;
      // Periodic axes wrap in integers: modular addition, undone exactly.
      if (geometry_.periodic[axis]) {
        if (q >= geometry_.extent[axis]) q -= geometry_.extent[axis];
        else if (q < Number(0)) q += geometry_.extent[axis];
      }
    }
  }
  // Leapfrog has one drift a step (the flow scenes refuse other
  // integrators): after it the walls stand at the step's end, after its
  // undo at its start.
  if (walls_moving_) place_conveyed_walls(sign > 0 ? signed_steps_ + direction_ : signed_steps_);
}

template <int Dim, class Number>
void Simulation<Dim, Number>::apply_continuity(double fraction, int sign) {
  if (sign < 0) sort_by_cell(); // undoing: the positions may have moved since the last sort
  std::array<const Number*, Dim> momentum;
  for (int axis = 0; axis < Dim; ++axis) momentum[axis] = particles_.momentum[axis].data();
  auto apply = [&](double scale) {
    with_kernel([&](const auto& kernel) {
      ContinuityDensity<std::decay_t<decltype(kernel)>, Number, Dim> term{
          kernel, particles_.mass.view(), momentum, particles_.id.data(), momentum_quantum_, scale, density_count_.data(), failure_};
      for_each_pair(particles_, grid_, geometry_, term);
    });
  };
  const double scale = sign * fraction * dt_ / density_quantum_;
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
  const int per_stage = continuity_ ? 4 : 2;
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
    } else if (continuity_ && position != 1) {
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
      if (continuity_) {
        apply_continuity(0.5 * substep_[i], 1);
        ++operations_done;
      }
      drift(substep_[i]);
      ++operations_done;
      if (continuity_) {
        sort_by_cell();
        apply_continuity(0.5 * substep_[i], 1);
        ++operations_done;
      }
      compute_forces(kick_scale_[i + 1], continuity_);
      kick();
      ++operations_done;
    }
  } catch (const RunFailure&) {
    // Back to the state at the start of the step (the last good data).
    undo(operations_done);
    throw;
  }
  // kick_scale_[stages] == kick_scale_[0]: the impulses stay valid for the
  // next step's first kick (the sponge changes momenta only).
  if (scene_.sponge.enabled) apply_sponge();
}

template <int Dim, class Number>
void Simulation<Dim, Number>::advance(long long steps, const ProgressCallback& progress) {
  if (!forces_valid_) compute_forces();
  const long long report_every = std::max(1LL, steps / 100);
  for (long long done = 0; done < steps; ++done) {
    step();
    ++steps_;
    signed_steps_ += direction_;
    if (energy_watch_.due(steps_)) check_energy();
    if (progress && ((done + 1) % report_every == 0 || done + 1 == steps)) progress(done + 1);
    if (stop_) return;
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::negate_momenta() {
  const std::size_t count = particles_.size();
  for (int axis = 0; axis < Dim; ++axis) {
    for (std::size_t a = 0; a < count; ++a) {
      if (!Traits::negate(particles_.momentum[axis][a], particles_.momentum[axis][a])) {
        throw RunFailure("lattice overflow negating the momentum", steps_, particles_.id[a]);
      }
    }
  }
  // K(q) does not depend on p: the cached impulses stay valid.
}

template <int Dim, class Number>
void Simulation<Dim, Number>::flip_momenta() {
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
  const std::int64_t particle = most_energetic_particle();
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

template <int Dim, class Number>
std::int64_t Simulation<Dim, Number>::most_energetic_particle() const {
  double largest = -1;
  std::int64_t found = 0;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    double p2 = 0;
    for (int axis = 0; axis < Dim; ++axis) {
      const double p = Traits::to_double(particles_.momentum[axis][a]) * momentum_quantum_;
      p2 += p * p;
    }
    const double kinetic = p2 / (2.0 * particles_.mass[a]);
    // Ties (and NaN) go to the smallest id, whatever the slot order.
    if (kinetic > largest || (kinetic == largest && particles_.id[a] < found)) {
      largest = kinetic;
      found = particles_.id[a];
    }
  }
  return found;
}

template <int Dim, class Number>
std::span<const std::uint32_t> Simulation<Dim, Number>::slots_by_id() const {
  const std::size_t count = particles_.size();
  std::uint32_t* slot = begin_lifetimes<std::uint32_t>(pressure_storage_.get(), count);
  for (std::size_t a = 0; a < count; ++a) slot[particles_.id[a]] = static_cast<std::uint32_t>(a);
  return {slot, count};
}

template <int Dim, class Number>
std::uint64_t Simulation<Dim, Number>::state_hash() const {
  StateHash hash;
  for (std::uint32_t a : slots_by_id()) {
    for (int axis = 0; axis < Dim; ++axis) {
      for (const Number* value : {&particles_.position[axis][a], &particles_.momentum[axis][a]}) {
        if constexpr (Traits::is_lattice) hash.mix(Traits::widen(*value));
        else hash.mix(*value);
      }
    }
  }
  return hash.value();
}

template <int Dim, class Number>
std::vector<std::string> Simulation<Dim, Number>::total_momentum() const {
  std::vector<std::string> result;
  for (int axis = 0; axis < Dim; ++axis) {
    if constexpr (Traits::is_lattice) {
      boost::multiprecision::cpp_int sum = 0;
      for (std::size_t a = 0; a < particles_.size(); ++a) {
        if (particles_.kind[a] != Kind::fluid) continue;
        int128 wide = Traits::widen(particles_.momentum[axis][a]);
        auto high = static_cast<std::int64_t>(wide >> 64);
        auto low = static_cast<std::uint64_t>(wide);
        boost::multiprecision::cpp_int value = high;
        value <<= 64;
        value += low;
        sum += value;
      }
      result.push_back(sum.str());
    } else {
      double sum = 0;
      for (std::size_t a = 0; a < particles_.size(); ++a) {
        if (particles_.kind[a] == Kind::fluid) sum += Traits::to_double(particles_.momentum[axis][a]);
      }
      std::ostringstream text;
      text.precision(17);
      text << sum;
      result.push_back(text.str());
    }
  }
  return result;
}

template <int Dim, class Number>
EnergyReport Simulation<Dim, Number>::energy() {
  if (!forces_valid_) compute_forces();
  EnergyReport report;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    const double mass = particles_.mass[a];
    const double rho = density_of(a);
    double internal = mass * eos_.internal_energy(rho, particles_.constant[a]);
    if (particles_.kind[a] == Kind::wall && eos_.type == EosType::liquid && rho < particles_.constant[a]) internal = 0;
    if (background_.active()) report.background += background_.energy(mass, real_coordinate(a, Dim - 1), rho);
    if (particles_.kind[a] == Kind::wall) {
      report.wall += internal;
      continue;
    }
    report.internal += internal;
    double p2 = 0;
    for (int axis = 0; axis < Dim; ++axis) {
      const double p = Traits::to_double(particles_.momentum[axis][a]) * momentum_quantum_;
      p2 += p * p;
      const double x = Traits::to_double(particles_.position[axis][a]) * position_quantum_;
      report.gravitational -= mass * gravity_[axis] * x;
    }
    report.kinetic += p2 / (2.0 * mass);
  }
  return report;
}

template <int Dim, class Number>
double Simulation<Dim, Number>::max_speed() const {
  double largest = 0;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    double p2 = 0;
    for (int axis = 0; axis < Dim; ++axis) {
      double p = Traits::to_double(particles_.momentum[axis][a]) * momentum_quantum_;
      if (axis == 0) p -= particles_.mass[a] * flow_velocity_; // relative to the background flow
      p2 += p * p;
    }
    largest = std::max(largest, std::sqrt(p2) / particles_.mass[a]);
  }
  return largest;
}

template <int Dim, class Number>
std::pair<Vector3, Vector3> Simulation<Dim, Number>::fluid_bounds() const {
  Vector3 lower{0, 0, 0}, upper{0, 0, 0};
  bool first = true;
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    if (particles_.kind[a] != Kind::fluid) continue;
    for (int axis = 0; axis < Dim; ++axis) {
      const double x = box_lower_[axis] + Traits::to_double(particles_.position[axis][a]) * position_quantum_;
      lower[axis] = first ? x : std::min(lower[axis], x);
      upper[axis] = first ? x : std::max(upper[axis], x);
    }
    first = false;
  }
  return {lower, upper};
}

template <int Dim, class Number>
StateRecord Simulation<Dim, Number>::export_state() {
  if (!forces_valid_) compute_forces();
  StateRecord record;
  record.dimension = Dim;
  record.width = info_.lattice.width;
  record.quanta = info_.lattice.quanta;
  record.steps = steps_;
  record.signed_steps = signed_steps_;
  record.direction = direction_;
  record.energy_reference = energy_watch_.reference;
  record.energy_scale = energy_watch_.scale;
  const auto slot = slots_by_id();
  const std::size_t count = slot.size();
  record.id.resize(count);
  record.kind.resize(count);
  record.mass.resize(count);
  record.constant.resize(count);
  record.density.resize(count);
  record.pressure.resize(count);
  for (int axis = 0; axis < Dim; ++axis) {
    record.x[axis].resize(count);
    record.v[axis].resize(count);
    if constexpr (Traits::is_lattice) {
      record.position[axis].resize(count);
      record.momentum[axis].resize(count);
    } else {
      record.position_real[axis].resize(count);
      record.momentum_real[axis].resize(count);
    }
  }
  const bool gas = eos_.type != EosType::liquid;
  if (gas) {
    record.temperature.resize(count);
    record.potential_temperature.resize(count);
  }
  // theta = T (p0/P)^(R/cp), cp = R gamma / (gamma - 1); isothermal: gamma -> 1 limit not defined, use 1.4.
  const double gamma = eos_.type == EosType::ideal_gas ? eos_.gamma : 1.4;
  const double kappa = (gamma - 1.0) / gamma;
  for (std::size_t id = 0; id < count; ++id) {
    const std::uint32_t a = slot[id];
    record.id[id] = particles_.id[a];
    record.kind[id] = static_cast<std::uint8_t>(particles_.kind[a]);
    record.mass[id] = particles_.mass[a];
    record.constant[id] = particles_.constant[a];
    const double rho = density_of(a);
    record.density[id] = rho;
    record.pressure[id] = pressure_of(a, rho);
    if (gas) {
      record.temperature[id] = record.pressure[id] / (rho * scene_.gas_constant);
      record.potential_temperature[id] =
          record.temperature[id] * math::power(scene_.reference_pressure / record.pressure[id], kappa);
    }
    for (int axis = 0; axis < Dim; ++axis) {
      const Number& q = particles_.position[axis][a];
      const Number& p = particles_.momentum[axis][a];
      record.x[axis][id] = box_lower_[axis] + Traits::to_double(q) * position_quantum_;
      record.v[axis][id] = Traits::to_double(p) * momentum_quantum_ / particles_.mass[a];
      if constexpr (Traits::is_lattice) {
        record.position[axis][id] = Traits::widen(q);
        record.momentum[axis][id] = Traits::widen(p);
      } else {
        record.position_real[axis][id] = Traits::to_double(q);
        record.momentum_real[axis][id] = Traits::to_double(p);
      }
    }
  }
  return record;
}

template <int Dim, class Number>
void Simulation<Dim, Number>::import_state(const StateRecord& record) {
  const std::string where = "restart";
  if (record.dimension != Dim) throw InputError(where + ": dimension " + std::to_string(record.dimension) + " does not match the scene's " + std::to_string(Dim));
  if (record.width != info_.lattice.width) throw InputError(where + ": lattice width " + width_name(record.width) + " does not match the scene's " + width_name(info_.lattice.width));
  if (record.quanta.position_exponent != info_.lattice.quanta.position_exponent ||
      record.quanta.momentum_exponent != info_.lattice.quanta.momentum_exponent) {
    throw InputError(where + ": lattice quanta differ from the scene's");
  }
  if constexpr (std::is_same_v<Number, DoubleDouble>) {
    throw InputError(where + ": double_double states are kept in snapshots to double precision only; run the reference from the scene's start");
  }
  const std::size_t count = particles_.size();
  if (record.size() != count) throw InputError(where + ": " + std::to_string(record.size()) + " particles, the scene has " + std::to_string(count));
  for (std::size_t id = 0; id < count; ++id) {
    if (record.id[id] != static_cast<std::int64_t>(id) || record.kind[id] > 1) throw InputError(where + ": particle ids or kinds are not those of the scene");
  }
  for (std::size_t a = 0; a < count; ++a) {
    particles_.id[a] = static_cast<std::uint32_t>(a);
    particles_.kind[a] = static_cast<Kind>(record.kind[a]);
    for (int axis = 0; axis < Dim; ++axis) {
      if constexpr (Traits::is_lattice) {
        const int128 q = record.position[axis][a];
        const int128 p = record.momentum[axis][a];
        if (q < 0 || q >= Traits::widen(geometry_.extent[axis])) throw InputError(where + ": particle " + std::to_string(a) + " lies outside the box");
        const double limit = std::ldexp(1.0, Traits::bits - 1);
        if (static_cast<double>(p) >= limit || static_cast<double>(p) <= -limit) throw InputError(where + ": momentum of particle " + std::to_string(a) + " does not fit the lattice");
        particles_.position[axis][a] = static_cast<Number>(q);
        particles_.momentum[axis][a] = static_cast<Number>(p);
      } else {
        particles_.position[axis][a] = record.position_real[axis][a];
        particles_.momentum[axis][a] = record.momentum_real[axis][a];
      }
    }
  }
  particles_.mass.assign(record.mass);
  particles_.constant.assign(record.constant);
  if (continuity_) {
    // The state's density, in counts: exact, since the snapshot's rho is a
    // count times the quantum.
    for (std::size_t a = 0; a < count; ++a) density_count_[a] = std::llround(record.density[a] / density_quantum_);
  }
  steps_ = record.steps;
  signed_steps_ = record.signed_steps;
  direction_ = record.direction;
  forces_valid_ = false;
  compute_forces();
  if (std::isfinite(record.energy_reference) && record.energy_scale > 0) {
    energy_watch_.resume(record.energy_reference, record.energy_scale, steps_);
  } else {
    energy_watch_.start(energy(), energy_floor_, steps_);
  }
}

template <int Dim, class Number>
void Simulation<Dim, Number>::save_reference() {
  const auto slot = slots_by_id();
  for (int axis = 0; axis < Dim; ++axis) {
    reference_position_[axis].resize(slot.size());
    reference_momentum_[axis].resize(slot.size());
    for (std::size_t id = 0; id < slot.size(); ++id) {
      reference_position_[axis][id] = particles_.position[axis][slot[id]];
      reference_momentum_[axis][id] = particles_.momentum[axis][slot[id]];
    }
  }
}

template <int Dim, class Number>
CompareReport Simulation<Dim, Number>::compare_to_reference() const {
  CompareReport report;
  const auto slot = slots_by_id();
  int128 largest = 0;
  double largest_real = 0;
  for (std::size_t id = 0; id < slot.size(); ++id) {
    bool differs = false;
    for (int axis = 0; axis < Dim; ++axis) {
      const Number& q = particles_.position[axis][slot[id]];
      const Number& p = particles_.momentum[axis][slot[id]];
      if constexpr (Traits::is_lattice) {
        // Periodic positions differ by the nearest image.
        int128 dq = Traits::widen(geometry_.separation(q, reference_position_[axis][id], axis));
        if (dq < 0) dq = -dq;
        int128 dp = Traits::widen(p) - Traits::widen(reference_momentum_[axis][id]);
        if (dp < 0) dp = -dp;
        largest = std::max(largest, std::max(dq, dp));
        largest_real = std::max(largest_real, static_cast<double>(dq) * position_quantum_);
        differs |= dq != 0 || dp != 0;
      } else {
        double dq = std::fabs(Traits::to_double(geometry_.separation(q, reference_position_[axis][id], axis)));
        double dp = std::fabs(Traits::to_double(p - reference_momentum_[axis][id]));
        largest_real = std::max(largest_real, dq);
        differs |= dq != 0 || dp != 0;
      }
    }
    report.particles_differing += differs;
  }
  report.exact = report.particles_differing == 0;
  report.max_position_difference = largest_real;
  if constexpr (Traits::is_lattice) {
    report.max_lattice_difference = decimal(largest);
  } else {
    std::ostringstream text;
    text.precision(6);
    text << largest_real << " m";
    report.max_lattice_difference = text.str();
  }
  return report;
}

} // namespace revsph

namespace revsph {

// The stepper for dimension Dim with the number type the lattice chose.
template <int Dim>
std::unique_ptr<Engine> make_simulation(const Scene& scene, const LatticeChoice& lattice) {
  switch (lattice.width) {
  case Width::int32: return std::make_unique<Simulation<Dim, std::int32_t>>(scene, lattice);
  case Width::int64: return std::make_unique<Simulation<Dim, std::int64_t>>(scene, lattice);
  case Width::int128: return std::make_unique<Simulation<Dim, int128>>(scene, lattice);
  case Width::checked128: return std::make_unique<Simulation<Dim, checked_int128>>(scene, lattice);
  case Width::float64: return std::make_unique<Simulation<Dim, double>>(scene, lattice);
  case Width::double_double: return std::make_unique<Simulation<Dim, DoubleDouble>>(scene, lattice);
  }
  return nullptr;
}

} // namespace revsph
