// A run that cannot go on: the cause, the step, the particle, the quantity.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace revsph {

struct FailureSlot;
namespace ranks {
// ranks.hpp: while the state is split, every rank's failures are agreed
// before any rank raises one.
bool state_split();
void agree_on_failure(FailureSlot& failure);
} // namespace ranks

struct RunFailure : std::runtime_error {
  std::string cause;
  long long step;
  std::int64_t particle_id;
  RunFailure(std::string cause_text, long long step_number, std::int64_t particle)
      : std::runtime_error(cause_text + " at step " + std::to_string(step_number) + ", particle " +
                           std::to_string(particle)),
        cause(std::move(cause_text)), step(step_number), particle_id(particle) {}
};

// Collects the first failure seen inside a parallel loop. The particle with
// the smallest id wins, so the report does not depend on thread timing.
struct FailureSlot {
  bool failed = false;
  std::int64_t particle_id = 0;
  std::string cause;
  void record(std::int64_t particle, const char* what) {
#pragma omp critical(revsph_failure)
    {
      if (!failed || particle < particle_id) {
        failed = true;
        particle_id = particle;
        cause = what;
      }
    }
  }
  // Collective while the state is split between ranks (every rank calls it
  // at the same point of the step): the failure is the one of all ranks.
  void raise_if_failed(long long step) {
    if (ranks::state_split()) ranks::agree_on_failure(*this);
    if (failed) {
      failed = false;
      throw RunFailure(cause, step, particle_id);
    }
  }
};

} // namespace revsph
