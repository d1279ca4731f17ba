// The revsph subcommands. Each returns the process exit code:
// 0 success, 1 roundtrip not exact, 2 bad input, 3 run failed.
#pragma once

#include <string>
#include <vector>

namespace revsph::cli {

struct CommonOptions {
  std::string case_path; // empty: the embedded default scene
  std::vector<std::string> overrides;
  int threads = 0; // 0: OpenMP's default
  bool json = false;
};

struct RunOptions {
  long long steps = -1;  // -1: the scene's [time] steps
  double until = -1.0;   // s; -1: not given
};

int command_run(const CommonOptions& common, const RunOptions& run);
int command_roundtrip(const CommonOptions& common, const RunOptions& run);
int command_info(const CommonOptions& common);

} // namespace revsph::cli
