// Golden hashes: the canonical short runs of `revsph verify`
// (src/verify/verify_cases.cpp), whose bits are pinned in
// tests/golden_hashes.txt. Every other test compares two runs of the same
// build (threads, restart, roundtrip); these compare with recorded values,
// so a change that moves the bits of every run alike fails here.
//
// Regenerating is a deliberate act, never part of a test run:
//   REVSPH_GOLDEN_WRITE=tests/golden_hashes.txt build/tests/revsph_tests --test-suite=golden
// writes the file from this build and then fails on purpose; commit the new
// file with the old and new hashes in the message.
#include "helpers.hpp"

#include "revsph/verify.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace revsph;
using namespace revsph::testing;

namespace {

std::map<std::string, std::string> read_golden() {
  std::ifstream file(std::string(REVSPH_TESTS_DIR) + "/golden_hashes.txt");
  std::stringstream text;
  text << file.rdbuf();
  return golden_lines(text.str());
}

// The line of `name` without its name: what two cases of one run share.
std::string without_name(const std::string& line) { return line.substr(line.find(' ')); }

} // namespace

TEST_SUITE("golden") {

TEST_CASE("short runs of every kind of scene give their recorded hashes, widths, quanta and dt") {
  const char* write_path = std::getenv("REVSPH_GOLDEN_WRITE");
  const auto golden = read_golden();
  std::ostringstream regenerated;
  regenerated << "# Golden hashes of short runs (src/verify/verify_cases.cpp), one a line; `revsph verify` checks them:\n"
              << "# name width position_exponent momentum_exponent dt(hex) phase_space_hash state_hash (FNV-1a, hex)\n"
              << "# Regenerate only on purpose, with the old and new values in the commit message:\n"
              << "#   REVSPH_GOLDEN_WRITE=tests/golden_hashes.txt build/tests/revsph_tests --test-suite=golden\n";
  for (const VerifyCase& verify_case : verify_cases(REVSPH_CASES_DIR)) {
    CAPTURE(verify_case.name);
    const std::string line = run_verify_case(verify_case);
    regenerated << line << '\n';
    if (write_path) continue;
    REQUIRE(golden.count(verify_case.name) == 1);
    CHECK(line == golden.at(verify_case.name));
  }
  if (write_path) {
    std::ofstream(write_path) << regenerated.str();
    FAIL("golden hashes regenerated into " << write_path << "; this run checked nothing");
  }
}

TEST_CASE("the golden file compiled into the program is the one in tests/") {
  CHECK(golden_lines(golden_hashes_text()) == read_golden());
}

TEST_CASE("a restart in the middle of the T-REX proxy has the uninterrupted run's bits") {
  const auto golden = read_golden();
  REQUIRE(golden.count("trex_proxy") == 1);
  REQUIRE(golden.count("trex_proxy_restart") == 1);
  CHECK(without_name(golden.at("trex_proxy_restart")) == without_name(golden.at("trex_proxy")));
}

TEST_CASE("control: one step more, or one bit of the scene changed, misses the golden hash") {
  const auto golden = read_golden();
  REQUIRE(golden.count("dam_break_coarse") == 1);
  auto longer = make_engine(case_scene("dam_break_coarse"));
  longer->advance(201);
  CHECK(golden_line("dam_break_coarse", *longer) != golden.at("dam_break_coarse"));
  auto other_seed = make_engine(random_gas(2, {"lattice.width=int64", "initial.seed=8"}));
  other_seed->advance(30);
  CHECK(golden_line("random_gas_2d_int64", *other_seed) != golden.at("random_gas_2d_int64"));
}

} // TEST_SUITE
