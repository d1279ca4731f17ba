// A run being driven by the command line: its scene (from a file, the
// embedded default, or a snapshot's own scene text), its engine, its output
// folder, and the stop signals that end it cleanly.
#pragma once

#include "commands.hpp"
#include "revsph/engine.hpp"
#include "revsph/io/output.hpp"
#include "revsph/scene.hpp"

#include <memory>

namespace revsph::cli {

struct RunContext {
  Scene scene;
  std::unique_ptr<Engine> engine;
  std::unique_ptr<RunOutput> output;
  int threads = 1;
  bool restarted = false;
  // This rank's time in MPI calls (waiting included) during the steps,
  // setup and output excluded (ranks.hpp counts all of them).
  double step_communication_seconds = 0;
};

// Throws InputError for bad input (nothing is written before the scene and
// the restart file have been read and checked).
RunContext open_run_context(const CommonOptions& common, bool with_output);

// SIGINT and SIGTERM ask the engine to stop after the current step.
void install_stop_signals(Engine& engine);
int stop_signal(); // the signal that arrived, 0 if none

// The command that continues this run from `snapshot`.
std::string resume_command(const std::string& snapshot, long long steps, const std::string& out);

} // namespace revsph::cli
