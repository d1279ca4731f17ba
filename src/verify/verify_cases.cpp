#include "revsph/verify.hpp"
#include "revsph/scene.hpp"
#include "revsph/state_hash.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace revsph {

namespace {

Scene case_scene(const std::string& directory, const std::string& name, const std::vector<std::string>& overrides = {}) {
  return parse_scene_file(directory + "/" + name + ".toml", overrides);
}

Scene random_gas(int dimension, const std::vector<std::string>& overrides) {
  return parse_scene_text(random_gas_text(dimension), "<random_gas>", overrides);
}

// A small T-REX channel (of trex_baseline, or of another channel scene such
// as trex_sounding): density matching, relaxation, impulsive flow, conveyed
// walls over the ridge, and the sponge above 19 km.
Scene trex_proxy(const std::string& directory, const std::vector<std::string>& extra = {},
                 const std::string& scene = "trex_baseline") {
  std::vector<std::string> overrides = {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                        "particles.spacing=1000.0",      "initial.relaxation_steps=50",
                                        "initial.density_matching_sweeps=20"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return case_scene(directory, scene, overrides);
}

std::string hex_double(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

} // namespace

std::string random_gas_text(int dimension) {
  std::string size = dimension == 2 ? "[0.2, 0.2]" : "[0.1, 0.1, 0.1]";
  std::string periodic = dimension == 2 ? "[true, true]" : "[true, true, true]";
  return "[scene]\nname = \"random_gas\"\ndimension = " + std::to_string(dimension) +
         "\n[domain]\nsize = " + size + "\nperiodic = " + periodic +
         "\n[particles]\nspacing = 0.01\n[kernel]\nsupport = 3.0\n"
         "[material]\neos = \"ideal_gas\"\ndensity = 1.0\npressure = 1.0e5\ngamma = 1.4\n"
         "[lattice]\nposition_resolution = 1e-6\nvelocity_resolution = 1e-3\nmax_speed = 500.0\n"
         "[time]\ncourant = 0.3\nsteps = 50\n"
         "[initial]\nvelocity = \"random\"\namplitude = 50.0\njitter = 0.3\nseed = 7\n"
         "[[fluid]]\n";
}

std::vector<VerifyCase> verify_cases(const std::string& directory) {
  using Mode = VerifyCase::Mode;
  std::vector<VerifyCase> cases;
  const auto scene_case = [&](std::string name, std::string what, std::string file, std::vector<std::string> overrides,
                              long long steps, Mode mode = Mode::run) {
    cases.push_back({std::move(name), std::move(what),
                     [=] { return case_scene(directory, file, overrides); }, steps, mode});
  };
  scene_case("dam_break_coarse", "liquid, walls, gravity, leapfrog, summation density", "dam_break_coarse", {}, 200);
  for (int dimension : {2, 3}) {
    for (const char* width : {"int32", "int64", "int128", "checked128"}) {
      const std::string name = "random_gas_" + std::to_string(dimension) + "d_" + width;
      cases.push_back({name, "ideal gas (pow), periodic, random state, " + std::string(width),
                       [=] { return random_gas(dimension, {std::string("lattice.width=") + width}); },
                       dimension == 2 ? 30 : 10});
    }
  }
  scene_case("dam_break_coarse_continuity", "continuity density", "dam_break_coarse", {"sph.density=continuity"}, 100);
  scene_case("dam_break_coarse_yoshida4", "yoshida4 integrator", "dam_break_coarse", {"time.integrator=yoshida4"}, 50);
  scene_case("dam_break_coarse_kahan_li6", "kahan_li6 integrator", "dam_break_coarse", {"time.integrator=kahan_li6"}, 30);
  scene_case("acoustic_box", "standing sound wave", "acoustic_box", {}, 50);
  const auto trex_case = [&](std::string name, std::string what, std::vector<std::string> extra, long long steps,
                             Mode mode = Mode::run, std::string scene = "trex_baseline") {
    cases.push_back(
        {std::move(name), std::move(what), [=] { return trex_proxy(directory, extra, scene); }, steps, mode});
  };
  trex_case("trex_proxy", "atmosphere: matching, relaxation, flow, conveyed walls, buffered sponge (exp, sin)", {}, 50);
  trex_case("trex_proxy_irreversible_sponge", "the sponge that discards its bits", {"sponge.reversible=false"}, 50);
  scene_case("gravity_wave_mode_proxy", "wave mode", "gravity_wave_modes",
             {"particles.spacing=1000.0", "initial.relaxation_steps=20", "initial.density_matching_sweeps=10"}, 40);
  trex_case("trex_proxy_restart", "restart in the middle: the uninterrupted run's bits", {}, 50, Mode::restart);
  trex_case("trex_proxy_lateral_zones", "lateral relaxation zones (buffered)", {"lateral_zones.width=8000.0"}, 50);
  trex_case("trex_proxy_ripples", "ripples on a Gaussian hill (terrain shape)",
            {"terrain.shape=\"ripples\"", "terrain.ripple_wavelength=4000.0"}, 30);
  trex_case("trex_proxy_table", "a tabulated terrain profile",
            {"terrain.shape=\"table\"", "terrain.profile=[[0.0,0.0],[20000.0,10.0],[30000.0,100.0],[45000.0,30.0],[60000.0,0.0]]"},
            30);
  trex_case("trex_proxy_particle_scale", "reversible particle-scale damping, quadratic fit (buffered)",
            {"sph.particle_scale_damping=0.01", "sph.particle_scale_interval=2"}, 40);
  trex_case("trex_proxy_particle_scale_quartic", "reversible particle-scale damping, quartic fit (buffered)",
            {"sph.particle_scale_damping=0.01", "sph.particle_scale_interval=2", "sph.particle_scale_order=4"}, 40);
  trex_case("trex_proxy_flow_ramp", "a gradual flow start, ending within the run", {"flow.ramp_time=40.0"}, 40);
  trex_case("trex_sounding_proxy", "a sounding: tropopause, sheared wind, walls at the ground wind", {}, 40,
            Mode::run, "trex_sounding");
  scene_case("dam_break_coarse_viscous_roundtrip", "buffered pair viscosity, forward and back", "dam_break_coarse",
             {"sph.viscosity=0.5"}, 100, Mode::roundtrip);
  scene_case("taylor_green", "periodic vortex (sin, cos at setup)", "taylor_green", {}, 40);
  scene_case("still_water", "hydrostatic liquid at rest", "still_water", {}, 40);
  scene_case("atmosphere_rest_proxy", "isothermal atmosphere at rest, no terrain", "atmosphere_rest",
             {"initial.relaxation_steps=30", "initial.density_matching_sweeps=10"}, 30);
  scene_case("perturbed_box_proxy", "perturbed ideal-gas box", "perturbed_box", {"domain.size=[0.32,0.32]"}, 20);
  return cases;
}

std::string golden_line(const std::string& name, Engine& engine) {
  const EngineInfo& info = engine.info();
  std::ostringstream line;
  line << name << ' ' << width_name(info.lattice.width) << ' ' << info.lattice.quanta.position_exponent << ' '
       << info.lattice.quanta.momentum_exponent << ' ' << hex_double(info.dt) << ' ' << hex64(engine.phase_space_hash())
       << ' ' << hex64(engine.state_hash());
  return line.str();
}

std::string run_verify_case(const VerifyCase& verify_case) {
  using Mode = VerifyCase::Mode;
  const Scene scene = verify_case.scene();
  auto engine = make_engine(scene);
  if (verify_case.mode == Mode::restart) {
    engine->advance(verify_case.steps / 2);
    const StateRecord record = engine->export_state();
    engine = make_engine(scene, EngineStart::restart);
    engine->import_state(record);
    engine->advance(verify_case.steps - verify_case.steps / 2);
  } else if (verify_case.mode == Mode::roundtrip) {
    engine->save_reference();
    engine->advance(verify_case.steps);
    engine->flip_momenta();
    engine->advance(verify_case.steps);
    engine->flip_momenta();
    if (!engine->compare_to_reference().exact) throw std::runtime_error(verify_case.name + ": the roundtrip did not come back exactly");
  } else {
    engine->advance(verify_case.steps);
  }
  return golden_line(verify_case.name, *engine);
}

std::map<std::string, std::string> golden_lines(const std::string& text) {
  std::map<std::string, std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    if (line.empty() || line[0] == '#') continue;
    lines[line.substr(0, line.find(' '))] = line;
  }
  return lines;
}

} // namespace revsph
