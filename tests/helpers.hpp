// Shared test fixtures: scenes from cases/ or inline text, with overrides.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/scene.hpp"

#include <string>
#include <vector>

namespace revsph::testing {

inline Scene case_scene(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return parse_scene_file(std::string(REVSPH_CASES_DIR) + "/" + name + ".toml", overrides);
}

// A periodic ideal-gas box with jittered positions and random velocities:
// a generic "random state" for reversibility tests. 2D: 20 x 20 particles.
inline std::string random_gas_text(int dimension) {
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

inline Scene random_gas(int dimension, const std::vector<std::string>& overrides = {}) {
  return parse_scene_text(random_gas_text(dimension), "<random_gas>", overrides);
}

// Forward `steps`, flip, `steps`, flip; the comparison with the start.
inline CompareReport roundtrip(Engine& engine, long long steps) {
  engine.save_reference();
  engine.advance(steps);
  engine.flip_momenta();
  engine.advance(steps);
  engine.flip_momenta();
  return engine.compare_to_reference();
}

} // namespace revsph::testing
