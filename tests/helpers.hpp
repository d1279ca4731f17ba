// Shared test fixtures: scenes from cases/ or inline text, with overrides.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/scene.hpp"
#include "revsph/verify.hpp" // random_gas_text

#include <doctest/doctest.h>
#include <omp.h>

#include <cstdint>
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

// A damped run taken back: flip, `steps` reversed, flip; then every bit
// is the start's (state hash `start`) and the buffers are empty again.
inline void check_comes_back(Engine& engine, long long steps, std::uint64_t start) {
  engine.flip_momenta();
  engine.advance(steps);
  engine.flip_momenta();
  const CompareReport back = engine.compare_to_reference();
  CHECK(back.exact);
  CHECK(back.buffers_differing == 0);
  CHECK(engine.state_hash() == start);
  CHECK(engine.dissipation().buffer_bits_total == 0);
}

// A scene run for 2 n steps on one thread, on two threads, and restarted on
// two threads from the state after n: the three state hashes, and that state.
struct ThreadsAndRestart {
  std::uint64_t one = 0, two = 0, restarted = 0;
  StateRecord middle;
};
inline ThreadsAndRestart threads_and_restart(const Scene& scene, long long n) {
  ThreadsAndRestart result;
  omp_set_num_threads(1);
  auto one = make_engine(scene);
  one->advance(2 * n);
  result.one = one->state_hash();
  omp_set_num_threads(2);
  auto two = make_engine(scene);
  two->advance(n);
  result.middle = two->export_state();
  two->advance(n);
  result.two = two->state_hash();
  auto restarted = make_engine(scene, EngineStart::restart);
  restarted->import_state(result.middle);
  restarted->advance(n);
  result.restarted = restarted->state_hash();
  omp_set_num_threads(1);
  return result;
}

} // namespace revsph::testing
