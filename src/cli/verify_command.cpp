// revsph verify: the canonical short runs against the golden hashes
// compiled into the program (include/revsph/verify.hpp).
#include "commands.hpp"

#include "revsph/json.hpp"
#include "revsph/ranks.hpp"
#include "revsph/verify.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <omp.h>
#include <sstream>

namespace revsph::cli {

namespace {

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream stream(line);
  for (std::string field; stream >> field;) fields.push_back(field);
  return fields;
}

// Which fields of two golden lines differ, by the file's column names.
std::string differing_fields(const std::string& expected, const std::string& got) {
  static const char* names[] = {"name", "width", "position quantum", "momentum quantum", "dt", "phase-space hash", "state hash"};
  const auto a = fields_of(expected), b = fields_of(got);
  std::string text;
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    if (i < a.size() && i < b.size() && a[i] == b[i]) continue;
    text += (text.empty() ? "" : ", ") + std::string(i < 7 ? names[i] : "extra field");
  }
  return text;
}

std::string field_or_dash(const std::string& line, std::size_t index) {
  const auto fields = fields_of(line);
  return index < fields.size() ? fields[index] : "-";
}

std::string compiler_name() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "g++ " __VERSION__;
#else
  return "unknown compiler";
#endif
}

std::string architecture_name() {
#if defined(__x86_64__)
  return "x86-64";
#elif defined(__aarch64__)
  return "aarch64";
#else
  return "other";
#endif
}

} // namespace

int command_verify(const std::string& cases_directory, int threads, bool json_output) {
  const std::string directory = cases_directory.empty() ? default_cases_directory() : cases_directory;
  if (!std::filesystem::is_directory(directory + "/common")) {
    std::fprintf(stderr, "revsph: error: %s: not the repository's cases/ folder (give it with --cases DIR)\n", directory.c_str());
    return exit_bad_input;
  }
  if (threads > 0) omp_set_num_threads(threads);
  const auto golden = golden_lines(golden_hashes_text());
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> failed, skipped;
  long long passed = 0;
  const auto cases = verify_cases(directory);
  std::printf("verify: %zu canonical runs against the golden hashes (%s, %s, %d threads)\n", cases.size(),
              compiler_name().c_str(), architecture_name().c_str(), omp_get_max_threads());
  for (const VerifyCase& verify_case : cases) {
    const auto case_start = std::chrono::steady_clock::now();
    const auto found = golden.find(verify_case.name);
    const std::string expected = found == golden.end() ? "" : found->second;
    std::string got, problem;
    try {
      got = run_verify_case(verify_case);
      if (expected.empty()) problem = "no golden value";
      else if (got != expected) problem = differing_fields(expected, got) + " differ";
    } catch (const SingleRankOnly&) {
      // Every rank skips it alike (its width runs on one rank only).
      std::printf("skip %-36s (its lattice width runs on one rank only)\n", verify_case.name.c_str());
      skipped.push_back(verify_case.name);
      continue;
    } catch (const std::exception& error) {
      problem = error.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - case_start).count();
    const bool pass = problem.empty();
    std::printf("%-4s %-36s expected %s got %s (%.2f s)%s%s\n", pass ? "pass" : "FAIL", verify_case.name.c_str(),
                field_or_dash(expected, 6).c_str(), field_or_dash(got, 6).c_str(), seconds, pass ? "" : ": ", problem.c_str());
    if (pass) ++passed;
    else failed.push_back(verify_case.name);
    std::fflush(stdout);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string ranks_text;
  if (ranks::distributed()) {
    ranks_text = " on " + std::to_string(ranks::count()) + " ranks (" + std::to_string(skipped.size()) +
                 " cases of one-rank widths skipped)";
  }
  std::printf("verify: %lld of %zu pass in %.1f s%s%s\n", passed, cases.size() - skipped.size(), seconds,
              ranks_text.c_str(),
              failed.empty() ? ": this build gives the recorded bits" : ": this build does NOT give the recorded bits");
  if (json_output) {
    JsonObject json;
    json.add("cases", static_cast<long long>(cases.size() - skipped.size()))
        .add("passed", passed)
        .add("failed", failed)
        .add("skipped", skipped)
        .add("ranks", static_cast<long long>(ranks::count()))
        .add("all_pass", failed.empty())
        .add("seconds", seconds)
        .add("compiler", compiler_name())
        .add("architecture", architecture_name())
        .add("threads", static_cast<long long>(omp_get_max_threads()));
    std::printf("%s\n", json.text().c_str());
  }
  return failed.empty() ? 0 : exit_not_exact;
}

} // namespace revsph::cli
