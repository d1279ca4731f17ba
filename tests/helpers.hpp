// Shared test fixtures: scenes from cases/ or inline text, with overrides.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/scene.hpp"
#include "revsph/verify.hpp" // random_gas_text

#include <string>
#include <vector>

namespace revsph::testing {

inline Scene case_scene(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return parse_scene_file(std::string(REVSPH_CASES_DIR) + "/" + name + ".toml", overrides);
}

// A periodic ideal-gas box with jittered positions and random velocities:
// a generic "random state" for reversibility tests. 2D: 20 x 20 particles.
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
