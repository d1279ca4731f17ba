#include "revsph/scene.hpp"
#include "revsph/math.hpp"
#include "revsph/names.hpp"
#include "revsph/scene_values.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace revsph {

std::string one_line(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += '?';
    else out += c;
  }
  return out;
}

Vector3 Scene::box_lower() const {
  Vector3 lower{0, 0, 0};
  for (int axis = 0; axis < dimension; ++axis) {
    if (!periodic[axis]) lower[axis] = -(wall_layers + 1) * spacing;
  }
  return lower;
}
Vector3 Scene::box_upper() const {
  Vector3 upper{0, 0, 0};
  for (int axis = 0; axis < dimension; ++axis) {
    upper[axis] = size[axis] + (periodic[axis] ? 0.0 : (wall_layers + 1) * spacing);
  }
  return upper;
}
bool Scene::has_walls() const {
  for (int axis = 0; axis < dimension; ++axis) {
    if (!periodic[axis]) return wall_layers > 0;
  }
  return false;
}
double Scene::signal_speed() const {
  if (sounding.enabled) {
    return std::sqrt(eos.gamma * gas_constant * sounding.highest_temperature(box_lower()[dimension - 1], box_upper()[dimension - 1]));
  }
  if (isothermal_atmosphere) return std::sqrt(eos.gamma * gas_constant * temperature);
  if (eos.type == EosType::ideal_gas) return std::sqrt(eos.gamma * pressure / density);
  return eos.sound_speed;
}
double Scene::scale_height() const { return gas_constant * temperature / std::fabs(gravity[dimension - 1]); }
double Scene::buoyancy_frequency() const {
  const double specific_heat = eos.gamma * gas_constant / (eos.gamma - 1.0); // cp
  return std::fabs(gravity[dimension - 1]) / std::sqrt(specific_heat * temperature);
}
double Scene::atmosphere_density(double z) const {
  if (sounding.enabled) return sounding.density(z);
  return density * math::exponential(-z / scale_height());
}
double Scene::atmosphere_pressure(double z) const {
  if (sounding.enabled) return sounding.pressure(z);
  return atmosphere_density(z) * gas_constant * temperature;
}
BackgroundFlow Scene::background_flow() const {
  BackgroundFlow flow;
  flow.uniform = flow_velocity;
  if (sounding.has_wind()) flow.profile = std::make_shared<const Sounding>(sounding);
  return flow;
}
double Scene::min_particle_mass() const {
  const double volume = math::whole_power(spacing, dimension);
  if (!stratified()) return density * volume;
  return atmosphere_density(box_upper()[dimension - 1]) * volume;
}
double Scene::max_particle_mass() const {
  const double volume = math::whole_power(spacing, dimension);
  if (!stratified()) return density * volume;
  return atmosphere_density(box_lower()[dimension - 1]) * volume;
}
double Scene::time_step() const {
  if (dt > 0) return dt;
  return courant * support_radius() / signal_speed();
}
double Scene::stability_limit() const {
  return stable_courant(integrator) * support_radius() / signal_speed();
}

bool plain_name(const std::string& name) {
  if (name.empty() || name.size() > max_name_length || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
  });
}

namespace {

// Every default a reader falls back on is the default-constructed Scene's.
const Scene& defaults() {
  static const Scene scene;
  return scene;
}

const std::set<std::string>& scene_sections() {
  static const std::set<std::string> sections = {"scene", "domain", "particles", "kernel", "material",
                                                 "sph", "gravity", "lattice", "time", "initial", "wave_mode", "terrain", "flow",
                                                 "sponge", "lateral_zones", "sounding", "fluid", "output"};
  return sections;
}

// A TOML basic string holding `text` exactly.
std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned char>(c));
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The run's length is one value, time.steps or time.until: set as either
// key (by a --set, or by a scene over its base), it replaces the other.
void replace_run_length(toml::table& time, const std::string& key_set) {
  if (key_set == "steps") time.erase("until");
  if (key_set == "until") time.erase("steps");
}

// Applies one "section.key=value" override to the parsed document. The
// value is read as TOML; if that fails, as a bare string.
void apply_override(toml::table& document, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(where + ": expected section.key=value");
  }
  std::string path = assignment.substr(0, equals);
  std::string value_text = assignment.substr(equals + 1);
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); })) {
    throw InputError(where + ": " + path + ": expected section.key=value");
  }
  // One key, one value: a line break would let a second assignment in.
  if (std::any_of(assignment.begin(), assignment.end(), [](char c) { return c == '\n' || c == '\r' || c == '\0'; })) {
    throw InputError(where + ": " + path + ": a --set value must be one line (no line break)");
  }
  if (parts.size() != 2) {
    throw InputError(where + ": " + path + ": expected section.key=value (one section, one key)");
  }
  if (!scene_sections().count(parts[0])) throw InputError(where + ": " + parts[0] + ": unknown section");
  toml::table* table = &document;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* child = table->get(parts[i]);
    if (!child) {
      table->insert(parts[i], toml::table{});
      child = table->get(parts[i]);
    }
    if (!child->is_table()) {
      throw InputError(where + ": " + path + ": '" + parts[i] + "' is not a section (arrays of tables cannot be set)");
    }
    table = child->as_table();
  }
  // A bare word is a string; either way the value carries the --set
  // argument as its source, so every error about it names the argument.
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text, where);
  } catch (const toml::parse_error&) {
    parsed = toml::parse("value = " + toml_string(value_text), where);
  }
  if (parsed.size() != 1) throw InputError(where + ": " + path + ": expected one value");
  toml::node* value = parsed.get("value");
  table->insert_or_assign(parts.back(), std::move(*value));
  // insert_or_assign keeps the source of the moved node: "--set ..." line 1.
  if (parts[0] == "time") replace_run_length(*table, parts[1]);
}

void check_positive(SectionReader& reader, const std::string& key, double value) {
  if (!(value > 0)) {
    std::ostringstream text;
    text << "must be positive (got " << value << ")";
    reader.fail(key, text.str());
  }
}

// The parsed document and the name errors cite, with a reader per section.
struct SceneDocument {
  const toml::table& document;
  const std::string& source;
  SectionReader section(const char* name) const { return SectionReader(document[name].as_table(), name, source); }
};

// Every top-level key must be a known section, written as a table.
void check_sections(const SceneDocument& reader) {
  for (auto&& [key, node] : reader.document) {
    if (!scene_sections().count(std::string(key.str()))) {
      throw InputError(node_location(node, reader.source) + ": " + std::string(key.str()) + ": unknown section");
    }
    if (key.str() != "fluid" && !node.is_table()) {
      throw InputError(node_location(node, reader.source) + ": " + std::string(key.str()) + ": must be a section [" +
                       std::string(key.str()) + "]");
    }
  }
}

// [scene]: name, description, dimension.
void read_scene_section(const SceneDocument& reader, Scene& scene) {
  SectionReader about = reader.section("scene");
  scene.name = about.text("name", defaults().name);
  if (!plain_name(scene.name)) {
    about.fail("name", "must be a plain file-name stem: 1 to " + std::to_string(max_name_length) +
                           " letters, digits, '_', '-' or '.', not starting with '.' (it names the output files)");
  }
  scene.description = about.text("description", defaults().description);
  // Bases are resolved with the file, before any --set applies.
  if (about.has("base")) about.fail("base", "a base scene is read with the scene file; it cannot be set with --set");
  scene.dimension = static_cast<int>(about.integer("dimension", defaults().dimension));
  if (scene.dimension != 2 && scene.dimension != 3) about.fail("dimension", "must be 2 or 3");
  about.reject_unknown_keys();
}

// [domain].
void read_domain(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader domain = reader.section("domain");
  scene.size = domain.vector("size", defaults().size, dim);
  for (int axis = 0; axis < dim; ++axis) {
    if (!(scene.size[axis] > 0)) domain.fail("size", "every extent must be positive");
  }
  scene.periodic = domain.flags("periodic", defaults().periodic, dim);
  long long layers = domain.integer("wall_layers", defaults().wall_layers);
  if (layers < 0 || layers > 20) domain.fail("wall_layers", "must be between 0 and 20");
  scene.wall_layers = static_cast<int>(layers);
  domain.reject_unknown_keys();
}

// [particles].
void read_particles(const SceneDocument& reader, Scene& scene) {
  SectionReader particles = reader.section("particles");
  scene.spacing = particles.number("spacing", defaults().spacing);
  check_positive(particles, "spacing", scene.spacing);
  particles.reject_unknown_keys();
}

// [kernel].
void read_kernel(const SceneDocument& reader, Scene& scene) {
  SectionReader kernel = reader.section("kernel");
  std::string kernel_text = kernel.text("type", kernel_name(defaults().kernel));
  if (!parse_kernel(kernel_text, scene.kernel)) kernel.fail("type", "unknown kernel '" + kernel_text + "' (" + choices_of<KernelType>() + ")");
  scene.support_factor = kernel.number("support", defaults().support_factor);
  if (!(scene.support_factor >= 1.0 && scene.support_factor <= 10.0)) kernel.fail("support", "must be between 1 and 10 particle spacings");
  kernel.reject_unknown_keys();
}

// [sph].
void read_sph(const SceneDocument& reader, Scene& scene) {
  SectionReader sph = reader.section("sph");
  std::string density_text = sph.text("density", density_method_name(defaults().density_method));
  if (!parse_density_method(density_text, scene.density_method)) {
    sph.fail("density", "unknown density method '" + density_text + "' (" + choices_of<DensityMethod>() + ")");
  }
  scene.viscosity = sph.number("viscosity", defaults().viscosity);
  if (scene.viscosity < 0) sph.fail("viscosity", "must not be negative (0 switches it off)");
  scene.particle_scale_damping = sph.number("particle_scale_damping", defaults().particle_scale_damping);
  if (scene.particle_scale_damping < 0) {
    sph.fail("particle_scale_damping", "must not be negative, 1/s (0 switches it off)");
  }
  const long long order = sph.integer("particle_scale_order", defaults().particle_scale_order);
  if (order != 2 && order != 4) sph.fail("particle_scale_order", "must be 2 or 4 (the degree of the fit)");
  scene.particle_scale_order = static_cast<int>(order);
  scene.particle_scale_radius =
      sph.number("particle_scale_radius", Scene::default_particle_scale_radius(scene.particle_scale_order));
  scene.particle_scale_interval = sph.integer("particle_scale_interval", defaults().particle_scale_interval);
  if (scene.particle_scale_interval < 1) sph.fail("particle_scale_interval", "must be at least 1 (steps)");
  // On the square lattice a fit of degree P through only P + 1 rows of
  // particles reproduces any pattern of the rows and damps none of it: the
  // radius must take in P + 3 rows, more than 1 + P / 2 spacings.
  const int least_radius = 1 + scene.particle_scale_order / 2;
  if (!(scene.particle_scale_radius > least_radius)) {
    sph.fail("particle_scale_radius", "must exceed " + std::to_string(least_radius) + " (units of the spacing) for a fit of degree " +
                                          std::to_string(scene.particle_scale_order) +
                                          ": through fewer rows of particles it reproduces every row pattern and damps none");
  }
  sph.reject_unknown_keys();
}

// [material]: the equation of state and its constants.
void read_material(const SceneDocument& reader, Scene& scene) {
  SectionReader material = reader.section("material");
  std::string eos_text = material.text("eos", eos_name(defaults().eos.type));
  if (!parse_eos(eos_text, scene.eos.type)) {
    material.fail("eos", "unknown equation of state '" + eos_text + "' (" + choices_of<EosType>() + ")");
  }
  scene.density = material.number("density", defaults().density);
  check_positive(material, "density", scene.density);
  if (scene.eos.type == EosType::ideal_gas) {
    scene.eos.gamma = material.number("gamma", defaults().eos.gamma);
    if (!(scene.eos.gamma > 1.0)) material.fail("gamma", "must be greater than 1");
    scene.pressure = material.number("pressure", defaults().pressure);
    check_positive(material, "pressure", scene.pressure);
  }
  if (scene.eos.type != EosType::liquid) {
    scene.gas_constant = material.number("gas_constant", defaults().gas_constant);
    check_positive(material, "gas_constant", scene.gas_constant);
    scene.reference_pressure = material.number("reference_pressure", defaults().reference_pressure);
    check_positive(material, "reference_pressure", scene.reference_pressure);
    scene.background_pressure_fraction = material.number("background_pressure_fraction", defaults().background_pressure_fraction);
    if (scene.background_pressure_fraction < 0 || scene.background_pressure_fraction > 1) {
      material.fail("background_pressure_fraction", "must be in [0, 1]");
    }
  }
  if (scene.eos.type != EosType::ideal_gas) { // liquid and isothermal: P from c^2
    scene.eos.sound_speed = material.number("sound_speed", defaults().eos.sound_speed);
    check_positive(material, "sound_speed", scene.eos.sound_speed);
  }
  // Documented keys of another equation of state: said so, not "unknown".
  for (const char* key : {"gamma", "pressure"}) {
    if (scene.eos.type != EosType::ideal_gas && material.has(key)) material.fail(key, "only for eos = \"ideal_gas\"");
  }
  for (const char* key : {"gas_constant", "reference_pressure", "background_pressure_fraction"}) {
    if (scene.eos.type == EosType::liquid && material.has(key)) {
      material.fail(key, "only for the gas equations of state (eos = \"ideal_gas\" or \"isothermal\")");
    }
  }
  if (scene.eos.type == EosType::ideal_gas && material.has("sound_speed")) {
    material.fail("sound_speed", "not for eos = \"ideal_gas\" (its sound speed is sqrt(gamma P / rho))");
  }
  material.reject_unknown_keys();
}

// [gravity].
void read_gravity(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader gravity = reader.section("gravity");
  scene.gravity = gravity.vector("acceleration", defaults().gravity, dim);
  gravity.reject_unknown_keys();
}

// [lattice].
void read_lattice(const SceneDocument& reader, Scene& scene) {
  SectionReader lattice = reader.section("lattice");
  const LatticeRequest& fallback = defaults().lattice;
  std::string width_text = lattice.text("width", fallback.width_automatic ? "auto" : width_name(fallback.width));
  if (width_text == "auto") {
    scene.lattice.width_automatic = true;
  } else if (parse_width(width_text, scene.lattice.width)) {
    scene.lattice.width_automatic = false;
  } else {
    lattice.fail("width", "unknown width '" + width_text + "' (auto, " + choices_of<Width>() + ")");
  }
  scene.lattice.position_resolution = lattice.number("position_resolution", fallback.position_resolution);
  check_positive(lattice, "position_resolution", scene.lattice.position_resolution);
  scene.lattice.velocity_resolution = lattice.number("velocity_resolution", fallback.velocity_resolution);
  check_positive(lattice, "velocity_resolution", scene.lattice.velocity_resolution);
  scene.lattice.max_speed = lattice.number("max_speed", fallback.max_speed);
  check_positive(lattice, "max_speed", scene.lattice.max_speed);
  long long headroom = lattice.integer("headroom_bits", fallback.headroom_bits);
  if (headroom < 0 || headroom > 64) lattice.fail("headroom_bits", "must be between 0 and 64");
  scene.lattice.headroom_bits = static_cast<int>(headroom);
  lattice.reject_unknown_keys();
}

// [time].
void read_time(const SceneDocument& reader, Scene& scene) {
  SectionReader time = reader.section("time");
  if (time.has("dt")) {
    scene.dt = time.number("dt", defaults().dt);
    check_positive(time, "dt", scene.dt);
  }
  scene.courant = time.number("courant", defaults().courant);
  if (!(scene.courant > 0 && scene.courant <= 2.0)) time.fail("courant", "must be in (0, 2]");
  scene.steps = time.integer("steps", defaults().steps);
  if (scene.steps < 0) time.fail("steps", "must not be negative");
  if (time.has("until")) {
    if (time.has("steps")) time.fail("until", "the run's length is given twice: keep time.until (s) or time.steps, not both");
    scene.until = time.number("until", 0.0);
    if (!(scene.until >= 0 && scene.until <= 1e15)) time.fail("until", "must be a time from 0 to 1e15 s");
  }
  scene.check_stability = time.boolean("check_stability", defaults().check_stability);
  scene.energy_tolerance = time.number("energy_tolerance", defaults().energy_tolerance);
  if (scene.energy_tolerance < 0) time.fail("energy_tolerance", "must not be negative (0 switches the check off)");
  scene.energy_check_every = time.integer("energy_check_every", defaults().energy_check_every);
  if (scene.energy_check_every < 1) time.fail("energy_check_every", "must be at least 1 step");
  std::string integrator_text = time.text("integrator", integrator_name(defaults().integrator));
  if (!parse_integrator(integrator_text, scene.integrator)) {
    time.fail("integrator", "unknown integrator '" + integrator_text + "' (" + choices_of<IntegratorType>() + ")");
  }
  time.reject_unknown_keys();
}

// [initial]: velocities, stratification, relaxation, density matching.
void read_initial(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader initial = reader.section("initial");
  std::string velocity_text = initial.text("velocity", name_of(defaults().initial_velocity));
  if (!parse_name(velocity_text, scene.initial_velocity)) {
    initial.fail("velocity", "unknown initial velocity '" + velocity_text + "' (" + choices_of<InitialVelocity>() + ")");
  }
  // One wavelength across the box: the wave must close on itself.
  if (scene.initial_velocity == InitialVelocity::sound_wave && !scene.periodic[0]) {
    initial.fail("velocity", "sound_wave needs a periodic first axis (domain.periodic)");
  }
  scene.uniform_velocity = initial.vector("uniform_velocity", defaults().uniform_velocity, dim);
  scene.velocity_amplitude = initial.number("amplitude", defaults().velocity_amplitude);
  if (scene.velocity_amplitude < 0) initial.fail("amplitude", "must not be negative");
  scene.hydrostatic = initial.boolean("hydrostatic", defaults().hydrostatic);
  if (scene.hydrostatic && scene.eos.type != EosType::liquid) initial.fail("hydrostatic", "only for the liquid equation of state");
  scene.jitter = initial.number("jitter", defaults().jitter);
  if (scene.jitter < 0 || scene.jitter >= 0.5) initial.fail("jitter", "must be in [0, 0.5) particle spacings");
  std::string stratification = initial.text("stratification", defaults().isothermal_atmosphere ? "isothermal" : "none");
  if (stratification == "isothermal") scene.isothermal_atmosphere = true;
  else if (stratification == "sounding") scene.sounding.enabled = true;
  else if (stratification != "none") {
    initial.fail("stratification", "unknown stratification '" + stratification + "' (none, isothermal, sounding)");
  }
  if (scene.sounding.enabled && initial.has("temperature")) {
    initial.fail("temperature", "the sounding gives the temperature: leave initial.temperature out");
  }
  scene.temperature = initial.number("temperature", defaults().temperature);
  check_positive(initial, "temperature", scene.temperature);
  if (scene.stratified()) {
    if (scene.eos.type != EosType::ideal_gas) initial.fail("stratification", "needs the ideal_gas equation of state");
    bool vertical = scene.gravity[dim - 1] < 0;
    for (int axis = 0; axis + 1 < dim; ++axis) vertical &= scene.gravity[axis] == 0;
    if (!vertical) initial.fail("stratification", "needs gravity along the last axis, pointing down");
  }
  if (scene.background_pressure_fraction != 0 && !scene.stratified()) {
    reader.section("material").fail("background_pressure_fraction", "needs a stratified atmosphere, initial.stratification = \"isothermal\" or \"sounding\" (the background it subtracts)");
  }
  if (scene.sounding.enabled && reader.section("material").has("density")) {
    reader.section("material").fail("density", "the sounding gives the density (its ground pressure and temperature): leave material.density out");
  }
  scene.relaxation_steps = initial.integer("relaxation_steps", defaults().relaxation_steps);
  if (scene.relaxation_steps < 0) initial.fail("relaxation_steps", "must not be negative");
  scene.relaxation_damping = initial.number("relaxation_damping", defaults().relaxation_damping);
  if (scene.relaxation_damping < 0 || scene.relaxation_damping >= 1) initial.fail("relaxation_damping", "must be in [0, 1)");
  scene.density_matching_sweeps = initial.integer("density_matching_sweeps", defaults().density_matching_sweeps);
  if (scene.density_matching_sweeps < 0) initial.fail("density_matching_sweeps", "must not be negative");
  if (scene.density_matching_sweeps > 0 && !scene.stratified()) {
    initial.fail("density_matching_sweeps", "needs initial.stratification = \"isothermal\" or \"sounding\" (the profile it matches)");
  }
  long long seed = initial.integer("seed", static_cast<long long>(defaults().seed));
  if (seed < 0) initial.fail("seed", "must not be negative");
  scene.seed = static_cast<unsigned long long>(seed);
  initial.reject_unknown_keys();
}

// [wave_mode].
void read_wave_mode(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader wave = reader.section("wave_mode");
  if (reader.document.contains("wave_mode")) {
    WaveMode& mode = scene.wave_mode;
    mode.enabled = true;
    mode.horizontal_wavelength = wave.number("horizontal_wavelength", scene.size[0]);
    check_positive(wave, "horizontal_wavelength", mode.horizontal_wavelength);
    const double waves = scene.size[0] / mode.horizontal_wavelength;
    if (std::fabs(waves - std::round(waves)) > 1e-9 * waves || std::round(waves) < 1) {
      wave.fail("horizontal_wavelength", "the periodic x extent (domain.size) must hold a whole number of wavelengths");
    }
    mode.vertical_mode = static_cast<int>(wave.integer("vertical_mode", defaults().wave_mode.vertical_mode));
    if (mode.vertical_mode < 1 || mode.vertical_mode > 1000) wave.fail("vertical_mode", "must be an integer from 1 to 1000");
    mode.amplitude = wave.number("amplitude", defaults().wave_mode.amplitude);
    check_positive(wave, "amplitude", mode.amplitude);
    if (!scene.isothermal_atmosphere) wave.fail("amplitude", "a wave mode needs initial.stratification = \"isothermal\"");
    if (!scene.periodic[0] || scene.periodic[dim - 1]) {
      wave.fail("horizontal_wavelength", "a wave mode needs x periodic and the vertical axis bounded by walls");
    }
  }
  wave.reject_unknown_keys();
}

// [sounding]: the levels [z, T or theta, U], the column the second number
// is and the ground pressure; the levels span the gas, and the profile
// stays positive over the whole box.
void read_sounding(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader section = reader.section("sounding");
  Sounding& sounding = scene.sounding;
  if (!reader.document.contains("sounding")) {
    if (sounding.enabled) section.fail("levels", "initial.stratification = \"sounding\" needs a [sounding] section");
    return;
  }
  if (!sounding.enabled) section.fail("levels", "a [sounding] needs initial.stratification = \"sounding\"");
  const std::string variable = section.text("variable", "temperature");
  if (variable == "potential_temperature") sounding.potential = true;
  else if (variable != "temperature") {
    section.fail("variable", "unknown variable '" + variable + "' (temperature, potential_temperature)");
  }
  sounding.ground_pressure = section.number("ground_pressure", sounding.ground_pressure);
  check_positive(section, "ground_pressure", sounding.ground_pressure);
  const auto levels = section.rows("levels", 2, 3, "[z, T] or [z, T, U]");
  if (levels.size() < 2) section.fail("levels", "a sounding needs at least two levels (or sounding.table, a CSV file)");
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const std::string level = "level " + std::to_string(k + 1) + ": ";
    if (k > 0 && !(levels[k][0] > levels[k - 1][0])) section.fail("levels", level + "z must increase");
    if (!(levels[k][1] > 0)) section.fail("levels", level + (sounding.potential ? "theta" : "T") + " must be positive");
    sounding.height.push_back(levels[k][0]);
    sounding.value.push_back(levels[k][1]);
    if (levels[k].size() == 3) sounding.wind.push_back(levels[k][2]);
  }
  const double top = scene.size[dim - 1];
  if (sounding.height.front() > 0.0 || sounding.height.back() < top) {
    section.fail("levels", "the levels must span the gas, z from 0 (or below) to domain.size z (" + std::to_string(top) +
                               " m) or above; beyond the ends the end values hold");
  }
  sounding.prepare(std::fabs(scene.gravity[dim - 1]), scene.gas_constant, scene.eos.gamma, scene.reference_pressure);
  const double box_top = scene.box_upper()[dim - 1];
  if (sounding.potential && !(sounding.exner(box_top) > 0)) {
    section.fail("levels", "the pressure of this theta profile reaches zero below the top of the box (" +
                               std::to_string(box_top) + " m)");
  }
  section.reject_unknown_keys();
}

// [terrain]: the shape's parameters, or the table of a "table" profile
// (terrain.profile, which terrain.table's CSV file is read into).
void read_terrain_shape(SectionReader& terrain, Scene& scene) {
  Terrain& ground = scene.terrain;
  const std::string shape = terrain.text("shape", "agnesi");
  if (!parse_name(shape, ground.shape)) terrain.fail("shape", "unknown shape '" + shape + "' (" + choices_of<TerrainShape>() + ")");
  if (ground.shape != TerrainShape::table) {
    ground.height = terrain.number("height", 100.0);
    if (!(ground.height >= 0)) terrain.fail("height", "must not be negative");
  }
  ground.half_width = terrain.number("half_width", 10000.0);
  check_positive(terrain, "half_width", ground.half_width);
  ground.ripple_wavelength = terrain.number("ripple_wavelength", 0.0);
  if (ground.shape == TerrainShape::ripples) {
    check_positive(terrain, "ripple_wavelength", ground.ripple_wavelength);
  } else if (terrain.has("ripple_wavelength")) {
    terrain.fail("ripple_wavelength", "is for terrain.shape = \"ripples\"");
  }
  const auto profile = terrain.pairs("profile");
  if (ground.shape != TerrainShape::table) {
    if (!profile.empty()) terrain.fail("profile", "is for terrain.shape = \"table\"");
    return;
  }
  if (profile.size() < 2) terrain.fail("profile", "a table needs at least two [x, h] points (or terrain.table, a CSV file)");
  const double period = scene.size[0];
  for (std::size_t i = 0; i < profile.size(); ++i) {
    if (profile[i][1] < 0) terrain.fail("profile", "point " + std::to_string(i + 1) + ": the height must not be negative");
    if (i > 0 && !(profile[i][0] > profile[i - 1][0])) {
      terrain.fail("profile", "point " + std::to_string(i + 1) + ": x must increase");
    }
    ground.table_x.push_back(profile[i][0]);
    ground.table_h.push_back(profile[i][1]);
  }
  if (ground.table_x.front() != 0.0 || ground.table_x.back() != period) {
    terrain.fail("profile", "the table must span the channel, x from 0 to domain.size x (" + std::to_string(period) + " m)");
  }
  if (ground.table_h.front() != ground.table_h.back()) {
    terrain.fail("profile", "the channel is periodic: h at x = 0 and at x = domain.size x must be equal");
  }
  ground.height = *std::max_element(ground.table_h.begin(), ground.table_h.end());
  // A height inherited from a base scene (or written) must agree with the table.
  if (terrain.has("height") && terrain.number("height", 0.0) != ground.height) {
    terrain.fail("height", "must equal the table's highest point, " + std::to_string(ground.height) + " m, or be left out");
  }
}

void read_terrain(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader terrain = reader.section("terrain");
  if (reader.document.contains("terrain")) {
    scene.terrain.enabled = true;
    read_terrain_shape(terrain, scene);
    scene.terrain.crest = terrain.number("crest", 0.5 * scene.size[0]);
    if (scene.terrain.crest < 0 || scene.terrain.crest > scene.size[0]) terrain.fail("crest", "must lie in [0, domain.size x]");
    scene.terrain.period = scene.size[0];
    if (!scene.stratified()) terrain.fail("height", "terrain needs initial.stratification = \"isothermal\" or \"sounding\"");
    if (dim != 2 || !scene.periodic[0] || scene.periodic[1]) terrain.fail("height", "terrain needs a 2D scene, periodic in x, walled in z");
    const std::string shape_key = scene.terrain.shape == TerrainShape::table ? "profile" : "height";
    if (scene.terrain.height > 0.5 * scene.spacing * scene.wall_layers) {
      terrain.fail(shape_key, "must stay below half the wall-layer depth (domain.wall_layers x particles.spacing / 2)");
    }
    // The layers under the ground follow h(x) vertically, so across a slope
    // s they are thinner by cos = 1/sqrt(1 + s^2). The first layer the
    // ground lacks, L + 1/2 spacings down, is then (L + 1/2) cos + 1/2
    // spacings from a gas particle half a spacing above the ground; it must
    // stay beyond 0.9 of the support, where the kernel has fallen below
    // 5e-4 of its peak (Wendland C2), or the gas there sees a truncated
    // kernel. A geometric requirement, not a measured stability limit.
    const double slope = steepest_slope(scene.terrain);
    const double across = scene.wall_layers + 0.5;
    const double reach = across / std::sqrt(1.0 + slope * slope) + 0.5;
    if (reach < 0.9 * scene.support_factor) {
      std::ostringstream text;
      text << "the steepest slope, " << slope << ", leaves the first missing wall layer " << reach
           << " spacings from the gas, inside 0.9 of the kernel support (" << 0.9 * scene.support_factor
           << "): add domain.wall_layers or lower the slope";
      terrain.fail(shape_key, text.str());
    }
  }
  terrain.reject_unknown_keys();
}

// [flow]: a uniform U (flow.velocity), or U(z) from the sounding's wind
// column; the same requirements for both.
void read_flow(const SceneDocument& reader, Scene& scene) {
  SectionReader flow = reader.section("flow");
  if (scene.sounding.has_wind() && flow.has("velocity")) {
    flow.fail("velocity", "the sounding's wind column gives U(z): leave flow.velocity out");
  }
  scene.flow_velocity = flow.number("velocity", defaults().flow_velocity);
  if (scene.has_flow()) {
    // The wind column's errors name the sounding's levels.
    auto refuse = [&](const std::string& message) {
      if (scene.sounding.has_wind()) reader.section("sounding").fail("levels", message);
      flow.fail("velocity", message);
    };
    if (!scene.stratified() || !scene.periodic[0]) {
      refuse("a background flow needs a stratified atmosphere (initial.stratification) and a periodic x axis");
    }
    if (scene.integrator != IntegratorType::leapfrog) {
      refuse("conveyed walls are placed at whole steps: use time.integrator = \"leapfrog\"");
    }
    if (scene.density_method == DensityMethod::continuity) {
      refuse("conveyed walls carry no momentum, so the continuity density cannot see them: use sph.density = \"summation\"");
    }
    double fastest = std::fabs(scene.flow_velocity);
    for (double u : scene.sounding.wind) fastest = std::max(fastest, std::fabs(u));
    if (fastest > 0.5 * scene.lattice.max_speed) refuse("must stay below half of lattice.max_speed");
  }
  scene.flow_ramp_time = flow.number("ramp_time", defaults().flow_ramp_time);
  if (!(scene.flow_ramp_time >= 0) || !std::isfinite(scene.flow_ramp_time)) {
    flow.fail("ramp_time", "must be a time of at least 0 s (0: the flow starts impulsively)");
  }
  if (scene.flow_ramp_time > 0 && !scene.has_flow()) {
    flow.fail("ramp_time", "ramps the background flow: give flow.velocity or a sounding's wind column");
  }
  flow.reject_unknown_keys();
}

// [sponge].
void read_sponge(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  SectionReader sponge = reader.section("sponge");
  if (reader.document.contains("sponge")) {
    scene.sponge.enabled = true;
    scene.sponge.top = scene.size[dim - 1];
    scene.sponge.bottom = sponge.number("bottom", 0.75 * scene.sponge.top);
    if (!(scene.sponge.bottom >= 0 && scene.sponge.bottom < scene.sponge.top)) {
      sponge.fail("bottom", "must lie in [0, domain height)");
    }
    scene.sponge.rate = sponge.number("rate", 0.005);  // least reflective for the T-REX ridge (docs/mountain-waves.md)
    check_positive(sponge, "rate", scene.sponge.rate);
    if (scene.sponge.rate * scene.time_step() >= 1.0) sponge.fail("rate", "rate x dt must stay below 1");
    if (!scene.stratified()) sponge.fail("rate", "a sponge needs initial.stratification = \"isothermal\" or \"sounding\"");
    scene.sponge.reversible = sponge.boolean("reversible", true);
  }
  sponge.reject_unknown_keys();
}

// [lateral_zones].
void read_lateral_zones(const SceneDocument& reader, Scene& scene) {
  SectionReader zones = reader.section("lateral_zones");
  if (reader.document.contains("lateral_zones")) {
    LateralZones& lateral = scene.lateral_zones;
    lateral.enabled = true;
    lateral.length = scene.size[0];
    if (!scene.periodic[0]) zones.fail("width", "lateral zones need a periodic x axis (domain.periodic)");
    lateral.width = zones.number("width", 0.1 * lateral.length);
    if (!(lateral.width > 0 && lateral.width < 0.25 * lateral.length)) {
      zones.fail("width", "must lie in (0, a quarter of domain.size along x)");
    }
    if (scene.terrain.enabled && lateral.distance_to_end(std::fmod(scene.terrain.crest, lateral.length)) <
                                     lateral.width + 2.0 * scene.terrain.half_width) {
      zones.fail("width", "the zones reach within two terrain half widths of the crest");
    }
    lateral.rate = zones.number("rate", 0.005);
    check_positive(zones, "rate", lateral.rate);
    if (lateral.rate * scene.time_step() >= 1.0) zones.fail("rate", "rate x dt must stay below 1");
    lateral.reversible = zones.boolean("reversible", true);
    if (scene.sponge.enabled && lateral.reversible != scene.sponge.reversible) {
      zones.fail("reversible", "must equal sponge.reversible: the sponge and the zones are one damping");
    }
  }
  zones.reject_unknown_keys();
}

// [output].
void read_output(const SceneDocument& reader, Scene& scene) {
  SectionReader output = reader.section("output");
  scene.output_enabled = output.boolean("enabled", defaults().output_enabled);
  scene.output_directory = output.text("directory", defaults().output_directory);
  scene.output_every_steps = output.integer("every_steps", defaults().output_every_steps);
  if (scene.output_every_steps < 0) output.fail("every_steps", "must not be negative");
  scene.output_every_time = output.number("every_time", defaults().output_every_time);
  if (scene.output_every_time < 0) output.fail("every_time", "must not be negative");
  scene.picture_field = output.text("picture", defaults().picture_field);
  if (!is_picture_field(scene.picture_field)) {
    output.fail("picture", "unknown field '" + scene.picture_field + "' (" + picture_fields() + ")");
  }
  output.reject_unknown_keys();
}

// [[fluid]] blocks, each inside the domain.
void read_fluid_blocks(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  // [[fluid]] blocks, each inside the domain.
  const toml::node* fluid_node = reader.document.get("fluid");
  const toml::array* blocks = fluid_node ? fluid_node->as_array() : nullptr;
  if (!fluid_node) throw InputError(reader.source + ": fluid: no [[fluid]] block; a scene needs at least one");
  if (!blocks || !blocks->is_array_of_tables()) {
    throw InputError(node_location(*fluid_node, reader.source) + ": fluid: must be blocks written [[fluid]]");
  }
  for (size_t i = 0; i < blocks->size(); ++i) {
    SectionReader block(blocks->get(i)->as_table(), "fluid[" + std::to_string(i) + "]", reader.source);
    FluidBlock fluid;
    fluid.lower = block.vector("lower", {0, 0, 0}, dim);
    fluid.upper = block.vector("upper", scene.size, dim);
    for (int axis = 0; axis < dim; ++axis) {
      if (!(fluid.upper[axis] > fluid.lower[axis])) block.fail("upper", "must exceed lower on every axis");
      if (fluid.lower[axis] < 0) block.fail("lower", "lies outside the domain [0, size]");
      if (fluid.upper[axis] > scene.size[axis] * (1 + 1e-12)) {
        block.fail("upper", "lies outside the domain: the box (domain.size) is smaller than its fluid");
      }
      if (fluid.upper[axis] - fluid.lower[axis] < scene.spacing) block.fail("upper", "block thinner than one particle spacing");
    }
    block.reject_unknown_keys();
    scene.fluid.push_back(fluid);
  }
}

// Requirements across sections, checked once every section is read.
void check_across_sections(const SceneDocument& reader, Scene& scene) {
  const int dim = scene.dimension;
  // A particle half a spacing inside a wall sees layers out to support - 1
  // spacings; fewer layers truncate its kernel and its density sum.
  const int layers_needed = static_cast<int>(std::ceil(scene.support_factor - 1e-9)) - 1;
  if (scene.has_walls() && scene.wall_layers < layers_needed) {
    std::ostringstream text;
    text << "must be at least " << layers_needed << " for a kernel support of " << scene.support_factor
         << " spacings (got " << scene.wall_layers << ")";
    reader.section("domain").fail("wall_layers", text.str());
  }
  for (int axis = 0; axis < dim; ++axis) {
    if (scene.periodic[axis] && scene.size[axis] < 3.0 * scene.support_radius()) {
      reader.section("domain").fail("size", "a periodic extent must be at least 3 kernel supports (" +
                              std::to_string(3.0 * scene.support_radius()) + " m)");
    }
  }
  if (scene.check_stability && scene.time_step() > scene.stability_limit()) {
    std::ostringstream text;
    text << "dt = " << scene.time_step() << " s is above the stability estimate " << scene.stability_limit() << " s ("
         << stable_courant(scene.integrator) << " R / c for " << integrator_name(scene.integrator)
         << "); lower it, or set time.check_stability = false to run anyway";
    reader.section("time").fail(scene.dt > 0 ? "dt" : "courant", text.str());
  }
  if (scene.lattice.position_resolution > 0.01 * scene.spacing) {
    reader.section("lattice").fail("position_resolution", "must be finer than 1% of the particle spacing");
  }
  if (scene.viscosity > 0) {
    SectionReader sph = reader.section("sph");
    if (dim != 2) sph.fail("viscosity", "the reversible viscosity is implemented for 2D scenes only");
    if (!scene.lattice.width_automatic && is_floating(scene.lattice.width)) {
      sph.fail("viscosity", "needs a lattice width: the floating references have no bits to keep");
    }
    if (scene.sponge.enabled || scene.lateral_zones.enabled) {
      sph.fail("viscosity", "cannot be combined with a sponge or lateral zones");
    }
    if (scene.viscosity * scene.signal_speed() * scene.time_step() / scene.support_radius() >= 0.5) {
      sph.fail("viscosity", "alpha c dt / R must stay below 0.5");
    }
  }
  if (scene.particle_scale_damping > 0) {
    SectionReader sph = reader.section("sph");
    const char* key = "particle_scale_damping";
    if (dim != 2) sph.fail(key, "the particle-scale damping is implemented for 2D scenes only");
    if (!scene.lattice.width_automatic && is_floating(scene.lattice.width)) {
      sph.fail(key, "needs a lattice width: the floating references have no bits to keep");
    }
    if (scene.viscosity > 0) sph.fail(key, "cannot be combined with sph.viscosity");
    if ((scene.sponge.enabled && !scene.sponge.reversible) || (scene.lateral_zones.enabled && !scene.lateral_zones.reversible)) {
      sph.fail(key, "needs the reversible sponge and zones (their buffers hold its bits too)");
    }
    if (scene.particle_scale_radius > scene.support_factor) {
      sph.fail("particle_scale_radius", "must not exceed kernel.support: the fit reads the neighbouring cells only");
    }
    if (scene.particle_scale_damping * static_cast<double>(scene.particle_scale_interval) * scene.time_step() >= 0.5) {
      sph.fail(key, "rate * particle_scale_interval * dt must stay below 0.5");
    }
  }
}

Scene read_scene(const toml::table& document, const std::string& source) {
  const SceneDocument reader{document, source};
  check_sections(reader);
  Scene scene;
  read_scene_section(reader, scene);
  read_domain(reader, scene);
  read_particles(reader, scene);
  read_kernel(reader, scene);
  read_sph(reader, scene);
  read_material(reader, scene);
  read_gravity(reader, scene);
  read_lattice(reader, scene);
  read_time(reader, scene);
  read_initial(reader, scene);
  read_sounding(reader, scene);
  read_wave_mode(reader, scene);
  read_terrain(reader, scene);
  read_flow(reader, scene);
  read_sponge(reader, scene);
  read_lateral_zones(reader, scene);
  read_output(reader, scene);
  read_fluid_blocks(reader, scene);
  check_across_sections(reader, scene);
  return scene;
}

std::string too_long_reason(std::uintmax_t bytes) {
  return "the scene holds " + std::to_string(bytes) + " bytes; at most " + std::to_string(max_scene_bytes) +
         " are read (snapshots keep the scene text whole)";
}
std::string too_long(const std::string& source, std::uintmax_t bytes) { return source + ": " + too_long_reason(bytes); }

} // namespace

namespace {

// The TOML document of a scene text; a syntax error names the file and line.
toml::table parse_document(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& error) {
    throw InputError(source_name + ":" + std::to_string(error.source().begin.line) + ": " +
                     std::string(error.description()));
  }
}

// The text of a scene file; "" with `error` (what went wrong, without the
// path) set when it cannot be read.
std::string read_text_file(const std::string& path, std::string& error) {
  std::error_code code;
  if (std::filesystem::is_directory(path, code)) {
    error = "is a folder, not a scene file";
    return "";
  }
  const auto bytes = std::filesystem::file_size(path, code);
  if (!code && bytes > max_scene_bytes) {
    error = too_long_reason(bytes);
    return "";
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    error = "cannot open the scene file";
    return "";
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) error = "cannot read the scene file";
  return buffer.str();
}

// `top` over `base`, key by key within each section; a [[fluid]] list (or
// anything that is not a section) replaces the base's whole.
void merge_over(toml::table& base, toml::table& top) {
  for (auto&& [key, node] : top) {
    toml::node* below = base.get(key);
    if (below && below->is_table() && node.is_table()) {
      toml::table& section = *below->as_table();
      if (key == "time") {
        for (auto&& [inner_key, value] : *node.as_table()) replace_run_length(section, std::string(inner_key.str()));
      }
      for (auto&& [inner_key, value] : *node.as_table()) section.insert_or_assign(inner_key, std::move(value));
    } else {
      base.insert_or_assign(key, std::move(node));
    }
  }
}

// A table read from a CSV file into the scene text: [section] `file_key`
// names a file of `fewest` to `most` numbers a line (a header line and lines
// starting with '#' are skipped), relative to the scene file's folder; its
// rows replace the key with `rows_key`, so that the scene text holds the
// table (snapshots keep it; a restart needs no other file). `columns`
// describes a line for the errors. Returns whether it read one.
bool resolve_csv_table(toml::table& document, const std::string& source_name, const std::string& section,
                       const std::string& file_key, const std::string& rows_key, std::size_t fewest, std::size_t most,
                       const std::string& columns) {
  toml::table* table = document[section].as_table();
  const toml::node* node = table ? table->get(file_key) : nullptr;
  if (!node) return false;
  const std::string key = section + "." + file_key;
  const std::string where = node_location(*node, source_name) + ": " + key + ": ";
  if (!node->is_string()) throw InputError(where + "must be a string: the path of a CSV file of " + columns + " lines");
  if (table->contains(rows_key)) throw InputError(where + "give " + key + " or " + section + "." + rows_key + ", not both");
  const std::string path = (std::filesystem::path(source_name).parent_path() / node->as_string()->get()).lexically_normal().string();
  std::error_code code;
  if (std::filesystem::file_size(path, code) > max_scene_bytes || code) {
    throw InputError(where + path + (code ? ": cannot read the file" : ": larger than a scene may be"));
  }
  std::ifstream file(path);
  if (!file) throw InputError(where + path + ": cannot open the file");
  toml::array rows;
  int number = 0;
  bool header_allowed = true;
  std::size_t width = 0;
  for (std::string line; std::getline(file, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<double> values;
    bool numbers = true;
    for (std::string field; fields >> field;) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      numbers &= end != field.c_str() && *end == '\0';
      values.push_back(value);
    }
    const std::string at = path + ":" + std::to_string(number) + ": " + key + ": ";
    if (!numbers || values.size() < fewest || values.size() > most) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      throw InputError(at + "expected " + columns);
    }
    header_allowed = false;
    if (width != 0 && values.size() != width) throw InputError(at + "every line needs the columns of the first");
    width = values.size();
    toml::array row;
    for (double value : values) {
      if (!std::isfinite(value)) throw InputError(at + "not a finite number");
      row.push_back(value);
    }
    rows.push_back(std::move(row));
  }
  table->erase(file_key);
  table->insert_or_assign(rows_key, std::move(rows));
  return true;
}

// The CSV tables of one scene file, read before it is merged with its base
// or the scene over it, so that each path is relative to the file that
// names it and a scene's table replaces its base's rows. Returns the tables
// read ("terrain.table", "sounding.table").
std::vector<std::string> resolve_tables(toml::table& document, const std::string& source_name) {
  std::vector<std::string> read;
  if (resolve_csv_table(document, source_name, "terrain", "table", "profile", 2, 2, "two numbers, x and h in m")) {
    read.push_back("terrain.table read into terrain.profile");
  }
  if (resolve_csv_table(document, source_name, "sounding", "table", "levels", 2, 3,
                        "two or three numbers, z in m, T or theta in K, U in m/s")) {
    read.push_back("sounding.table read into sounding.levels");
  }
  return read;
}

std::string file_identity(const std::string& path) {
  std::error_code error;
  const auto canonical = std::filesystem::weakly_canonical(path, error);
  return error ? std::filesystem::path(path).lexically_normal().string() : canonical.string();
}

// [scene] base: the scene this one builds on, a path relative to this
// file's folder. The base (and its own base, first) is read, then this
// document's keys override its keys. `chain`: the files being read, to
// refuse a cycle; `bases`: the files read, outermost last.
void resolve_base(toml::table& document, const std::string& source_name, std::vector<std::string>& chain,
                  std::vector<std::string>& bases, std::vector<std::string>& tables) {
  toml::table* about = document["scene"].as_table();
  const toml::node* node = about ? about->get("base") : nullptr;
  if (!node) return;
  const std::string where = node_location(*node, source_name) + ": scene.base: ";
  if (!node->is_string()) throw InputError(where + "must be a string: the path of a scene file, relative to this one");
  const std::string name = node->as_string()->get();
  const std::string path = (std::filesystem::path(source_name).parent_path() / name).lexically_normal().string();
  const std::string identity = file_identity(path);
  if (std::find(chain.begin(), chain.end(), identity) != chain.end()) {
    std::string cycle;
    for (const auto& file : chain) cycle += file + " -> ";
    throw InputError(where + "'" + name + "' is already being read: a cycle (" + cycle + identity + ")");
  }
  std::string error;
  const std::string text = read_text_file(path, error);
  if (!error.empty()) throw InputError(where + path + ": " + error);
  toml::table base = parse_document(text, path);
  for (const auto& table : resolve_tables(base, path)) tables.push_back(table + " (" + path + ")");
  chain.push_back(identity);
  resolve_base(base, path, chain, bases, tables);
  chain.pop_back();
  bases.push_back(path);
  about->erase("base");
  merge_over(base, document);
  document = std::move(base);
}

} // namespace

namespace {

// The document of a scene text, its base scenes resolved; `resolved`
// receives the text snapshots store (the text itself when there is no base).
toml::table resolved_document(const std::string& text, const std::string& source_name, std::string& resolved) {
  if (text.size() > max_scene_bytes) throw InputError(too_long(source_name, text.size()));
  toml::table document = parse_document(text, source_name);
  if (document.empty()) {
    throw InputError(source_name + ": the scene is empty (no section, no key): a scene needs at least one [[fluid]] block");
  }
  std::vector<std::string> chain{file_identity(source_name)}, bases;
  std::vector<std::string> tables = resolve_tables(document, source_name);
  resolve_base(document, source_name, chain, bases, tables);
  const bool table_read = !tables.empty();
  // A scene with bases or a terrain table is kept as one resolved text
  // (what snapshots store), so a restart needs none of the files.
  resolved = text;
  if (!bases.empty() || table_read) {
    std::ostringstream out;
    out << "# " << source_name << " resolved";
    if (!bases.empty()) out << " over its base scenes:";
    for (auto base = bases.rbegin(); base != bases.rend(); ++base) out << ' ' << *base;
    for (std::size_t i = 0; i < tables.size(); ++i) out << (bases.empty() && i == 0 ? "" : ";") << " " << tables[i];
    out << "\n" << toml::toml_formatter(document) << "\n";
    resolved = out.str();
    if (resolved.size() > max_scene_bytes) throw InputError(too_long(source_name, resolved.size()));
  }
  return document;
}

// The document without the keys that decide nothing of the trajectory:
// names, what a run writes, how long it runs and when it gives up.
std::string canonical_form(const toml::table& document) {
  toml::table trajectory = document;
  trajectory.erase("output");
  if (toml::table* about = trajectory["scene"].as_table()) {
    about->erase("name");
    about->erase("description");
    if (about->empty()) trajectory.erase("scene");
  }
  if (toml::table* time = trajectory["time"].as_table()) {
    for (const char* key : {"steps", "until", "check_stability", "energy_tolerance", "energy_check_every"}) time->erase(key);
  }
  std::ostringstream out;
  out << toml::toml_formatter(trajectory);
  return out.str();
}

} // namespace

std::string canonical_scene_text(const std::string& text, const std::string& source_name,
                                 const std::vector<std::string>& overrides) {
  std::string resolved;
  toml::table document = resolved_document(text, source_name, resolved);
  for (const auto& assignment : overrides) apply_override(document, assignment);
  return canonical_form(document);
}

Scene parse_scene_text(const std::string& text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
  std::string resolved;
  toml::table document = resolved_document(text, source_name, resolved);
  for (const auto& assignment : overrides) apply_override(document, assignment);
  Scene scene = read_scene(document, source_name);
  scene.source_path = source_name;
  scene.source_text = resolved;
  scene.overrides = overrides;
  scene.canonical_text = canonical_form(document);
  return scene;
}

Scene parse_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::string error;
  const std::string text = read_text_file(path, error);
  if (!error.empty()) throw InputError(path + ": " + error);
  return parse_scene_text(text, path, overrides);
}

} // namespace revsph
