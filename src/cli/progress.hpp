// Progress of a long command on stderr: on a terminal a live line (step,
// simulated time, particle-steps/s, ETA) redrawn a few times a second;
// otherwise a plain line about every 10% of the run (none in its first two
// seconds, so short runs stay quiet).
#pragma once

#include "revsph/engine.hpp"

#include <chrono>
#include <string>

namespace revsph::cli {

class Progress {
public:
  Progress(std::string label, long long total, const Engine& engine);
  void update(long long done); // steps done of `total`
  void finish();

private:
  std::string label_;
  long long total_;
  const Engine& engine_;
  bool terminal_;
  long long next_report_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

} // namespace revsph::cli
