// Golden state hashes: short runs whose bits are pinned in
// tests/golden_hashes.txt. Every other test compares two runs of the same
// build (threads, restart, roundtrip); these compare with recorded values,
// so a change that moves the bits of every run alike fails here.
//
// Regenerating is a deliberate act, never part of a test run:
//   REVSPH_GOLDEN_WRITE=tests/golden_hashes.txt build/tests/revsph_tests --test-suite=golden
// writes the file from this build and then fails on purpose; commit the new
// file with the old and new hashes in the message.
#include "helpers.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

using namespace revsph;
using namespace revsph::testing;

namespace {

struct GoldenRun {
  std::string name;
  std::function<std::unique_ptr<Engine>()> make;
  long long steps;
};

// A small T-REX channel: density matching, relaxation, impulsive flow,
// conveyed walls over the ridge, and the sponge above 19 km (reversible,
// with its buffers in the hash, unless told otherwise).
Scene trex_proxy(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                        "particles.spacing=1000.0",      "initial.relaxation_steps=50",
                                        "initial.density_matching_sweeps=20"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return case_scene("trex_baseline", overrides);
}

std::vector<GoldenRun> golden_runs() {
  std::vector<GoldenRun> runs;
  runs.push_back({"dam_break_coarse", [] { return make_engine(case_scene("dam_break_coarse")); }, 200});
  for (int dimension : {2, 3}) {
    for (const char* width : {"int32", "int64", "int128", "checked128"}) {
      runs.push_back({"random_gas_" + std::to_string(dimension) + "d_" + width,
                      [=] { return make_engine(random_gas(dimension, {std::string("lattice.width=") + width})); },
                      dimension == 2 ? 30 : 10});
    }
  }
  runs.push_back({"dam_break_coarse_continuity",
                  [] { return make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"})); }, 100});
  runs.push_back({"dam_break_coarse_yoshida4",
                  [] { return make_engine(case_scene("dam_break_coarse", {"time.integrator=yoshida4"})); }, 50});
  runs.push_back({"dam_break_coarse_kahan_li6",
                  [] { return make_engine(case_scene("dam_break_coarse", {"time.integrator=kahan_li6"})); }, 30});
  runs.push_back({"acoustic_box", [] { return make_engine(case_scene("acoustic_box")); }, 50});
  runs.push_back({"trex_proxy", [] { return make_engine(trex_proxy()); }, 50});
  runs.push_back({"trex_proxy_irreversible_sponge", [] { return make_engine(trex_proxy({"sponge.reversible=false"})); }, 50});
  runs.push_back({"gravity_wave_mode_proxy",
                  [] {
                    return make_engine(case_scene("gravity_wave_modes",
                                                  {"particles.spacing=1000.0", "initial.relaxation_steps=20",
                                                   "initial.density_matching_sweeps=10"}));
                  },
                  40});
  return runs;
}

std::string hex_double(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

std::string hex_hash(std::uint64_t hash) {
  char text[32];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// One line of the golden file: name width position_exponent momentum_exponent dt phase_space_hash state_hash.
std::string golden_line(const std::string& name, Engine& engine) {
  const EngineInfo& info = engine.info();
  std::ostringstream line;
  line << name << ' ' << width_name(info.lattice.width) << ' ' << info.lattice.quanta.position_exponent << ' '
       << info.lattice.quanta.momentum_exponent << ' ' << hex_double(info.dt) << ' ' << hex_hash(engine.phase_space_hash())
       << ' ' << hex_hash(engine.state_hash());
  return line.str();
}

std::map<std::string, std::string> read_golden() {
  std::ifstream file(std::string(REVSPH_TESTS_DIR) + "/golden_hashes.txt");
  std::map<std::string, std::string> lines;
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#') continue;
    lines[line.substr(0, line.find(' '))] = line;
  }
  return lines;
}

// The restart: half the proxy's steps, the state exported, a new engine made
// as a restart makes it (no relaxation: the state holds the relaxed one),
// the state imported and the other half run.
std::unique_ptr<Engine> trex_proxy_restarted(long long steps) {
  auto first = make_engine(trex_proxy());
  first->advance(steps / 2);
  const StateRecord record = first->export_state();
  auto second = make_engine(trex_proxy(), EngineStart::restart);
  second->import_state(record);
  second->advance(steps - steps / 2);
  return second;
}

} // namespace

TEST_SUITE("golden") {

TEST_CASE("short runs of every kind of scene give their recorded state hashes, widths, quanta and dt") {
  const char* write_path = std::getenv("REVSPH_GOLDEN_WRITE");
  const auto golden = read_golden();
  std::ostringstream regenerated;
  regenerated << "# Golden state hashes of short runs (tests/test_golden.cpp), one a line:\n"
              << "# name width position_exponent momentum_exponent dt(hex) phase_space_hash state_hash (FNV-1a, hex)\n"
              << "# Regenerate only on purpose, with the old and new values in the commit message:\n"
              << "#   REVSPH_GOLDEN_WRITE=tests/golden_hashes.txt build/tests/revsph_tests --test-suite=golden\n";
  for (const GoldenRun& run : golden_runs()) {
    CAPTURE(run.name);
    auto engine = run.make();
    engine->advance(run.steps);
    const std::string line = golden_line(run.name, *engine);
    regenerated << line << '\n';
    if (write_path) continue;
    REQUIRE(golden.count(run.name) == 1);
    CHECK(line == golden.at(run.name));
  }
  if (write_path) {
    std::ofstream(write_path) << regenerated.str();
    FAIL("golden hashes regenerated into " << write_path << "; this run checked nothing");
  }
}

TEST_CASE("a restart in the middle of the T-REX proxy gives the uninterrupted run's golden hash") {
  const auto golden = read_golden();
  REQUIRE(golden.count("trex_proxy") == 1);
  auto restarted = trex_proxy_restarted(50);
  CHECK(golden_line("trex_proxy", *restarted) == golden.at("trex_proxy"));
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
