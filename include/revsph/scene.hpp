// A parsed scene: everything the engine is asked to do, validated, in SI
// units. Data flows one way: scene file -> Scene -> particles + terms.
#pragma once

#include "revsph/eos.hpp"
#include "revsph/integrator.hpp"
#include "revsph/kernels.hpp"
#include "revsph/lattice.hpp"
#include "revsph/atmosphere/sounding.hpp"
#include "revsph/atmosphere/terrain.hpp"
#include "revsph/atmosphere/wave_mode.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace revsph {

using Vector3 = std::array<double, 3>;

// Bad input: the message is one line, "where: key: what". Control
// characters (a newline quoted from the input, say) are escaped, so the
// line stays one line.
std::string one_line(const std::string& text);
struct InputError : std::runtime_error {
  explicit InputError(const std::string& message) : std::runtime_error(one_line(message)) {}
};
// A scene that runs on one rank only (its lattice width), refused on several.
struct SingleRankOnly : InputError {
  using InputError::InputError;
};

struct FluidBlock {
  Vector3 lower{0, 0, 0};
  Vector3 upper{0, 0, 0};
};

enum class InitialVelocity { rest, uniform, taylor_green, random, sound_wave };

enum class DensityMethod { summation, continuity };
bool parse_density_method(const std::string& text, DensityMethod& method);
std::string density_method_name(DensityMethod method);

struct Scene {
  // The defaults below are those of a scene file that leaves a key out:
  // the readers (src/scene.cpp) take them from a default-constructed Scene.
  std::string name = "unnamed";
  std::string description;
  std::string source_path; // file the scene came from, or "<embedded>"
  std::string source_text; // the TOML text as read, before --set overrides
  std::vector<std::string> overrides; // the --set arguments applied
  // The scene as read, base scenes and overrides applied, in one canonical
  // TOML form (keys sorted, comments and layout dropped, numbers in their
  // shortest exact form), without the keys that decide nothing of the
  // trajectory ([output], [scene] name and description, time.steps,
  // time.until, check_stability, energy_tolerance, energy_check_every): what the state
  // hash covers of the scene.
  std::string canonical_text;

  int dimension = 2;

  // [domain]: the fluid region [0, size]; walls lie outside it on
  // non-periodic axes.
  Vector3 size{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  int wall_layers = 3;

  // [particles]
  double spacing = 0.01; // m

  // [kernel]
  KernelType kernel = KernelType::wendland_c2;
  double support_factor = 3.0; // support radius R in units of spacing

  // [sph]: density as a function of the positions (summation, the
  // symplectic form) or as a state variable (continuity, classical WCSPH).
  DensityMethod density_method = DensityMethod::summation;
  // [sph] viscosity: alpha of the reversible pairwise artificial viscosity
  // (pair_viscosity.hpp); 0 switches it off.
  double viscosity = 0.0;
  // [sph] particle_scale_damping: rate (1/s) of the reversible damping of
  // each fluid particle's velocity towards the polynomial fit of its
  // neighbours' (particle_scale_damping.hpp); 0 switches it off.
  // particle_scale_order: the fit's degree, 2 or 4.
  // particle_scale_radius: the fit's radius r_f in units of spacing; its
  // default depends on the order (default_particle_scale_radius).
  double particle_scale_damping = 0.0;
  int particle_scale_order = 2;
  double particle_scale_radius = default_particle_scale_radius(2);
  // 2.5 dr for the quadratic (about 20 neighbours), 3.5 dr for the
  // quartic (about 36 for its 15 coefficients).
  static constexpr double default_particle_scale_radius(int order) { return order == 4 ? 3.5 : 2.5; }
  long long particle_scale_interval = 1; // steps from one sweep to the next

  // [material]
  Eos eos;
  double density = 1000.0;  // kg/m^3, reference (liquid) or initial (gas)
  double pressure = 1.0e5;  // Pa, initial gas pressure (ideal gas only: K = P / rho^gamma)
  double gas_constant = 287.05;          // J/(kg K), specific; gas scenes report T = P / (rho R)
  double reference_pressure = 1.0e5;     // Pa, p0 of the potential temperature theta = T (p0/P)^(R/cp)
  // beta of the conservative well-balancing term (terms/background_pressure.hpp);
  // isothermal atmosphere only, 0 = off.
  double background_pressure_fraction = 0.0;

  // [gravity]
  Vector3 gravity{0, 0, 0}; // m/s^2

  // [lattice]
  LatticeRequest lattice;

  // [time]
  double dt = 0.0;        // s; 0 means from the Courant number
  double courant = 0.1;   // dt = courant * R / c
  long long steps = 1000; // default step count for run and roundtrip
  double until = -1.0;    // time.until, s: the simulated time a run reaches in place of `steps`; -1: not given
  bool check_stability = true; // refuse dt above stability_limit()
  // Energy blow-up check (energy_watch.hpp): every energy_check_every steps
  // the run stops when |E - E0| / scale exceeds energy_tolerance.
  double energy_tolerance = 1e-2;   // relative; 0 switches the check off
  long long energy_check_every = 10; // steps
  IntegratorType integrator = IntegratorType::leapfrog;

  // [initial]
  InitialVelocity initial_velocity = InitialVelocity::rest;
  Vector3 uniform_velocity{0, 0, 0}; // m/s
  double velocity_amplitude = 0.0;   // m/s, Taylor-Green and sound wave; random: each component uniform in +-amplitude
  bool hydrostatic = false;          // liquid: hydrostatic pressure in the blocks at t = 0
  double jitter = 0.0;               // fraction of spacing, uniform random offset
  // Ideal gas only: an isothermal atmosphere at `temperature`, rho(z) =
  // density exp(-z/H), H = R T / g, gravity along the last axis. Particles
  // keep equal volume: mass rho(z) dr^dim and their own entropy constant
  // K = P(z) / rho(z)^gamma, so a displaced parcel keeps its theta.
  bool isothermal_atmosphere = false;
  double temperature = 250.0;        // K
  // Or the atmosphere of a sounding ([initial] stratification =
  // "sounding", [sounding]): T or theta and optionally U from a table of
  // levels, hydrostatic (atmosphere/sounding.hpp). Masses and K as for the
  // isothermal atmosphere, from its rho(z) and P(z).
  Sounding sounding;
  // Damped steps before t = 0 that bring the particles to the discrete
  // equilibrium of the actual SPH forces (setup only; irreversible).
  long long relaxation_steps = 0;
  double relaxation_damping = 0.0;   // fraction of every momentum removed per relaxation step
  // Sweeps that scale the masses until each gas particle's own SPH density
  // is rho(z) of the profile, before the relaxation (setup only): the
  // kernel's average of the convex exp(-z/H) stands 0.45% above it.
  long long density_matching_sweeps = 0;
  unsigned long long seed = 1;

  // [wave_mode]: one internal-wave mode added to the velocities after
  // relaxation (isothermal atmosphere only).
  WaveMode wave_mode;

  // [terrain], [flow], [sponge]: the mountain-wave scenes (a stratified
  // atmosphere only). The flow U along x starts impulsively at t = 0, after
  // the relaxation; the wall particles under the ground are conveyed with it
  // along the terrain (positions a function of time: still reversible).
  Terrain terrain;
  double flow_velocity = 0.0; // U, m/s (uniform; a sounding's wind column gives U(z) instead)
  // T, s: 0 starts the flow impulsively; above 0 the gas starts at rest and
  // a body force brings it to U(z) over T (atmosphere/flow_ramp.hpp).
  double flow_ramp_time = 0.0;
  Sponge sponge;
  // [lateral_zones]: relaxation toward U at the periodic channel's ends.
  LateralZones lateral_zones;

  std::vector<FluidBlock> fluid;

  // [output]
  bool output_enabled = true;
  std::string output_directory;     // "" : revsph-output/<name>
  long long output_every_steps = 0; // 0: from every_time, or a tenth of the run
  double output_every_time = 0.0;   // s
  std::string picture_field = "speed";

  double support_radius() const { return support_factor * spacing; }
  // The computational box: size plus the wall layers and one spacing of
  // margin on every non-periodic axis.
  Vector3 box_lower() const;
  Vector3 box_upper() const;
  double time_step() const; // dt, or the Courant estimate
  double signal_speed() const; // m/s, the sound speed (gas: sqrt(gamma P / rho))
  double scale_height() const; // m, R T / g of the isothermal atmosphere
  double buoyancy_frequency() const; // 1/s, N = g / sqrt(cp T) of the isothermal atmosphere
  // An atmosphere: isothermal or from a sounding.
  bool stratified() const { return isothermal_atmosphere || sounding.enabled; }
  // A background flow: flow.velocity, or a sounding's wind column.
  bool has_flow() const { return flow_velocity != 0.0 || sounding.has_wind(); }
  BackgroundFlow background_flow() const;
  // Density and pressure of the atmosphere (isothermal or the sounding's) at height z (m).
  double atmosphere_density(double z) const;
  double atmosphere_pressure(double z) const;
  double min_particle_mass() const;
  double max_particle_mass() const;
  // The largest dt the scene's explicit step is expected to survive,
  // stable_courant(integrator) R / c: 0.5 for leapfrog, 0.4 yoshida4, 0.7
  // kahan_li6, measured by bench/stability_map/stability_map.sh (flows there stay below
  // Mach 0.3; docs/status.md).
  double stability_limit() const;
  bool has_walls() const;
};

// A scene name names the output files: a plain stem of letters, digits,
// '_', '-' and '.', not starting with '.', 1 to max_name_length characters.
constexpr std::size_t max_name_length = 100;
bool plain_name(const std::string& name);

// The largest scene text read (snapshots store it whole).
constexpr std::size_t max_scene_bytes = 16 * 1024 * 1024;

// Parses and validates. Throws InputError with one line naming file, line
// and key. `overrides` are "section.key=value" strings (--set).
Scene parse_scene_file(const std::string& path, const std::vector<std::string>& overrides);
Scene parse_scene_text(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides);

// The canonical text (Scene::canonical_text) of a scene text with its
// overrides, without validating the scene.
std::string canonical_scene_text(const std::string& text, const std::string& source_name,
                                 const std::vector<std::string>& overrides);

// The scene compiled into the binary (cases/dam_break_coarse.toml).
const char* default_scene_text();

} // namespace revsph
