#include "run_context.hpp"

#include "revsph/footprint.hpp"
#include "revsph/io/snapshot.hpp"
#include "revsph/ranks.hpp"

#include <csignal>
#include <filesystem>
#include <omp.h>
#include <sstream>

namespace revsph::cli {

namespace {

Engine* stopping_engine = nullptr;
volatile std::sig_atomic_t received_signal = 0;

void on_stop_signal(int signal) {
  received_signal = signal;
  if (stopping_engine) stopping_engine->request_stop();
}


} // namespace

RunContext open_run_context(const CommonOptions& common, bool with_output) {
  RunContext context;
  if (common.threads > 0) {
    check_thread_stacks(common.threads);
    omp_set_num_threads(common.threads);
  }
  context.threads = omp_get_max_threads();
  Snapshot snapshot;
  if (!common.restart.empty()) {
    if (!common.case_path.empty()) throw InputError(common.restart + ": give either a scene file or --restart, not both");
    snapshot = read_snapshot(common.restart);
    if (snapshot.state.width == Width::double_double) {
      throw InputError(common.restart + ": a double_double snapshot keeps each value rounded to double, so a restart "
                       "could not continue the run exactly; run from the scene's start (revsph diff reads it)");
    }
    // The snapshot's own scene, its overrides, then any new ones.
    std::vector<std::string> overrides = override_lines(snapshot.metadata.scene_overrides);
    overrides.insert(overrides.end(), common.overrides.begin(), common.overrides.end());
    context.scene = parse_scene_text(snapshot.metadata.scene_toml, snapshot.metadata.scene_source, overrides);
    context.restarted = true;
  } else if (common.case_path.empty() && !common.scene_text.empty()) {
    context.scene = parse_scene_text(common.scene_text, "<scene text>", common.overrides);
  } else if (common.case_path.empty()) {
    context.scene = parse_scene_text(default_scene_text(), "<embedded dam_break_coarse>", common.overrides);
  } else {
    context.scene = parse_scene_file(common.case_path, common.overrides);
  }
  // Nothing of the scene's size is allocated before its estimate fits.
  check_footprint(context.scene);
  context.engine = make_engine(context.scene, context.restarted ? EngineStart::restart : EngineStart::fresh);
  if (context.restarted) {
    try {
      // The snapshot's buffers move into the state; its header stays for the output.
      context.engine->import_state(std::move(snapshot.state));
    } catch (const InputError& error) {
      throw InputError(common.restart + ": " + error.what());
    }
  }
  std::string directory;
  // Rank 0 writes the files (ranks.hpp).
  if (with_output && !common.no_output && context.scene.output_enabled && ranks::root()) {
    if (!common.out.empty()) directory = common.out;
    else if (!context.scene.output_directory.empty()) directory = context.scene.output_directory;
    else if (context.restarted) directory = std::filesystem::path(common.restart).parent_path().string();
    else directory = "revsph-output/" + context.scene.name;
    if (directory.empty()) directory = ".";
  }
  // A folder rank 0 cannot use stops every rank.
  try {
    context.output = std::make_unique<RunOutput>(context.scene, directory, context.restarted ? &snapshot : nullptr);
  } catch (const std::exception&) {
    ranks::any(true);
    throw;
  }
  if (ranks::any(false)) throw InputError("rank 0 could not open the output folder");
  context.output->writes_anywhere = ranks::any(context.output->enabled());
  return context;
}

void install_stop_signals(Engine& engine) {
  stopping_engine = &engine;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return received_signal; }

std::string resume_command(const std::string& snapshot, long long steps, const std::string& out) {
  std::string command = "revsph run --restart " + snapshot + " --steps " + std::to_string(steps);
  if (!out.empty()) command += " --out " + out;
  return command;
}

} // namespace revsph::cli
