// revsph_verify: `revsph verify` as a program of its own, built from the
// engine alone (no HDF5, zlib or CLI11), for platforms that lack them.
//   revsph_verify [--cases DIR] [--threads K] [--json]
#include "commands.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  std::string cases_directory;
  int threads = 0;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--json") {
      json = true;
    } else if (argument == "--cases" && i + 1 < argc) {
      cases_directory = argv[++i];
    } else if (argument == "--threads" && i + 1 < argc) {
      char* end = nullptr;
      const long value = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || value < 1 || value > revsph::cli::max_threads) {
        std::fprintf(stderr, "revsph_verify: error: --threads: a thread count from 1 to %d\n", revsph::cli::max_threads);
        return revsph::cli::exit_bad_input;
      }
      threads = static_cast<int>(value);
    } else {
      std::fprintf(stderr, "revsph_verify: error: unknown argument '%s' (usage: revsph_verify [--cases DIR] [--threads K] [--json])\n",
                   argument.c_str());
      return revsph::cli::exit_bad_input;
    }
  }
  return revsph::cli::command_verify(cases_directory, threads, json);
}
