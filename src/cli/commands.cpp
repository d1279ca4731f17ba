#include "commands.hpp"

#include "revsph/engine.hpp"
#include "revsph/failure.hpp"
#include "revsph/json.hpp"
#include "revsph/scene.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <omp.h>
#include <sstream>
#include <unistd.h>

namespace revsph::cli {

namespace {

constexpr int exit_not_exact = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_run_failed = 3;

Scene load_scene(const CommonOptions& common) {
  if (common.case_path.empty()) return parse_scene_text(default_scene_text(), "<embedded dam_break_coarse>", common.overrides);
  return parse_scene_file(common.case_path, common.overrides);
}

std::string hex(std::uint64_t value) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

std::string join(const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? " " : "") + values[i];
  return out;
}

int threads_in_use(const CommonOptions& common) {
  if (common.threads > 0) omp_set_num_threads(common.threads);
  return omp_get_max_threads();
}

// Prints a plain progress line about every 10% of a long call to stderr.
ProgressCallback progress_printer(const std::string& label, long long total, const Engine& engine) {
  auto started = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto next = std::make_shared<long long>(total / 10);
  const double particles = static_cast<double>(engine.info().fluid_particles + engine.info().wall_particles);
  return [=, &engine](long long done) {
    if (total < 200 || done < *next || done == total) return;
    *next += total / 10;
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - *started).count();
    double rate = particles * static_cast<double>(done) / std::max(seconds, 1e-9);
    double eta = seconds / static_cast<double>(done) * static_cast<double>(total - done);
    std::fprintf(stderr, "  %s: step %lld/%lld, t = %.6g s, %.3g particle-steps/s, ETA %.0f s\n", label.c_str(), done,
                 total, engine.time(), rate, eta);
  };
}

void describe(const Scene& scene, const Engine& engine, int threads) {
  const EngineInfo& info = engine.info();
  std::printf("case %s (%s), %dD, %lld fluid + %lld wall particles, %d threads\n", scene.name.c_str(),
              scene.source_path.c_str(), scene.dimension, static_cast<long long>(info.fluid_particles),
              static_cast<long long>(info.wall_particles), threads);
  std::printf("lattice %s: dq = 2^%d m, dp = 2^%d kg m/s; dt = %.6g s\n", width_name(info.lattice.width).c_str(),
              info.lattice.quanta.position_exponent, info.lattice.quanta.momentum_exponent, info.dt);
}

void add_common_json(JsonObject& json, const Scene& scene, const Engine& engine, int threads) {
  const EngineInfo& info = engine.info();
  json.add("case", scene.name)
      .add("scene_file", scene.source_path)
      .add("particles", static_cast<long long>(info.fluid_particles + info.wall_particles))
      .add("fluid_particles", static_cast<long long>(info.fluid_particles))
      .add("wall_particles", static_cast<long long>(info.wall_particles))
      .add("threads", static_cast<long long>(threads))
      .add("lattice", width_name(info.lattice.width))
      .add("lattice_bits", static_cast<long long>(info.lattice.bits_available))
      .add("dt", info.dt)
      .add("reversible", info.irreversible_terms.empty());
}

struct Timing {
  double seconds = 0;
  double particle_steps_per_second = 0;
  double fluid_particle_steps_per_second = 0;
};

Timing timed_advance(Engine& engine, long long steps, const std::string& label) {
  auto start = std::chrono::steady_clock::now();
  engine.advance(steps, progress_printer(label, steps, engine));
  Timing timing;
  timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double all = static_cast<double>(engine.info().fluid_particles + engine.info().wall_particles);
  const double fluid = static_cast<double>(engine.info().fluid_particles);
  const double work = static_cast<double>(steps) / std::max(timing.seconds, 1e-12);
  timing.particle_steps_per_second = all * work;
  timing.fluid_particle_steps_per_second = fluid * work;
  return timing;
}

void report_failure(const RunFailure& failure, const Engine* engine) {
  std::fprintf(stderr, "revsph: run failed: %s at step %lld, particle %lld\n", failure.cause.c_str(), failure.step,
               static_cast<long long>(failure.particle_id));
  (void)engine;
}

template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const InputError& error) {
    std::fprintf(stderr, "revsph: error: %s\n", error.what());
    return exit_bad_input;
  } catch (const RunFailure& failure) {
    report_failure(failure, nullptr);
    return exit_run_failed;
  }
}

} // namespace

int command_run(const CommonOptions& common, const RunOptions& options) {
  return guarded([&] {
    Scene scene = load_scene(common);
    const int threads = threads_in_use(common);
    auto engine = make_engine(scene);
    long long steps = options.steps >= 0 ? options.steps : scene.steps;
    if (options.until >= 0) steps = static_cast<long long>(std::ceil(options.until / engine->info().dt - 1e-9));
    describe(scene, *engine, threads);
    const auto momentum_initial = engine->total_momentum();
    const EnergyReport energy_initial = engine->energy();
    Timing timing = timed_advance(*engine, steps, "run");
    const EnergyReport energy_final = engine->energy();
    const auto momentum_final = engine->total_momentum();
    std::printf("ran %lld steps to t = %.6g s in %.3f s: %.4g particle-steps/s\n", steps, engine->time(), timing.seconds,
                timing.particle_steps_per_second);
    std::printf("energy %.10g -> %.10g J (relative change %.3g); max speed %.4g m/s\n", energy_initial.total(),
                energy_final.total(), (energy_final.total() - energy_initial.total()) / std::fabs(energy_initial.total()),
                engine->max_speed());
    std::printf("total momentum [%s] -> [%s] (lattice units); state hash %s\n", join(momentum_initial).c_str(),
                join(momentum_final).c_str(), hex(engine->state_hash()).c_str());
    if (common.json) {
      JsonObject json;
      add_common_json(json, scene, *engine, threads);
      json.add("steps", steps)
          .add("time", engine->time())
          .add("state_hash", hex(engine->state_hash()))
          .add("total_momentum_initial", momentum_initial)
          .add("total_momentum_final", momentum_final)
          .add("energy_initial", energy_initial.total())
          .add("energy_final", energy_final.total())
          .add("max_speed", engine->max_speed())
          .add("wall_seconds", timing.seconds)
          .add("particle_steps_per_second", timing.particle_steps_per_second)
          .add("fluid_particle_steps_per_second", timing.fluid_particle_steps_per_second);
      std::printf("%s\n", json.text().c_str());
    }
    return 0;
  });
}

int command_roundtrip(const CommonOptions& common, const RunOptions& options) {
  return guarded([&] {
    Scene scene = load_scene(common);
    const int threads = threads_in_use(common);
    auto engine = make_engine(scene);
    const long long steps = options.steps >= 0 ? options.steps : scene.steps;
    describe(scene, *engine, threads);
    engine->save_reference();
    const auto momentum_initial = engine->total_momentum();
    const EnergyReport energy_initial = engine->energy();
    const std::uint64_t hash_initial = engine->state_hash();
    Timing forward = timed_advance(*engine, steps, "forward");
    const double max_speed_forward = engine->max_speed();
    const std::uint64_t hash_turn = engine->state_hash();
    const EnergyReport energy_turn = engine->energy();
    engine->flip_momenta();
    Timing backward = timed_advance(*engine, steps, "backward");
    engine->flip_momenta();
    const EnergyReport energy_final = engine->energy();
    const auto momentum_final = engine->total_momentum();
    const CompareReport comparison = engine->compare_to_reference();
    const double seconds = forward.seconds + backward.seconds;
    const double rate = (forward.particle_steps_per_second * forward.seconds + backward.particle_steps_per_second * backward.seconds) / seconds;
    const double fluid_rate = rate * static_cast<double>(engine->info().fluid_particles) /
                              static_cast<double>(engine->info().fluid_particles + engine->info().wall_particles);
    std::printf("forward %lld steps to t = %.6g s, back to t = %.6g s: %.3f s, %.4g particle-steps/s\n", steps,
                steps * engine->info().dt, engine->time(), seconds, rate);
    std::printf("energy %.10g J at start, %.10g J at the turn, %.10g J at the end\n", energy_initial.total(),
                energy_turn.total(), energy_final.total());
    std::printf("state hash %s at start, %s at the turn, %s at the end\n", hex(hash_initial).c_str(),
                hex(hash_turn).c_str(), hex(engine->state_hash()).c_str());
    if (comparison.exact) {
      std::printf("exact: every integer of the state is back (%lld particles)\n",
                  static_cast<long long>(engine->info().fluid_particles + engine->info().wall_particles));
    } else {
      std::printf("NOT exact: %lld particles differ, largest difference %s (lattice units), %.3g m in position\n",
                  static_cast<long long>(comparison.particles_differing), comparison.max_lattice_difference.c_str(),
                  comparison.max_position_difference);
    }
    if (!engine->info().irreversible_terms.empty()) {
      for (const auto& term : engine->info().irreversible_terms) std::printf("irreversible: %s\n", term.c_str());
    }
    if (common.json) {
      JsonObject json;
      add_common_json(json, scene, *engine, threads);
      json.add("steps", steps)
          .add("state_hash", hex(engine->state_hash()))
          .add("state_hash_turn", hex(hash_turn))
          .add("total_momentum_initial", momentum_initial)
          .add("total_momentum_final", momentum_final)
          .add("energy_initial", energy_initial.total())
          .add("energy_turn", energy_turn.total())
          .add("energy_final", energy_final.total())
          .add("max_speed_forward", max_speed_forward)
          .add("wall_seconds", seconds)
          .add("particle_steps_per_second", rate)
          .add("fluid_particle_steps_per_second", fluid_rate)
          .add("exact", comparison.exact)
          .add("particles_differing", static_cast<long long>(comparison.particles_differing))
          .add("max_lattice_diff", comparison.max_lattice_difference)
          .add("max_position_diff", comparison.max_position_difference);
      std::printf("%s\n", json.text().c_str());
    }
    return comparison.exact ? 0 : exit_not_exact;
  });
}

int command_info(const CommonOptions& common) {
  return guarded([&] {
    Scene scene = load_scene(common);
    auto engine = make_engine(scene);
    const EngineInfo& info = engine->info();
    std::printf("case %s (%s)\n", scene.name.c_str(), scene.source_path.c_str());
    if (!scene.description.empty()) std::printf("  %s\n", scene.description.c_str());
    std::printf("dimension %d; particles %lld fluid + %lld wall; spacing %.6g m; support %.6g m (%.3g spacings, %s)\n",
                scene.dimension, static_cast<long long>(info.fluid_particles), static_cast<long long>(info.wall_particles),
                scene.spacing, info.support_radius, scene.support_factor, kernel_name(scene.kernel).c_str());
    std::printf("equation of state %s; particle mass %.6g kg%s\n", eos_name(scene.eos.type).c_str(), info.particle_mass,
                scene.dimension == 2 ? " per metre of depth" : "");
    std::printf("lattice %s: dq = 2^%d m, dp = 2^%d kg m/s\n  why: %s\n", width_name(info.lattice.width).c_str(),
                info.lattice.quanta.position_exponent, info.lattice.quanta.momentum_exponent, info.lattice.reason.c_str());
    std::printf("dt %.6g s (%s); %lld cells\n", info.dt, scene.dt > 0 ? "set by the scene" : "Courant estimate courant * R / c",
                static_cast<long long>(info.cells));
    if (info.irreversible_terms.empty()) {
      std::printf("reversible: yes (every kick depends on positions only, every drift is odd in momentum)\n");
    } else {
      std::printf("reversible: no\n");
      for (const auto& term : info.irreversible_terms) std::printf("  irreversible: %s\n", term.c_str());
    }
    if (common.json) {
      JsonObject json;
      add_common_json(json, scene, *engine, omp_get_max_threads());
      json.add("dimension", static_cast<long long>(scene.dimension))
          .add("position_quantum_exponent", static_cast<long long>(info.lattice.quanta.position_exponent))
          .add("momentum_quantum_exponent", static_cast<long long>(info.lattice.quanta.momentum_exponent))
          .add("bits_extent", static_cast<long long>(info.lattice.bits_extent))
          .add("bits_momentum", static_cast<long long>(info.lattice.bits_momentum))
          .add("bits_needed", static_cast<long long>(info.lattice.bits_needed))
          .add("lattice_reason", info.lattice.reason)
          .add("irreversible_terms", info.irreversible_terms);
      std::printf("%s\n", json.text().c_str());
    }
    return 0;
  });
}

} // namespace revsph::cli
