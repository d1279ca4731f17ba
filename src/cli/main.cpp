// revsph: time-reversible SPH on an integer lattice.
#include "commands.hpp"
#include "revsph/ranks.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace {

// Command-line numbers: the whole text is the number, and it lies in its
// documented range; otherwise one line that says what is expected.
CLI::Validator whole_number(long long lowest, long long highest, const std::string& what) {
  const std::string range = what + " from " + std::to_string(lowest) + " to " + std::to_string(highest);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        bool digits = !text.empty() && text.size() <= 19;
        for (char c : text) digits &= c >= '0' && c <= '9';
        if (!digits || std::stoll(text) < lowest || std::stoll(text) > highest) {
          return "expected " + range + " (got '" + text + "')";
        }
        return "";
      },
      "INT", "");
}

CLI::Validator time_value(double highest) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = text.empty() ? NAN : std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value) || value < 0 || value > highest) {
          char range[64];
          std::snprintf(range, sizeof range, "%g", highest);
          return "expected a finite time in seconds from 0 to " + std::string(range) + " (got '" + text + "')";
        }
        return "";
      },
      "SECONDS", "");
}

const CLI::Validator not_empty(
    [](std::string& text) -> std::string { return text.empty() ? "must not be empty (leave the option out for the default folder)" : ""; },
    "DIR", "");

} // namespace

int main(int argc, char** argv) {
  using namespace revsph::cli;
  // Under mpirun every rank runs the same command on the same data; rank 0
  // alone prints and writes files (ranks.hpp).
  revsph::ranks::start(&argc, &argv);
  if (!revsph::ranks::root()) mute_this_rank();
  CLI::App app{"revsph: time-reversible smoothed particle hydrodynamics on an integer lattice"};
  app.set_version_flag("--version", std::string(REVSPH_VERSION) + " (" + REVSPH_GIT_COMMIT + ")" +
                                        (revsph::ranks::built_with_mpi() ? ", with MPI" : ""));
  app.require_subcommand(1);

  CommonOptions common;
  RunOptions run;
  auto add_common = [&](CLI::App* command, bool stepping) {
    command->add_option("case", common.case_path, "scene file (TOML); without it the embedded dam break runs");
    command->add_option("--set", common.overrides, "override a scene value, section.key=value (repeatable)");
    command->add_flag("--json", common.json, "end the output with one JSON summary line");
    if (!stepping) return;
    command->add_option("--threads", common.threads, "OpenMP threads, 1 to " + std::to_string(max_threads) + " (results do not depend on it)")
        ->check(whole_number(1, max_threads, "a thread count"));
    command->add_option("--out", common.out, "output folder (default: the scene's output.directory, or revsph-output/<case>)")
        ->check(not_empty);
    command->add_flag("--no-output", common.no_output, "write no files");
    command->add_option("--restart", common.restart, "continue from this snapshot (.h5) instead of the scene's start");
  };

  CLI::App* run_command = app.add_subcommand("run", "advance a scene, writing snapshots, a time series and a picture");
  add_common(run_command, true);
  auto* steps = run_command->add_option("--steps", run.steps, "steps to run (default: to the scene's time.until, else its time.steps)")->check(whole_number(0, max_steps, "a step count"));
  auto* until = run_command->add_option("--until", run.until, "simulated time to reach, s")->check(time_value(max_until));
  steps->excludes(until);

  CLI::App* roundtrip_command = app.add_subcommand(
      "roundtrip", "forward N steps, flip momenta, N steps, flip, compare every integer (from --restart: backward first)");
  add_common(roundtrip_command, true);
  roundtrip_command->add_option("--steps", run.steps, "steps each way (default: the scene's time.until from t = 0, else its time.steps)")
      ->check(whole_number(0, max_steps, "a step count"));

  CLI::App* info_command = app.add_subcommand("info", "particles, lattice width and quanta and why, dt, reversibility");
  add_common(info_command, false);

  std::string first, second;
  CLI::App* diff_command = app.add_subcommand("diff", "compare the integer states of two snapshots; exit 0 when identical");
  diff_command->add_option("first", first, "snapshot (.h5)")->required();
  diff_command->add_option("second", second, "snapshot (.h5)")->required();
  diff_command->add_flag("--json", common.json, "end the output with one JSON summary line");

  std::string cases_directory;
  CLI::App* verify_command = app.add_subcommand(
      "verify", "run the canonical short runs and compare their bits with the golden hashes; exit 0 when all match");
  verify_command->add_option("--cases", cases_directory, "the repository's cases/ folder (default: the source tree's)");
  verify_command->add_option("--threads", common.threads, "OpenMP threads (results do not depend on it)")
      ->check(whole_number(1, max_threads, "a thread count"));
  verify_command->add_flag("--json", common.json, "end the output with one JSON summary line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    // One line, like every other input error; exit code 2.
    std::cerr << "revsph: error: command line: " << error.what() << " (see revsph --help)\n";
    return 2;
  }
  if (*run_command) return command_run(common, run);
  if (*roundtrip_command) return command_roundtrip(common, run);
  if (*diff_command) return command_diff(first, second, common.json);
  if (*verify_command) return command_verify(cases_directory, common.threads, common.json);
  return command_info(common);
}
