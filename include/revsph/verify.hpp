// The canonical short runs whose results are pinned in tests/golden_hashes.txt
// (compiled into the program): the golden test of the suite and
// `revsph verify` run the same cases, so a build on another compiler, CPU
// or libc checks itself against the recorded bits.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/scene.hpp"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace revsph {

struct VerifyCase {
  std::string name;
  std::string what; // one line: the physics or the path it covers
  std::function<Scene()> scene;
  long long steps = 0;
  // run: `steps` forward; restart: half, export, a new engine imports the
  // state and runs the other half; roundtrip: forward, flip, back, flip
  // (the line is then that of the start, and the comparison must be exact).
  enum class Mode { run, restart, roundtrip } mode = Mode::run;
};

// Every case; scenes from `cases_directory` (the repository's cases/).
std::vector<VerifyCase> verify_cases(const std::string& cases_directory);

// One golden line: name width position_exponent momentum_exponent dt(hex)
// phase_space_hash state_hash.
std::string golden_line(const std::string& name, Engine& engine);

// Runs one case and returns its golden line. Throws RunFailure as a run
// does; a roundtrip that does not come back exactly throws std::runtime_error.
std::string run_verify_case(const VerifyCase& verify_case);

// The golden file compiled into the program, and any golden text by name.
const char* golden_hashes_text();
std::map<std::string, std::string> golden_lines(const std::string& text);

// The periodic ideal-gas box with jittered positions and random velocities
// (20 x 20 particles in 2D, 10^3 in 3D): the generic random state.
std::string random_gas_text(int dimension);

// The repository's cases/ as compiled in (the source tree's).
const char* default_cases_directory();

} // namespace revsph
