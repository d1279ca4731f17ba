#include "helpers.hpp"

#include <doctest/doctest.h>

using namespace revsph;
using namespace revsph::testing;

TEST_SUITE("conservation") {

TEST_CASE("taylor_green: total momentum identical, as integers, at start and end") {
  auto engine = make_engine(case_scene("taylor_green"));
  const auto initial = engine->total_momentum();
  engine->advance(2000);
  CHECK(engine->max_speed() > 0.5); // still a vortex, not at rest
  CHECK(engine->total_momentum() == initial);
}

TEST_CASE("higher-order compositions cut the energy error of taylor_green by orders of magnitude") {
  double error[2];
  int k = 0;
  for (const char* integrator : {"leapfrog", "yoshida4"}) {
    auto engine = make_engine(case_scene("taylor_green", {std::string("time.integrator=") + integrator}));
    const double initial = engine->energy().total();
    double worst = 0;
    for (int i = 0; i < 10; ++i) {
      engine->advance(20);
      worst = std::max(worst, std::fabs(engine->energy().total() - initial) / initial);
    }
    error[k++] = worst;
  }
  MESSAGE("taylor_green 200 steps, max relative energy error: leapfrog " << error[0] << ", yoshida4 " << error[1]);
  CHECK(error[1] < error[0] / 50.0); // measured: 5.3e-6 against 8.7e-9
}

TEST_CASE("a random periodic gas conserves its (nonzero) total momentum exactly") {
  auto engine = make_engine(random_gas(2));
  const auto initial = engine->total_momentum();
  CHECK(initial[0] != "0");
  engine->advance(100);
  CHECK(engine->total_momentum() == initial);
}

TEST_CASE("still_water: energy error bounded without secular drift over 20000 steps") {
  auto engine = make_engine(case_scene("still_water"));
  const double initial = engine->energy().total();
  // The scale energy errors are measured against: the internal plus
  // gravitational energy content relative to the rest state is tiny, so use
  // the hydrostatic potential energy of the pool, m g H / 2.
  double mass = engine->info().particle_mass * static_cast<double>(engine->info().fluid_particles);
  const double scale = mass * 9.81 * 0.25;
  const int blocks = 10;
  std::vector<double> worst(blocks, 0.0);
  for (int block = 0; block < blocks; ++block) {
    for (int sample = 0; sample < 20; ++sample) {
      engine->advance(100);
      worst[block] = std::max(worst[block], std::fabs(engine->energy().total() - initial) / scale);
    }
  }
  const double overall = *std::max_element(worst.begin(), worst.end());
  MESSAGE("still_water relative energy error per 2000-step block: first " << worst.front() << ", last " << worst.back());
  CHECK(overall < 1e-8); // measured: about 6e-10
  // No secular drift: the last block's error is not much above the first's.
  CHECK(worst.back() < 3.0 * worst.front() + 1e-9);
  CHECK(engine->max_speed() < 0.05); // still water stays still
}

} // TEST_SUITE
