#include "summaries.hpp"

#include "revsph/io/snapshot.hpp" // hex64
#include "revsph/names.hpp"
#include "revsph/ranks.hpp"

#include <algorithm>

#include <sys/resource.h>

namespace revsph::cli {

long long peak_rss_bytes() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024;
}

namespace {

// Every rank's share of the pair loop at the last sort (`candidates`: each
// rank's candidate pairs, gathered), and the time it spent communicating,
// in all and during the steps; a collective call (every rank builds the summary).
void add_rank_json(JsonObject& json, const RunContext& context, const std::vector<std::int64_t>& candidates) {
  const Engine& engine = *context.engine;
  const std::vector<std::int64_t> particles = ranks::gather_all(engine.rank_load().particles);
  const double communication = ranks::largest(ranks::communication_seconds());
  const double step_communication = ranks::largest(context.step_communication_seconds);
  const double memory = ranks::largest(static_cast<double>(peak_rss_bytes()));
  const double least_memory = -ranks::largest(-static_cast<double>(peak_rss_bytes()));
  std::int64_t migrations[2] = {engine.rank_load().migrated, engine.rank_load().migrated_across_seam};
  ranks::sum(migrations, 2);
  json.add("rank_layout", engine.info().rank_layout)
      .add("peak_rss_bytes_max", static_cast<long long>(memory))
      .add("peak_rss_bytes_min", static_cast<long long>(least_memory))
      .add("rank_migrations", static_cast<long long>(migrations[0]))
      .add("rank_migrations_across_seam", static_cast<long long>(migrations[1]))
      .add("rank_particles_min", static_cast<long long>(*std::min_element(particles.begin(), particles.end())))
      .add("rank_particles_max", static_cast<long long>(*std::max_element(particles.begin(), particles.end())))
      .add("rank_pair_candidates_min", static_cast<long long>(*std::min_element(candidates.begin(), candidates.end())))
      .add("rank_pair_candidates_max", static_cast<long long>(*std::max_element(candidates.begin(), candidates.end())))
      .add("communication_seconds_max", communication)
      .add("step_communication_seconds_max", step_communication);
}

} // namespace

void add_common_json(JsonObject& json, const RunContext& context) {
  const EngineInfo& info = context.engine->info();
  json.add("case", context.scene.name)
      .add("scene_file", context.scene.source_path)
      .add("particles", static_cast<long long>(info.fluid_particles + info.wall_particles))
      .add("fluid_particles", static_cast<long long>(info.fluid_particles))
      .add("wall_particles", static_cast<long long>(info.wall_particles))
      .add("threads", static_cast<long long>(context.threads))
      .add("lattice", width_name(info.lattice.width))
      .add("lattice_bits", static_cast<long long>(info.lattice.bits_available))
      .add("dt", info.dt)
      .add("integrator", integrator_name(context.scene.integrator))
      .add("kernel", kernel_name(context.scene.kernel))
      .add("support_factor", context.scene.support_factor)
      .add("density_method", density_method_name(context.scene.density_method))
      .add("energy_tolerance", context.scene.energy_tolerance)
      .add("energy_check_every", context.scene.energy_check_every)
      .add("peak_rss_bytes", peak_rss_bytes())
      .add("reversible", info.irreversible_terms.empty())
      .add("ranks", static_cast<long long>(ranks::count()));
  // The candidate pairs the loop tested at the last sort, all ranks together
  // (a collective call: every rank builds the summary).
  const std::vector<std::int64_t> candidates = ranks::gather_all(context.engine->rank_load().pair_candidates);
  long long total = 0;
  for (std::int64_t share : candidates) total += share;
  json.add("pair_candidates", total);
  if (ranks::distributed()) add_rank_json(json, context, candidates);
  const DissipationReport dissipation = context.engine->dissipation();
  if (dissipation.buffered) {
    json.add("buffer_bits_total", static_cast<long long>(dissipation.buffer_bits_total))
        .add("buffer_bits_max_particle", static_cast<long long>(dissipation.buffer_bits_max_particle))
        .add("damped_particle_steps", dissipation.damped_particle_steps);
  }
}

JsonObject info_json(const RunContext& context) {
  const EngineInfo& info = context.engine->info();
  JsonObject json;
  add_common_json(json, context);
  json.add("dimension", static_cast<long long>(context.scene.dimension))
      .add("position_quantum_exponent", static_cast<long long>(info.lattice.quanta.position_exponent))
      .add("momentum_quantum_exponent", static_cast<long long>(info.lattice.quanta.momentum_exponent))
      .add("bits_extent", static_cast<long long>(info.lattice.bits_extent))
      .add("bits_momentum", static_cast<long long>(info.lattice.bits_momentum))
      .add("bits_needed", static_cast<long long>(info.lattice.bits_needed))
      .add("bits_headroom", static_cast<long long>(info.lattice.bits_headroom))
      .add("lattice_reason", info.lattice.reason)
      .add("irreversible_terms", info.irreversible_terms);
  return json;
}

JsonObject roundtrip_json(RunContext& context, long long steps, bool backward_first, const RoundtripRecord& record,
                          const Timing& timing, const CompareReport& comparison, const std::string& end_snapshot) {
  Engine& engine = *context.engine;
  JsonObject json;
  add_common_json(json, context);
  json.add("steps", steps)
      .add("backward_first", backward_first)
      .add("state_hash", hex64(engine.state_hash()))
      .add("state_hash_turn", record.hash_turn)
      .add("phase_space_hash", hex64(engine.phase_space_hash()))
      .add("total_momentum_initial", record.momentum_initial)
      .add("total_momentum_final", record.momentum_final)
      .add("energy_initial", record.energy_initial.total())
      .add("energy_turn", record.energy_turn.total())
      .add("energy_final", record.energy_final.total())
      .add("max_speed_turn", record.max_speed_turn)
      .add("energy_change_max", engine.energy_change_max())
      .add("failed", false)
      .add("wall_seconds", timing.seconds)
      .add("particle_steps_per_second", timing.particle_steps_per_second(engine))
      .add("fluid_particle_steps_per_second", timing.particle_steps_per_second(engine, true))
      .add("exact", comparison.exact)
      .add("particles_differing", static_cast<long long>(comparison.particles_differing))
      .add("max_lattice_diff", comparison.max_lattice_difference)
      .add("max_position_diff", comparison.max_position_difference)
      .add("buffers_differing", static_cast<long long>(comparison.buffers_differing))
      .add("buffer_bits_total_turn", static_cast<long long>(record.dissipation_turn.buffer_bits_total))
      .add("buffer_bits_max_particle_turn", static_cast<long long>(record.dissipation_turn.buffer_bits_max_particle))
      .add("damped_particle_steps_turn", record.dissipation_turn.damped_particle_steps)
      .add("turn_snapshot", record.turn_snapshot)
      .add("last_snapshot", end_snapshot)
      .add("picture", record.picture);
  return json;
}

} // namespace revsph::cli
