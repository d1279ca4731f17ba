#include "commands.hpp"

#include "progress.hpp"
#include "revsph/failure.hpp"
#include "revsph/footprint.hpp"
#include "revsph/io/snapshot.hpp"
#include "revsph/json.hpp"
#include "revsph/ranks.hpp"
#include "run_context.hpp"
#include "summaries.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <optional>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

namespace revsph::cli {

namespace {


std::string join(const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? " " : "") + values[i];
  return out;
}

void describe(const RunContext& context) {
  const Scene& scene = context.scene;
  const EngineInfo& info = context.engine->info();
  std::printf("case %s (%s), %dD, %lld fluid + %lld wall particles, %d threads%s\n", scene.name.c_str(),
              scene.source_path.c_str(), scene.dimension, static_cast<long long>(info.fluid_particles),
              static_cast<long long>(info.wall_particles), context.threads,
              ranks::distributed() ? (" on each of " + std::to_string(ranks::count()) + " ranks").c_str() : "");
  std::printf("lattice %s: dq = 2^%d m, dp = 2^%d kg m/s; dt = %.6g s\n", width_name(info.lattice.width).c_str(),
              info.lattice.quanta.position_exponent, info.lattice.quanta.momentum_exponent, info.dt);
  if (context.restarted) std::printf("continuing from step %lld, t = %.6g s\n", context.engine->steps_done(), context.engine->time());
  for (const auto& note : info.setup_steps) std::printf("setup before t = 0: %s\n", note.c_str());
  if (!info.rank_layout.empty()) std::printf("ranks share the state as %s\n", info.rank_layout.c_str());
}

// Positions at the snapshot points of a forward leg, to measure the
// reversal error when the backward leg passes the same time.
struct ReversalCheck {
  std::map<long long, std::array<std::vector<double>, 3>> positions; // by signed step, metres
  bool recording = true;
  bool enabled = true;
};

std::array<std::vector<double>, 3> positions_of(const StateRecord& state, double position_quantum) {
  std::array<std::vector<double>, 3> out;
  for (int axis = 0; axis < state.dimension; ++axis) {
    out[axis].resize(state.size());
    for (std::size_t i = 0; i < state.size(); ++i) {
      out[axis][i] = is_floating(state.width) ? state.position_real[axis][i]
                                                   : static_cast<double>(state.position[axis][i]) * position_quantum;
    }
  }
  return out;
}

// Runs one leg of `steps` steps: the time series every `sample_every`
// steps, a snapshot every `snapshot_every` (the leg's last state is left
// to the caller, which names it). Returns false when a stop signal ended it
// early (after a complete step).
bool drive(RunContext& context, long long steps, const std::string& label, long long snapshot_every, long long sample_every,
           ReversalCheck* reversal, Timing& timing) {
  Engine& engine = *context.engine;
  RunOutput& output = *context.output;
  const double dq = std::ldexp(1.0, engine.info().lattice.quanta.position_exponent);
  Progress progress(label, steps, engine);
  long long done = 0;
  const auto started = std::chrono::steady_clock::now();
  while (done < steps) {
    const long long to_sample = sample_every - done % sample_every;
    const long long to_snapshot = snapshot_every - done % snapshot_every;
    const long long chunk = std::min({to_sample, to_snapshot, steps - done});
    const long long before = engine.steps_done();
    const long long base = done;
    const double communication_before = ranks::communication_seconds();
    engine.advance(chunk, [&](long long k) { progress.update(base + k); });
    context.step_communication_seconds += ranks::communication_seconds() - communication_before;
    done += engine.steps_done() - before;
    if (engine.stop_requested()) break;
    long long error = -1;
    const bool at_snapshot = done % snapshot_every == 0 || done == steps;
    // Rank 0 alone reads the state below: every rank holds it there first.
    std::optional<WholeStateOnRoot> whole;
    if (at_snapshot && output.writes_anywhere) whole.emplace(engine);
    if (at_snapshot && output.enabled()) {
      const bool check_reversal = reversal && reversal->enabled;
      StateRecord state; // the whole record, for the reversal check only
      if (done < steps) output.snapshot(engine, "", check_reversal ? &state : nullptr);
      if (check_reversal) {
        // The snapshot just written leaves its record; at the leg's end there is none.
        if (done == steps) state = engine.export_state();
        if (reversal->recording) {
          reversal->positions[state.signed_steps] = positions_of(state, dq);
        } else if (auto found = reversal->positions.find(state.signed_steps); found != reversal->positions.end()) {
          double largest = 0;
          auto now = positions_of(state, dq);
          for (int axis = 0; axis < state.dimension; ++axis) {
            for (std::size_t i = 0; i < state.size(); ++i) largest = std::max(largest, std::fabs(now[axis][i] - found->second[axis][i]));
          }
          error = is_floating(state.width) ? static_cast<long long>(std::ceil(largest / dq)) : std::llround(largest / dq);
        }
      }
    }
    whole.reset(); // the reads of the time series combine the ranks' shares
    if (done % sample_every == 0 || done == steps) output.sample(engine, error);
  }
  progress.finish();
  timing.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  timing.steps += done;
  return !engine.stop_requested();
}

// Writes the checkpoint after a stop signal and prints how to resume (a
// roundtrip cannot be resumed: it compares with its start, held in memory).
int interrupted(RunContext& context, long long remaining, const std::string& what, bool roundtrip = false) {
  std::string checkpoint = context.output->snapshot(*context.engine, "checkpoint");
  context.output->finish(*context.engine);
  const int signal = stop_signal();
  std::fprintf(stderr, "revsph: interrupted by %s at step %lld (t = %.6g s)%s\n", signal == SIGTERM ? "SIGTERM" : "SIGINT",
               context.engine->steps_done(), context.engine->time(), what.c_str());
  if (!checkpoint.empty() && roundtrip) {
    std::fprintf(stderr,
                 "revsph: checkpoint %s; a roundtrip cannot be resumed (it compares the end with its start state, "
                 "which only the interrupted process held): run the roundtrip again from its start\n",
                 checkpoint.c_str());
  } else if (!checkpoint.empty()) {
    std::fprintf(stderr, "revsph: checkpoint %s; resume with: %s\n", checkpoint.c_str(),
                 resume_command(checkpoint, remaining, context.output->directory()).c_str());
  } else {
    std::fprintf(stderr, "revsph: no checkpoint written (output is off)\n");
  }
  return 128 + (signal ? signal : SIGINT);
}

// The one-line report (and, with --json, the summary a sweep reads) of a
// run stopped by a RunFailure.
int failed(RunContext& context, const RunFailure& failure, bool json_output) {
  std::string path;
  try {
    path = context.output->snapshot(*context.engine, "failed");
    context.output->finish(*context.engine);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "revsph: could not write the last good state: %s\n", error.what());
  }
  std::fprintf(stderr, "revsph: run failed: %s at step %lld, particle %lld%s%s\n", failure.cause.c_str(), failure.step,
               static_cast<long long>(failure.particle_id), path.empty() ? "" : "; last good state in ", path.c_str());
  if (json_output) {
    JsonObject json;
    add_common_json(json, context);
    json.add("failed", true)
        .add("failure_cause", failure.cause)
        .add("failure_step", failure.step)
        .add("failure_particle", static_cast<long long>(failure.particle_id))
        .add("steps_done", context.engine->steps_done())
        .add("time", context.engine->time())
        .add("energy_change_max", context.engine->energy_change_max())
        .add("max_speed_run", context.engine->max_speed_seen())
        .add("last_snapshot", path);
    std::printf("%s\n", json.text().c_str());
  }
  return exit_run_failed;
}

FILE* rank_errors = stderr; // this rank's own errors (a muted rank's terminal)

// An error that may have hit this rank alone (the file system, memory):
// with several ranks the others would wait for it forever, so the job stops.
int local_error(int code, const std::string& text) {
  if (ranks::distributed() && !ranks::root()) std::fprintf(rank_errors, "revsph: rank %d: %s\n", ranks::rank(), text.c_str());
  else std::fprintf(stderr, "revsph: %s\n", text.c_str());
  if (ranks::distributed()) {
    std::fflush(nullptr);
    ranks::abort(code);
  }
  return code;
}

// Scene errors and run failures are met by every rank alike (the same
// input, the same bits): each rank returns the code, rank 0 prints.
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const InputError& error) {
    std::fprintf(stderr, "revsph: error: %s\n", error.what());
    return exit_bad_input;
  } catch (const RunFailure& failure) {
    std::fprintf(stderr, "revsph: run failed: %s at step %lld, particle %lld\n", failure.cause.c_str(), failure.step,
                 static_cast<long long>(failure.particle_id));
    return exit_run_failed;
  } catch (const std::runtime_error& error) {
    return local_error(exit_run_failed, std::string("error: ") + error.what());
  } catch (const std::bad_alloc&) {
    return local_error(exit_run_failed, "error: out of memory (an allocation failed; peak resident memory " +
                                            byte_text(static_cast<double>(peak_rss_bytes())) + ")");
  } catch (const std::length_error& error) {
    return local_error(exit_run_failed, std::string("error: out of memory (") + error.what() + ")");
  }
}

// The steps from `now` (s) to the simulated time `until` at dt (s): none
// for a time already passed; InputError past max_steps.
long long steps_until(double until, double now, double dt, const std::string& what) {
  const double count = std::ceil((until - now) / dt - 1e-9);
  if (!(count <= static_cast<double>(max_steps))) {
    std::ostringstream text;
    text << what << " = " << until << " s needs more than 10^15 steps of dt = " << dt << " s";
    throw InputError(text.str());
  }
  return std::max(0LL, static_cast<long long>(count));
}

// The steps `run` takes: --steps; else to --until; else to the scene's
// time.until (from the state's own time, so a restart ends where the
// scene does); else the scene's time.steps.
long long run_steps(const RunContext& context, const RunOptions& options) {
  const Engine& engine = *context.engine;
  if (options.steps >= 0) return options.steps;
  if (options.until >= 0) return steps_until(options.until, engine.time(), engine.info().dt, "--until");
  if (context.scene.until >= 0) return steps_until(context.scene.until, engine.time(), engine.info().dt, "time.until");
  return context.scene.steps;
}

// The steps each way of `roundtrip`: --steps; else the scene's time.until
// as a count from t = 0; else its time.steps.
long long roundtrip_steps(const RunContext& context, const RunOptions& options) {
  if (options.steps >= 0) return options.steps;
  if (context.scene.until >= 0) return steps_until(context.scene.until, 0.0, context.engine->info().dt, "time.until");
  return context.scene.steps;
}

void print_outputs(const RunContext& context, const std::string& picture) {
  if (!context.output->enabled()) return;
  std::printf("output in %s/: snapshots %s_*.h5 (series %s.xmf for ParaView), time series %s_timeseries.csv\n",
              context.output->directory().c_str(), context.scene.name.c_str(), context.scene.name.c_str(),
              context.scene.name.c_str());
  if (!picture.empty()) std::printf("picture: %s (coloured by %s)\n", picture.c_str(), context.scene.picture_field.c_str());
}

} // namespace

void mute_this_rank() {
  const int copy = dup(STDERR_FILENO);
  if (copy >= 0) {
    if (FILE* kept = fdopen(copy, "w")) rank_errors = kept;
  }
  if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) rank_errors = stderr;
}

int command_run(const CommonOptions& common, const RunOptions& options) {
  return guarded([&] {
    RunContext context = open_run_context(common, true);
    Engine& engine = *context.engine;
    const long long steps = run_steps(context, options);
    describe(context);
    install_stop_signals(engine);
    const auto momentum_initial = engine.total_momentum();
    const EnergyReport energy_initial = engine.energy();
    const long long snapshot_every = snapshot_interval(context.scene, engine.info().dt, steps);
    const long long sample_every = std::max(1LL, std::min(snapshot_every, steps / 200));
    if (!context.restarted) context.output->snapshot(engine);
    context.output->sample(engine);
    Timing timing;
    try {
      if (!drive(context, steps, "run", snapshot_every, sample_every, nullptr, timing)) {
        return interrupted(context, steps - timing.steps, "");
      }
      engine.check_energy(); // the steps since the last check, before the final snapshot
    } catch (const RunFailure& failure) {
      return failed(context, failure, common.json);
    }
    context.output->snapshot(engine);
    const std::string picture = context.output->finish(engine);
    const EnergyReport energy_final = engine.energy();
    const auto momentum_final = engine.total_momentum();
    const double rate = timing.particle_steps_per_second(engine);
    const std::string state_hash = hex64(engine.state_hash());
    std::printf("ran %lld steps to t = %.6g s in %.3f s: %.4g particle-steps/s\n", steps, engine.time(), timing.seconds, rate);
    std::printf("energy %.10g -> %.10g J (relative change %.3g); max speed %.4g m/s\n", energy_initial.total(),
                energy_final.total(), (energy_final.total() - energy_initial.total()) / std::fabs(energy_initial.total()),
                engine.max_speed());
    std::printf("total momentum [%s] -> [%s] (lattice units); state hash %s\n", join(momentum_initial).c_str(),
                join(momentum_final).c_str(), state_hash.c_str());
    print_outputs(context, picture);
    if (common.json) {
      JsonObject json;
      add_common_json(json, context);
      json.add("steps", steps)
          .add("steps_done", engine.steps_done())
          .add("time", engine.time())
          .add("state_hash", state_hash)
          .add("phase_space_hash", hex64(engine.phase_space_hash()))
          .add("total_momentum_initial", momentum_initial)
          .add("total_momentum_final", momentum_final)
          .add("energy_initial", energy_initial.total())
          .add("energy_final", energy_final.total())
          .add("max_speed", engine.max_speed())
          .add("max_speed_run", engine.max_speed_seen())
          .add("energy_change_max", engine.energy_change_max())
          .add("failed", false)
          .add("wall_seconds", timing.seconds)
          .add("particle_steps_per_second", rate)
          .add("fluid_particle_steps_per_second", timing.particle_steps_per_second(engine, true))
          .add("last_snapshot", context.output->last_snapshot())
          .add("picture", picture);
      std::printf("%s\n", json.text().c_str());
    }
    return 0;
  });
}

namespace {

// The two legs of a roundtrip, with the turn recorded between them. From a
// snapshot the run is reversed first: back N steps (recovering the state N
// steps earlier), then forward again to the snapshot. Returns false when a
// stop signal ended a leg early.
bool roundtrip_legs(RunContext& context, long long steps, bool backward_first, long long snapshot_every, long long sample_every,
                    ReversalCheck& reversal, Timing& timing, RoundtripRecord& record) {
  Engine& engine = *context.engine;
  if (backward_first) engine.flip_momenta();
  bool complete = drive(context, steps, backward_first ? "backward" : "forward", snapshot_every, sample_every, &reversal, timing);
  if (backward_first) engine.flip_momenta();
  if (!complete) return false;
  record.max_speed_turn = engine.max_speed();
  record.hash_turn = hex64(engine.state_hash());
  record.energy_turn = engine.energy();
  record.dissipation_turn = engine.dissipation();
  if (context.output->writes_anywhere) { // snapshot is collective; rank 0 writes and draws
    record.turn_snapshot = context.output->snapshot(engine, "turn");
    record.picture = context.output->picture_of_snapshot(record.turn_snapshot);
  }
  reversal.recording = false;
  if (!backward_first) engine.flip_momenta();
  complete = drive(context, steps, backward_first ? "forward" : "backward", snapshot_every, sample_every, &reversal, timing);
  if (!backward_first) engine.flip_momenta();
  return complete;
}

// The verdict line(s): exact, or what differs.
void print_comparison(const Engine& engine, const CompareReport& comparison, const DissipationReport& dissipation_turn) {
  if (comparison.exact) {
    std::printf("exact: every integer of the state is back (%lld particles)%s\n",
                static_cast<long long>(engine.info().fluid_particles + engine.info().wall_particles),
                dissipation_turn.buffered ? ", the damping's buffers empty again" : "");
    if (dissipation_turn.buffered) {
      std::printf("damping buffers at the turn: %llu bits in all, at most %llu for one particle, %lld damped particle-steps\n",
                  static_cast<unsigned long long>(dissipation_turn.buffer_bits_total),
                  static_cast<unsigned long long>(dissipation_turn.buffer_bits_max_particle),
                  dissipation_turn.damped_particle_steps);
    }
  } else if (comparison.particles_differing == 0) {
    std::printf("NOT exact: every position and momentum is back, but %lld particles' damping buffers differ\n",
                static_cast<long long>(comparison.buffers_differing));
  } else if (!is_floating(engine.info().lattice.width)) {
    std::printf("NOT exact: %lld particles differ, largest difference %s (lattice units), %.3g m in position\n",
                static_cast<long long>(comparison.particles_differing), comparison.max_lattice_difference.c_str(),
                comparison.max_position_difference);
  } else if (comparison.max_position_difference > 0) {
    // Floating point: every digit, so a difference in the last bits is not printed as 0.
    std::printf("NOT exact: %lld particles differ, largest difference %.17g m in position\n",
                static_cast<long long>(comparison.particles_differing), comparison.max_position_difference);
  } else {
    std::printf("NOT exact: %lld particles differ, in momentum only (every position is back to the last bit of a double)\n",
                static_cast<long long>(comparison.particles_differing));
  }
}

} // namespace

int command_roundtrip(const CommonOptions& common, const RunOptions& options) {
  return guarded([&] {
    RunContext context = open_run_context(common, true);
    Engine& engine = *context.engine;
    const long long steps = roundtrip_steps(context, options);
    const bool backward_first = context.restarted;
    describe(context);
    install_stop_signals(engine);
    engine.save_reference();
    RoundtripRecord record;
    record.momentum_initial = engine.total_momentum();
    record.energy_initial = engine.energy();
    record.hash_initial = hex64(engine.state_hash());
    const long long snapshot_every = snapshot_interval(context.scene, engine.info().dt, steps);
    const long long sample_every = std::max(1LL, std::min(snapshot_every, steps / 200));
    ReversalCheck reversal;
    reversal.enabled = engine.info().fluid_particles + engine.info().wall_particles <= 200000;
    if (!context.restarted) context.output->snapshot(engine);
    if (context.output->writes_anywhere) {
      const WholeStateOnRoot whole(engine);
      if (context.output->enabled() && reversal.enabled) {
        const StateRecord start = engine.export_state();
        reversal.positions[start.signed_steps] =
            positions_of(start, std::ldexp(1.0, engine.info().lattice.quanta.position_exponent));
      }
    }
    context.output->sample(engine);
    Timing timing;
    try {
      if (!roundtrip_legs(context, steps, backward_first, snapshot_every, sample_every, reversal, timing, record)) {
        return interrupted(context, 0, " during a roundtrip (the checkpoint is a plain state)", true);
      }
    } catch (const RunFailure& failure) {
      return failed(context, failure, common.json);
    }
    const std::string end_snapshot = context.output->snapshot(engine, "end");
    context.output->finish(engine, false);
    record.energy_final = engine.energy();
    record.momentum_final = engine.total_momentum();
    const CompareReport comparison = engine.compare_to_reference();
    const double dt = engine.info().dt;
    std::printf("%s %lld steps to t = %.6g s, %s to t = %.6g s: %.3f s, %.4g particle-steps/s\n",
                backward_first ? "backward" : "forward", steps, (backward_first ? -1.0 : 1.0) * steps * dt + (engine.time()),
                backward_first ? "forward" : "back", engine.time(), timing.seconds, timing.particle_steps_per_second(engine));
    std::printf("energy %.10g J at start, %.10g J at the turn, %.10g J at the end\n", record.energy_initial.total(),
                record.energy_turn.total(), record.energy_final.total());
    std::printf("state hash %s at start, %s at the turn, %s at the end\n", record.hash_initial.c_str(), record.hash_turn.c_str(),
                hex64(engine.state_hash()).c_str());
    print_comparison(engine, comparison, record.dissipation_turn);
    for (const auto& term : engine.info().irreversible_terms) std::printf("irreversible: %s\n", term.c_str());
    print_outputs(context, record.picture);
    if (common.json) {
      std::printf("%s\n", roundtrip_json(context, steps, backward_first, record, timing, comparison, end_snapshot).text().c_str());
    }
    return comparison.exact ? 0 : exit_not_exact;
  });
}

int command_info(const CommonOptions& common) {
  return guarded([&] {
    RunContext context = open_run_context(common, false);
    const Scene& scene = context.scene;
    const EngineInfo& info = context.engine->info();
    std::printf("case %s (%s)\n", scene.name.c_str(), scene.source_path.c_str());
    if (!scene.description.empty()) std::printf("  %s\n", scene.description.c_str());
    std::printf("dimension %d; particles %lld fluid + %lld wall; spacing %.6g m; support %.6g m (%.3g spacings, %s)\n",
                scene.dimension, static_cast<long long>(info.fluid_particles), static_cast<long long>(info.wall_particles),
                scene.spacing, info.support_radius, scene.support_factor, kernel_name(scene.kernel).c_str());
    std::printf("equation of state %s; particle mass %.6g kg%s\n", eos_name(scene.eos.type).c_str(), info.particle_mass,
                scene.dimension == 2 ? " per metre of depth" : "");
    std::printf("lattice %s: dq = 2^%d m, dp = 2^%d kg m/s\n  why: %s\n", width_name(info.lattice.width).c_str(),
                info.lattice.quanta.position_exponent, info.lattice.quanta.momentum_exponent, info.lattice.reason.c_str());
    if (!is_floating(info.lattice.width)) {
      // What each need of the scene takes of the integer, so a user can see
      // what a narrower width or a coarser quantum would buy.
      const LatticeChoice& lattice = info.lattice;
      std::printf("  bits: extent %d (2 x %.6g m at dq = 2^%d m), momentum %d (%.6g kg m/s at dp = 2^%d kg m/s, "
                  "lattice.max_speed %.6g m/s), headroom %d: %d needed of %d (%s)\n",
                  lattice.bits_extent, lattice.extent, lattice.quanta.position_exponent, lattice.bits_momentum,
                  lattice.momentum, lattice.quanta.momentum_exponent, scene.lattice.max_speed, lattice.bits_headroom,
                  lattice.bits_needed, lattice.bits_available, width_name(lattice.width).c_str());
    }
    std::printf("density %s\n", scene.density_method == DensityMethod::summation
                                      ? "by summation (a function of the positions: the symplectic form)"
                                      : "by the continuity equation (a state variable: classical WCSPH)");
    std::printf("dt %.6g s (%s; stability estimate %.6g s); integrator %s (order %d); %lld cells\n", info.dt,
                scene.dt > 0 ? "set by the scene" : "Courant estimate courant * R / c", scene.stability_limit(),
                integrator_name(scene.integrator).c_str(), integrator_order(scene.integrator), static_cast<long long>(info.cells));
    const long long length = run_steps(context, RunOptions{});
    std::printf("run length %lld steps, %.6g s (%s)\n", length, static_cast<double>(length) * info.dt,
                scene.until >= 0 ? "to the scene's time.until" : "the scene's time.steps");
    if (!is_floating(info.lattice.width)) {
      // A drift is an odd number of dq: slower particles still move 1 dq.
      std::printf("smallest drift dq/dt = %.3g m/s: slower motion is not resolved, a rest state jitters at about half that\n",
                  info.lattice.quanta.position() / info.dt);
    }
    for (const auto& term : info.terms) std::printf("term: %s\n", term.c_str());
    for (const auto& note : info.setup_steps) std::printf("setup before t = 0 (not part of the run): %s\n", note.c_str());
    if (info.lattice.width == Width::float64) {
      std::printf("bit-for-bit: no: lattice.width = \"double\" sums in floating point, so its results depend on the "
                  "thread count and restarts and roundtrips are not exact\n");
    } else if (info.lattice.width == Width::double_double) {
      std::printf("bit-for-bit: no restart: double_double snapshots keep each value rounded to double\n");
    }
    if (info.irreversible_terms.empty()) {
      std::printf("reversible: yes (every kick depends on positions only, every drift is odd in momentum)\n");
    } else {
      std::printf("reversible: no\n");
      for (const auto& term : info.irreversible_terms) std::printf("  irreversible: %s\n", term.c_str());
    }
    if (!info.rank_layout.empty()) std::printf("%d ranks share the state as %s\n", ranks::count(), info.rank_layout.c_str());
    if (common.json) std::printf("%s\n", info_json(context).text().c_str());
    return 0;
  });
}

int command_diff(const std::string& first, const std::string& second, bool json_output) {
  return guarded([&] {
    const Snapshot a = read_snapshot(first);
    const Snapshot b = read_snapshot(second);
    if (a.state.dimension != b.state.dimension || a.state.size() != b.state.size()) {
      throw InputError(second + ": not the same particles as " + first + " (dimension or count differ)");
    }
    const bool lattice = !is_floating(a.state.width) && !is_floating(b.state.width);
    if (lattice && (a.state.quanta.position_exponent != b.state.quanta.position_exponent ||
                    a.state.quanta.momentum_exponent != b.state.quanta.momentum_exponent)) {
      throw InputError(second + ": lattice quanta differ from " + first + "'s; states are not comparable integer by integer");
    }
    if (is_floating(a.state.width) || is_floating(b.state.width)) {
      if (a.state.width != b.state.width) throw InputError(second + ": one snapshot is on the lattice, the other in plain double");
    }
    const CompareReport comparison = with_record_view(a.state, [&](const auto& first_view) {
      using View = std::decay_t<decltype(first_view)>;
      return compare_states(first_view, View{b.state}, [](int, const auto& x, const auto& y) { return x - y; },
                            std::ldexp(1.0, a.state.quanta.position_exponent));
    });
    std::vector<std::string> parts = other_differing_parts(a.state, b.state);
    if (a.metadata.dt != b.metadata.dt) parts.push_back("dt");
    const auto scene_of = [](const Snapshot& snapshot) {
      return canonical_scene_text(snapshot.metadata.scene_toml, snapshot.metadata.scene_source,
                                  override_lines(snapshot.metadata.scene_overrides));
    };
    if (scene_of(a) != scene_of(b)) parts.push_back("scene");
    const long long differing = comparison.state_differing;
    const bool identical = differing == 0 && parts.empty();
    std::string largest_text = comparison.max_lattice_difference;
    if (!lattice) {
      char text[64];
      std::snprintf(text, sizeof text, "%.17g m", comparison.max_position_difference);
      largest_text = text;
    }
    std::string other_parts;
    for (const auto& part : parts) other_parts += (other_parts.empty() ? "" : ", ") + part;
    if (identical && a.state.width == Width::double_double) {
      std::printf("identical: %zu particles, every value equal as stored (double_double snapshots keep each value rounded "
                  "to double; state hashes %s and %s are over the full values)\n",
                  a.state.size(), a.metadata.state_hash.c_str(), b.metadata.state_hash.c_str());
    } else if (identical) {
      std::printf("identical: %zu particles, every integer, constant and scene value equal (state hash %s)\n", a.state.size(),
                  a.metadata.state_hash.c_str());
    } else if (differing == 0) {
      std::printf("differ: every position, momentum and buffer equal, but not: %s (state hashes %s and %s)\n",
                  other_parts.c_str(), a.metadata.state_hash.c_str(), b.metadata.state_hash.c_str());
    } else {
      std::printf("differ: %lld of %zu particles, largest difference %s%s%s%s\n", differing, a.state.size(), largest_text.c_str(),
                  lattice ? " (lattice units)" : "", parts.empty() ? "" : "; also differ: ", other_parts.c_str());
    }
    if (json_output) {
      JsonObject json;
      json.add("first", first).add("second", second).add("identical", identical)
          .add("particles", static_cast<long long>(a.state.size()))
          .add("particles_differing", differing).add("max_lattice_diff", largest_text)
          .add("other_parts_differing", parts)
          .add("state_hash_first", a.metadata.state_hash).add("state_hash_second", b.metadata.state_hash)
          .add("phase_space_hash_first", a.metadata.phase_space_hash)
          .add("phase_space_hash_second", b.metadata.phase_space_hash);
      std::printf("%s\n", json.text().c_str());
    }
    return identical ? 0 : exit_not_exact;
  });
}

} // namespace revsph::cli
