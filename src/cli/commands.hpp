// The revsph subcommands. Each returns the process exit code:
// 0 success, 1 roundtrip not exact or states differ, 2 bad input, 3 run
// failed, 130/143 interrupted by SIGINT/SIGTERM (a checkpoint was written).
#pragma once

#include <string>
#include <vector>

namespace revsph::cli {

// The exit codes.
constexpr int exit_not_exact = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_run_failed = 3;

// The ranges the command line accepts.
constexpr int max_threads = 1024;
constexpr long long max_steps = 1000000000000000LL; // 10^15
constexpr double max_until = 1e15;                  // s

struct CommonOptions {
  std::string case_path; // empty: scene_text, or the embedded default scene
  std::string scene_text; // a scene as TOML text (the Python module's), used when case_path is empty
  std::vector<std::string> overrides;
  int threads = 0; // 0: OpenMP's default
  bool json = false;
  std::string out;      // output folder; empty: the scene's or revsph-output/<case>
  bool no_output = false;
  std::string restart;  // snapshot to continue from
};

struct RunOptions {
  long long steps = -1;  // -1: the scene's [time] steps
  double until = -1.0;   // s; -1: not given
};

// Ranks other than 0 print nothing: their stdout and stderr go to
// /dev/null. An error only this rank met still reaches the terminal.
void mute_this_rank();

int command_run(const CommonOptions& common, const RunOptions& run);
int command_roundtrip(const CommonOptions& common, const RunOptions& run);
int command_info(const CommonOptions& common);
int command_diff(const std::string& first, const std::string& second, bool json);
// The canonical runs against the golden hashes compiled in; exit 0 only if
// every one gives its recorded bits. `cases_directory` "" is the source tree's.
int command_verify(const std::string& cases_directory, int threads, bool json);

} // namespace revsph::cli
