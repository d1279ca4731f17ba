// The stratified gas the atmosphere scenes are built on: each particle's
// own entropy constant gives the isothermal profile and its buoyancy
// frequency N = g / sqrt(cp T0).
#include "helpers.hpp"

#include <doctest/doctest.h>

using namespace revsph;
using namespace revsph::testing;

TEST_SUITE("atmosphere") {

TEST_CASE("the isothermal atmosphere has T0 = 250 K and N = 0.0196 1/s from its particles") {
  auto engine = make_engine(case_scene("atmosphere_rest", {"initial.relaxation_steps=0"}));
  StateRecord state = engine->export_state();
  REQUIRE(!state.temperature.empty());
  // Interior fluid particles, away from the ground and lid layers.
  double sum_z = 0, sum_ln = 0, sum_zz = 0, sum_zln = 0, n = 0, worst_temperature = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    const double z = state.x[1][i];
    if (state.kind[i] != 0 || z < 3000.0 || z > 23000.0) continue;
    worst_temperature = std::max(worst_temperature, std::fabs(state.temperature[i] - 250.0));
    const double ln_theta = std::log(state.potential_temperature[i]);
    sum_z += z;
    sum_ln += ln_theta;
    sum_zz += z * z;
    sum_zln += z * ln_theta;
    n += 1;
  }
  const double slope = (n * sum_zln - sum_z * sum_ln) / (n * sum_zz - sum_z * sum_z); // d ln(theta)/dz
  const double buoyancy_frequency = std::sqrt(9.81 * slope);
  MESSAGE("interior: max |T - 250 K| = " << worst_temperature << " K, N = " << buoyancy_frequency << " 1/s");
  CHECK(worst_temperature < 2.5); // 1% of T0: SPH density of the initial lattice against the exact profile
  CHECK(buoyancy_frequency == doctest::Approx(9.81 / std::sqrt(1004.675 * 250.0)).epsilon(0.02));
}

TEST_CASE("the atmosphere's free run is bit-reversible") {
  auto engine = make_engine(case_scene("atmosphere_rest", {"initial.relaxation_steps=200", "initial.relaxation_damping=0.02"}));
  CHECK(engine->info().irreversible_terms.empty());
  CHECK(engine->info().setup_steps.size() == 1);
  CHECK(roundtrip(*engine, 300).exact);
}

} // TEST_SUITE
