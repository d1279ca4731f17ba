// The JSON summaries the commands end with, shared with the Python
// module so that both report the same keys: the fields every summary
// carries, `info`'s, and a roundtrip's.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/json.hpp"
#include "run_context.hpp"

#include <string>
#include <vector>

namespace revsph::cli {

// Peak resident memory of the process so far, bytes.
long long peak_rss_bytes();

// Step-loop time and steps of one or more legs.
struct Timing {
  double seconds = 0;
  long long steps = 0;
  void add(const Timing& other) {
    seconds += other.seconds;
    steps += other.steps;
  }
  double particle_steps_per_second(const Engine& engine, bool fluid_only = false) const {
    const auto& info = engine.info();
    const double particles = static_cast<double>(info.fluid_particles + (fluid_only ? 0 : info.wall_particles));
    return seconds > 0 ? particles * static_cast<double>(steps) / seconds : 0.0;
  }
};

// What a roundtrip measured at its turn and at its start.
struct RoundtripRecord {
  std::vector<std::string> momentum_initial;
  EnergyReport energy_initial;
  std::string hash_initial;
  std::string hash_turn, turn_snapshot, picture;
  EnergyReport energy_turn;
  DissipationReport dissipation_turn;
  double max_speed_turn = 0;
  std::vector<std::string> momentum_final;
  EnergyReport energy_final;
};

// case, particles, threads, lattice, dt, methods, memory, reversibility and
// the dissipation buffers.
void add_common_json(JsonObject& json, const RunContext& context);

// `revsph info --json`.
JsonObject info_json(const RunContext& context);

// `revsph roundtrip --json`.
JsonObject roundtrip_json(RunContext& context, long long steps, bool backward_first, const RoundtripRecord& record,
                          const Timing& timing, const CompareReport& comparison, const std::string& end_snapshot);

} // namespace revsph::cli
