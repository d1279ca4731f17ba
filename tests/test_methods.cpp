// Every method of the speed/accuracy comparison: integrators,
// kernels and density methods come back exactly on the lattice; the
// continuity density is a real second model, thread-independent and
// restartable; the double-double reference is a sharper trajectory than double.
#include "helpers.hpp"
#include "revsph/failure.hpp"

#include <doctest/doctest.h>
#include <omp.h>

#include <cmath>
#include <string>

using namespace revsph;
using namespace revsph::testing;

TEST_SUITE("methods") {

TEST_CASE("every integrator, kernel and density method comes back exactly, walls included") {
  struct Method {
    const char* integrator;
    const char* kernel;
    double support;
  };
  const Method methods[] = {{"leapfrog", "wendland_c2", 3.0}, {"yoshida4", "wendland_c2", 3.0},
                            {"kahan_li6", "wendland_c2", 3.0}, {"leapfrog", "wendland_c2", 4.0},
                            {"leapfrog", "cubic_spline", 3.0}};
  for (const char* density : {"summation", "continuity"}) {
    for (const Method& method : methods) {
      const std::vector<std::string> overrides = {std::string("time.integrator=") + method.integrator,
                                                  std::string("kernel.type=") + method.kernel,
                                                  "kernel.support=" + std::to_string(method.support),
                                                  std::string("sph.density=") + density};
      const std::string label = std::string(density) + " " + method.integrator + " " + method.kernel + " R = " +
                                std::to_string(method.support) + " dr";
      CAPTURE(label);
      auto engine = make_engine(case_scene("dam_break_coarse", overrides));
      engine->save_reference();
      engine->advance(150);
      CHECK(engine->max_speed() > 0.5); // the column is falling: a real flow to come back from
      engine->flip_momenta();
      engine->advance(150);
      engine->flip_momenta();
      CHECK(engine->compare_to_reference().exact);
    }
  }
}

TEST_CASE("the continuity density comes back exactly at every width, on a random gas") {
  for (const std::string width : {"int32", "int64", "int128", "checked128"}) {
    CAPTURE(width);
    auto gas = make_engine(random_gas(2, {"sph.density=continuity", std::string("lattice.width=") + width}));
    CHECK(roundtrip(*gas, 30).exact);
  }
}

TEST_CASE("the continuity density: the summation density's rate, so it tracks it to the time-step error; thread-independent") {
  // d/dt sum_b m_b W_ab is exactly sum_b m_b (v_a - v_b) . grad_a W_ab, and
  // the continuity density starts from the summation value: the two part
  // only by the integrator's error, not by a model difference.
  auto summation = make_engine(case_scene("dam_break_coarse"));
  auto continuity = make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"}));
  // Same start: the continuity density starts from the summation density.
  CHECK(summation->phase_space_hash() == continuity->phase_space_hash());
  summation->advance(400);
  continuity->advance(400);
  CHECK(summation->phase_space_hash() != continuity->phase_space_hash());
  const StateRecord a = summation->export_state();
  const StateRecord b = continuity->export_state();
  double largest_density = 0, largest_position = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.kind[i] != 0) continue;
    largest_density = std::max(largest_density, std::fabs(a.density[i] - b.density[i]) / 1000.0);
    for (int axis = 0; axis < 2; ++axis) largest_position = std::max(largest_position, std::fabs(a.x[axis][i] - b.x[axis][i]));
  }
  MESSAGE("after 400 steps (0.096 s): density differs by up to " << largest_density << " of rho0, positions by up to "
                                                                 << largest_position << " m");
  CHECK(largest_density > 0);
  CHECK(largest_density < 1e-5);  // measured 4.8e-7 of rho0
  CHECK(largest_position < 1e-5); // measured 3.3e-7 m, against a spacing of 0.04 m

  const int saved = omp_get_max_threads();
  std::uint64_t hashes[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    auto engine = make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"}));
    engine->advance(200);
    hashes[threads - 1] = engine->state_hash();
  }
  omp_set_num_threads(saved);
  CHECK(hashes[0] == hashes[1]);
}

TEST_CASE("the continuity density restarts exactly from an exported state") {
  auto uninterrupted = make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"}));
  uninterrupted->advance(300);
  auto first = make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"}));
  first->advance(150);
  const StateRecord middle = first->export_state();
  auto resumed = make_engine(case_scene("dam_break_coarse", {"sph.density=continuity"}));
  resumed->import_state(middle);
  resumed->advance(150);
  CHECK(resumed->state_hash() == uninterrupted->state_hash());
  const StateRecord a = resumed->export_state();
  const StateRecord b = uninterrupted->export_state();
  CHECK(a.density == b.density); // the density state too, not only q and p
}

TEST_CASE("a failing step with the continuity density is undone exactly") {
  for (const std::string integrator : {"leapfrog", "yoshida4"}) {
    CAPTURE(integrator);
    const std::vector<std::string> overrides = {"time.courant=0.8", "time.check_stability=false", "time.energy_tolerance=0",
                                                "sph.density=continuity", "time.integrator=" + integrator};
    auto engine = make_engine(case_scene("dam_break_coarse", overrides));
    bool failed = false;
    for (int step = 0; step < 300 && !failed; ++step) {
      const std::uint64_t before = engine->state_hash();
      const std::vector<double> density_before = engine->export_state().density;
      const long long steps_before = engine->steps_done();
      try {
        engine->advance(1);
      } catch (const RunFailure& failure) {
        failed = true;
        const std::string text = integrator + ": " + failure.what();
        MESSAGE(text);
        CHECK(engine->state_hash() == before);
        CHECK(engine->export_state().density == density_before);
        CHECK(engine->steps_done() == steps_before);
      }
    }
    CHECK(failed); // 0.8 R/c is past the stability edge
  }
}

TEST_CASE("double-double sums keep what double drops") {
  // 1 + 10^6 increments of 1e-17: double never moves off 1 (each is below
  // half an ulp); double-double holds the 1e-11 they add up to.
  DoubleDouble sum(1.0);
  double plain = 1.0;
  for (int i = 0; i < 1000000; ++i) {
    sum += DoubleDouble(1e-17);
    plain += 1e-17;
  }
  CHECK(plain == 1.0);
  CHECK(std::fabs((sum - DoubleDouble(1.0)).to_double() - 1e-11) < 1e-24);
  // Exact cancellation and ordering.
  const DoubleDouble a = DoubleDouble(1.0) + DoubleDouble(1e-20);
  CHECK((a - DoubleDouble(1.0)).to_double() == doctest::Approx(1e-20).epsilon(1e-12));
  CHECK(DoubleDouble(1.0) < a);
  CHECK(-a < DoubleDouble(-1.0));
  CHECK((a / 2.0).high == 0.5);
}

TEST_CASE("the double-double reference: the same trajectory as double, with far less rounding") {
  // Forward and back in plain double misses the start by the rounding of
  // every step, amplified by the flow; the double-double state rounds only its
  // increments, so it comes back orders of magnitude closer.
  auto in_double = make_engine(case_scene("dam_break_coarse", {"lattice.width=double"}));
  auto in_quad = make_engine(case_scene("dam_break_coarse", {"lattice.width=double_double"}));
  CHECK_FALSE(in_quad->info().irreversible_terms.empty());
  in_double->save_reference();
  in_quad->save_reference();
  in_double->advance(1000);
  in_quad->advance(1000);
  const StateRecord a = in_double->export_state();
  const StateRecord b = in_quad->export_state();
  double apart = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int axis = 0; axis < 2; ++axis) apart = std::max(apart, std::fabs(a.x[axis][i] - b.x[axis][i]));
  }
  MESSAGE("double and double_double after 1000 steps: up to " << apart << " m apart");
  CHECK(apart > 0);
  CHECK(apart < 1e-9); // the same discrete model: they part only by rounding
  for (Engine* engine : {in_double.get(), in_quad.get()}) {
    engine->flip_momenta();
    engine->advance(1000);
    engine->flip_momenta();
  }
  const double miss_double = in_double->compare_to_reference().max_position_difference;
  const double miss_quad = in_quad->compare_to_reference().max_position_difference;
  MESSAGE("1000 steps forward and back: double misses by " << miss_double << " m, double_double by " << miss_quad << " m");
  CHECK(miss_double > 0);
  CHECK(miss_quad < miss_double / 100);
}

TEST_CASE("a double-double state is not restarted from a snapshot, which keeps it to double precision only") {
  auto first = make_engine(case_scene("dam_break_coarse", {"lattice.width=double_double"}));
  first->advance(5);
  const StateRecord state = first->export_state();
  auto second = make_engine(case_scene("dam_break_coarse", {"lattice.width=double_double"}));
  CHECK_THROWS_AS(second->import_state(state), InputError);
}

} // TEST_SUITE
