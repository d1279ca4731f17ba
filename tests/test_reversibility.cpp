#include "helpers.hpp"

#include <doctest/doctest.h>
#include <omp.h>

#include "revsph/failure.hpp"

using namespace revsph;
using namespace revsph::testing;

TEST_SUITE("reversibility") {

TEST_CASE("one step then its reverse is the identity on random states, every width, 2D and 3D") {
  for (int dimension : {2, 3}) {
    for (const char* width : {"int32", "int64", "int128", "checked128"}) {
      for (int seed : {1, 2, 3}) {
        CAPTURE(dimension);
        CAPTURE(width);
        CAPTURE(seed);
        auto engine = make_engine(random_gas(dimension, {std::string("lattice.width=") + width,
                                                         "initial.seed=" + std::to_string(seed)}));
        const std::uint64_t before = engine->state_hash();
        CompareReport report = roundtrip(*engine, 1);
        CHECK(report.exact);
        CHECK(engine->state_hash() == before);
      }
    }
  }
}

TEST_CASE("fifty steps forward and back on a random gas come back exactly, every width") {
  for (const char* width : {"int32", "int64", "int128", "checked128"}) {
    CAPTURE(width);
    auto engine = make_engine(random_gas(2, {std::string("lattice.width=") + width}));
    const std::uint64_t start = engine->state_hash();
    engine->save_reference();
    engine->advance(50);
    CHECK(engine->state_hash() != start); // it moved
    engine->flip_momenta();
    engine->advance(50);
    engine->flip_momenta();
    CompareReport report = engine->compare_to_reference();
    CHECK(report.exact);
    CHECK(report.particles_differing == 0);
    CHECK(report.max_lattice_difference == "0");
  }
}

TEST_CASE("the automatic width of the random gas is int32, and native and checked 128-bit agree bit for bit") {
  CHECK(make_engine(random_gas(2))->info().lattice.width == Width::int32);
  auto native = make_engine(random_gas(2, {"lattice.width=int128"}));
  auto checked = make_engine(random_gas(2, {"lattice.width=checked128"}));
  native->advance(20);
  checked->advance(20);
  CHECK(native->phase_space_hash() == checked->phase_space_hash()); // the scenes differ in width
}

TEST_CASE("dam_break_coarse: 3000 steps each way, the surge hitting the far wall, come back exactly") {
  auto engine = make_engine(case_scene("dam_break_coarse"));
  REQUIRE(engine->info().wall_particles > 0);
  engine->save_reference();
  engine->advance(3000);
  // The surge has crossed the tank floor and hit the far wall at x = 4 m.
  auto [lower, upper] = engine->fluid_bounds();
  CHECK(upper[0] > 3.9);
  CHECK(lower[1] < 0.03);
  CHECK(engine->max_speed() > 5.0);
  engine->flip_momenta();
  engine->advance(3000);
  engine->flip_momenta();
  CompareReport report = engine->compare_to_reference();
  CHECK(report.exact);
  CHECK(report.particles_differing == 0);
}

TEST_CASE("the same scene in plain double does not come back: the lattice is what makes reversal work") {
  auto engine = make_engine(case_scene("dam_break_coarse", {"lattice.width=double"}));
  CHECK_FALSE(engine->info().irreversible_terms.empty());
  CompareReport report = roundtrip(*engine, 2000);
  CHECK_FALSE(report.exact);
  CHECK(report.particles_differing > 0);
  CHECK(report.max_position_difference > 1e-9); // larger than the lattice quantum the int64 run uses
  MESSAGE("double roundtrip after 2000 steps each way: " << report.particles_differing << " particles differ, up to "
                                                         << report.max_position_difference << " m");
}

TEST_CASE("every integrator comes back exactly, walls included") {
  for (const char* integrator : {"leapfrog", "yoshida4", "kahan_li6"}) {
    CAPTURE(integrator);
    auto engine = make_engine(case_scene("dam_break_coarse", {std::string("time.integrator=") + integrator}));
    CompareReport report = roundtrip(*engine, 150);
    CHECK(report.exact);
    auto gas = make_engine(random_gas(2, {std::string("time.integrator=") + integrator, "lattice.width=int64"}));
    CHECK(roundtrip(*gas, 20).exact);
  }
}

TEST_CASE("a failing step is undone exactly: the state is that at the start of the step") {
  for (const char* integrator : {"leapfrog", "yoshida4"}) {
    CAPTURE(integrator);
    // The energy check off: it would stop the run first (test_stability.cpp),
    // and this is about a step that cannot be completed.
    auto engine = make_engine(case_scene("dam_break_coarse", {"time.courant=0.8", "time.check_stability=false",
                                                              "time.energy_tolerance=0",
                                                              std::string("time.integrator=") + integrator}));
    bool failed = false;
    for (int step = 0; step < 200 && !failed; ++step) {
      const std::uint64_t before = engine->state_hash();
      const long long steps_before = engine->steps_done();
      try {
        engine->advance(1);
      } catch (const RunFailure& failure) {
        failed = true;
        const std::string text = std::string(integrator) + ": " + failure.what();
        MESSAGE(text);
        CHECK(engine->state_hash() == before);
        CHECK(engine->steps_done() == steps_before);
        CHECK(failure.step == steps_before);
        // The engine is still usable: its cached impulses match the state.
        auto clean = make_engine(case_scene("dam_break_coarse", {"time.courant=0.8", "time.check_stability=false",
                                                                 "time.energy_tolerance=0",
                                                                 std::string("time.integrator=") + integrator}));
        clean->advance(steps_before);
        CHECK(clean->state_hash() == before);
      }
    }
    CHECK(failed); // 0.8 R/c is past the stability edge
  }
}

TEST_CASE("1 and 2 threads give the same state hash") {
  const int saved = omp_get_max_threads();
  std::uint64_t hashes[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto engine = make_engine(case_scene("dam_break_coarse"));
    engine->advance(400);
    hashes[threads - 1] = engine->state_hash();
  }
  omp_set_num_threads(saved);
  CHECK(hashes[0] == hashes[1]);
}

TEST_CASE("the cell sort puts the particles in the same slots for 1, 2 and 3 threads") {
  // The sort is stable and split between the threads by slot ranges: every
  // thread count gives the one-thread order, the canonical order that the
  // atmosphere's setup sums and numbers in.
  const int saved = omp_get_max_threads();
  auto slot_order = [](Engine& engine) {
    const LatticeArrays arrays = engine.lattice_arrays();
    return std::vector<std::uint32_t>(arrays.id, arrays.id + arrays.count);
  };
  std::vector<std::vector<std::uint32_t>> orders;
  std::vector<std::uint32_t> later;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    auto engine = make_engine(random_gas(2, {"lattice.width=int64"}));
    engine->advance(20);
    orders.push_back(slot_order(*engine));
    if (threads == 1) {
      engine->advance(200);
      later = slot_order(*engine);
    }
  }
  omp_set_num_threads(saved);
  CHECK(orders[0] == orders[1]);
  CHECK(orders[0] == orders[2]);
  // Control: 200 steps on, particles have changed cells and the order differs.
  CHECK(orders[0] != later);
}

} // TEST_SUITE
