// The runtime face of the engine: a scene in, a stepper out, with the
// dimension and number type chosen once, here, at the top.
#pragma once

#include "revsph/atmosphere/conveyor.hpp"
#include "revsph/information_buffer.hpp"
#include "revsph/lattice.hpp"
#include "revsph/scene.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace revsph {

struct EnergyReport {
  double kinetic = 0;       // J (per metre of depth in 2D)
  double internal = 0;      // fluid internal energy
  double gravitational = 0; // m g z relative to the box's lower corner
  double wall = 0;          // internal energy of the wall particles
  double background = 0;    // the well-balancing term beta sum m B(z)/rho (0 without it)
  double total() const { return kinetic + internal + gravitational + wall + background; }
};

struct CompareReport {
  std::int64_t particles_differing = 0;
  std::string max_lattice_difference = "0"; // lattice units (integer); metres for the float reference
  double max_position_difference = 0;       // m
  std::int64_t buffers_differing = 0;       // particles whose dissipation buffers differ
  std::int64_t state_differing = 0;         // particles whose q, p or buffers differ
  bool exact = true;
};

// What the buffered (reversible) dissipation holds: the bits it has kept,
// summed over every buffer and the most one particle holds, and the
// particle-steps it has damped (forward steps count up, reversed ones down).
struct DissipationReport {
  bool buffered = false;
  std::uint64_t buffer_bits_total = 0;
  std::uint64_t buffer_bits_max_particle = 0;
  long long damped_particle_steps = 0;
};

struct EngineInfo {
  std::int64_t fluid_particles = 0;
  std::int64_t wall_particles = 0;
  LatticeChoice lattice;
  double dt = 0;             // s
  double support_radius = 0; // m
  double particle_mass = 0;  // kg (per metre of depth in 2D)
  std::int64_t cells = 0;
  std::vector<std::string> irreversible_terms; // empty when bit-reversible
  std::vector<std::string> terms;              // optional conservative terms in use (info lists them)
  std::vector<std::string> setup_steps;        // irreversible preparation before t = 0 (relaxation)
  // How several ranks share the run (parallel.md): "slabs" (each rank owns
  // the particles of its layers), "replicated: <why>" (each holds them
  // all), or empty on one rank.
  std::string rank_layout;
};

// The whole state of a run, in particle-id order, as snapshots hold it.
// Lattice values are widened to 128 bits; the float reference keeps its
// doubles (positions and momenta in state units, i.e. SI).
struct StateRecord {
  int dimension = 2;
  Width width = Width::int64;
  Quanta quanta;
  long long steps = 0;        // steps done since the start of the run, either direction
  long long signed_steps = 0; // forward minus backward steps: time = signed_steps * dt
  int direction = 1;          // -1 after an odd number of momentum flips
  // The energy check's E0 and scale (J), so a restart measures against the
  // run's own start; NaN when unknown (snapshots from before they were kept).
  double energy_reference = std::numeric_limits<double>::quiet_NaN();
  double energy_scale = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> kind; // 0 fluid, 1 wall
  std::vector<double> mass;       // kg (per metre of depth in 2D)
  std::vector<double> constant;   // rho0_a (liquid) or K_a (gas)
  std::array<std::vector<int128>, 3> position; // lattice units, offset from the box's lower corner
  std::array<std::vector<int128>, 3> momentum; // lattice units
  std::array<std::vector<double>, 3> position_real; // float reference only
  std::array<std::vector<double>, 3> momentum_real; // float reference only
  // Derived, for viewing: positions (m), velocities (m/s), density, pressure.
  std::array<std::vector<double>, 3> x;
  std::array<std::vector<double>, 3> v;
  std::vector<double> density;  // kg/m^3 (state, not derived, when density_is_state)
  std::vector<double> pressure; // Pa
  bool density_is_state = false; // the continuity density: a count of density quanta per particle
  // The reversible sponge's information buffers by id, x then z (empty
  // without one): state, exactly like positions and momenta.
  std::vector<InformationBuffer> sponge_buffer_x, sponge_buffer_z;
  long long damped_particle_steps = 0;
  std::vector<double> temperature;           // K, gas scenes only (else empty)
  std::vector<double> potential_temperature; // K, gas scenes only
  // The conveyed walls' calibration (empty without terrain): a restart
  // uses it rather than the one its own setup computes.
  ConveyorTable conveyor;
  std::size_t size() const { return id.size(); }
};

// The engine's own per-particle arrays in slot order (cell-sorted; ids[slot]
// is the particle there), for zero-copy views. The memory stays the same
// for the engine's life: a step re-sorts the values in place, so views show
// the current slot order. element_bytes: 4 or 8 for int32, int64 and the
// float reference; 0 (no view) for the 128-bit widths and double_double.
struct LatticeArrays {
  Width width = Width::int64;
  int dimension = 2;
  std::size_t count = 0;
  std::size_t element_bytes = 0;
  std::array<const void*, 3> position{}, momentum{};
  const std::uint32_t* id = nullptr;
  const std::uint8_t* kind = nullptr; // 0 fluid, 1 wall
  std::array<double, 3> extent{};     // box extent, lattice units
  std::array<bool, 3> periodic{};
};

// Called every few steps with the number of steps done in the current call.
using ProgressCallback = std::function<void(long long steps_done)>;

class Engine {
public:
  virtual ~Engine() = default;
  // Advances `steps` leapfrog steps. Throws RunFailure when a step cannot be
  // completed; the state is then that at the start of the failing step.
  // Also throws when the energy check (energy_watch.hpp, every
  // time.energy_check_every steps and at every flip) finds |E - E0| / scale
  // above time.energy_tolerance: the failure names the step where it was
  // found, and the state is rewound to the last check within tolerance.
  virtual void advance(long long steps, const ProgressCallback& progress = {}) = 0;
  // Negates every momentum; runs the energy check first (and may throw).
  virtual void flip_momenta() = 0;
  // Everything the trajectory depends on (state_views.hpp: state_hash_of).
  // Non-const: the id order is built in a buffer of the state (lattice_state.hpp).
  virtual std::uint64_t state_hash() = 0;
  // q, p and the dissipation buffers only (state_views.hpp: phase_space_hash_of).
  virtual std::uint64_t phase_space_hash() = 0;
  virtual LatticeArrays lattice_arrays() = 0;
  // Moves particle `id` by `units` lattice units along `axis` (an exact
  // perturbation of q, for forward/reverse experiments). Periodic axes wrap;
  // a move out of a walled box throws InputError and changes nothing.
  virtual void perturb_position(std::size_t id, int axis, long long units) = 0;
  virtual std::vector<std::string> total_momentum() const = 0; // per axis, exact
  virtual EnergyReport energy() = 0;
  virtual double max_speed() const = 0; // m/s, fluid particles
  // Largest fluid speed at any drift since the engine was made (after
  // relaxation), m/s: the max_speed_run of the summaries.
  virtual double max_speed_seen() const = 0;
  virtual DissipationReport dissipation() const = 0;
  // Projection of the vertical velocity on the scene's [wave_mode] shape,
  // m/s (NaN when the scene has none): its oscillation gives the frequency.
  virtual double wave_mode_amplitude() const = 0;
  // Largest relative energy change |E - E0| / scale seen at an energy check.
  virtual double energy_change_max() const = 0;
  // This rank's share of the pair loop at the last sort (ranks.hpp): the
  // particles of its cells and the candidate pairs it tests.
  // On a split state also the particles it has passed to another rank
  // since the engine was made, and those that crossed the periodic seam.
  struct RankLoad {
    std::int64_t particles = 0, pair_candidates = 0;
    std::int64_t migrated = 0, migrated_across_seam = 0;
  };
  virtual RankLoad rank_load() const = 0;
  // The energy check now, as advance() and flip_momenta() run it: past the
  // tolerance, rewinds to the last good check and throws RunFailure. The
  // command line calls it at the end of a run, so a run shorter than
  // time.energy_check_every steps is checked too. No-op when switched off.
  virtual void check_energy() = 0;
  // Bounding box of the fluid particles, m, in box coordinates.
  virtual std::pair<Vector3, Vector3> fluid_bounds() const = 0;
  virtual void save_reference() = 0;
  virtual CompareReport compare_to_reference() = 0;
  virtual const EngineInfo& info() const = 0;
  virtual long long steps_done() const = 0;
  virtual double time() const = 0; // s, signed: reversed steps count back
  virtual int direction() const = 0;
  virtual StateRecord export_state() = 0;
  // export_state in parts, for a snapshot written piece by piece: the
  // record without particle rows (size() 0; the counters, the conveyor's
  // calibration, the damped steps), and the rows of the ids [first, end)
  // into `piece` (row i is id first + i; its other fields untouched). The
  // rows read the whole state as export_state does: held on rank 0 (read
  // there), or else gathered onto every rank.
  virtual StateRecord export_header() = 0;
  virtual void export_rows(std::size_t first, std::size_t end, StateRecord& piece) = 0;
  // The whole state on rank 0, for reads by rank 0 alone (its output):
  // hold_whole_on_root is collective on several ranks and gathers a split
  // state onto rank 0 (with its forces), the other ranks keeping their
  // slabs; release_whole (local) gives rank 0 its slab back. Held, the
  // whole-state reads below are local and valid on rank 0; the reads that
  // combine the ranks' shares (energy, total_momentum, ...) and advance()
  // must wait for the release. Holds nest. Use WholeStateOnRoot.
  // Not held, a whole-state read (state_hash, compare_to_reference, ...)
  // is collective and gives every rank the same value; export_state then
  // leaves the whole state on every rank until the next advance().
  virtual void hold_whole_on_root() = 0;
  virtual void release_whole() = 0;
  // Replaces the state with a record of the same scene (same particles,
  // width and quanta); throws InputError naming what does not match. The
  // record's information buffers are moved into the state (they are the
  // larger part of a long damped run's record, so no second copy of them
  // is held); its other members are left as they were.
  virtual void import_state(StateRecord&& record) = 0;
  // The same from a record the caller keeps whole: imports a copy.
  void import_state(const StateRecord& record) {
    StateRecord copy = record;
    import_state(std::move(copy));
  }
  // Asks the stepper to stop after the current step (from a signal handler:
  // only sets a flag). advance() then returns early; steps_done() says where.
  virtual void request_stop() = 0;
  virtual void clear_stop() = 0; // after a stop has been handled, so the engine can run on
  virtual bool stop_requested() const = 0;
};

// The whole state held on rank 0 for the lifetime of this object (see
// Engine::hold_whole_on_root); every rank constructs it at the same point.
class WholeStateOnRoot {
public:
  explicit WholeStateOnRoot(Engine& engine) : engine_(engine) { engine_.hold_whole_on_root(); }
  ~WholeStateOnRoot() { engine_.release_whole(); }
  WholeStateOnRoot(const WholeStateOnRoot&) = delete;
  WholeStateOnRoot& operator=(const WholeStateOnRoot&) = delete;

private:
  Engine& engine_;
};

// Builds particles and lattice from the scene. Throws InputError when the
// scene cannot be put on a lattice (a forced width too narrow, say).
// What the engine is built for. A restart replaces the state with a
// snapshot's, which holds the relaxed state already: the relaxation steps
// are skipped (the rest of the setup runs as for a fresh start).
enum class EngineStart { fresh, restart };

std::unique_ptr<Engine> make_engine(const Scene& scene, EngineStart start = EngineStart::fresh);

} // namespace revsph
