// The stratified gas the atmosphere scenes are built on: each particle's
// own entropy constant gives the isothermal profile and its buoyancy
// frequency N = g / sqrt(cp T0).
#include "helpers.hpp"
#include "revsph/atmosphere/conveyor.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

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
  CHECK(engine->info().setup_steps.size() == 2); // density matching, relaxation
  CHECK(roundtrip(*engine, 300).exact);
}

TEST_CASE("over the ridge, density matching puts the start in the discrete equilibrium") {
  // At rest over the T-REX ridge on a 60 km channel at dr = 1 km, no
  // relaxation. The kernel averages the convex exp(-z/H) profile, so the
  // lattice's SPH density stands above rho(z) everywhere (1.7% here, 0.45%
  // at the scene's 500 m): the lift beta B/(H rho) falls short of g and the
  // gas starts to move. With the gas masses matched each particle's density
  // is rho(z) and its pressure the background. At beta = 1 that is the
  // discrete equilibrium; the scenes' beta = 0.995 leaves 0.5% of B in the
  // pair force, which the sheared lattice does not balance exactly (that
  // part is the relaxation's), so beta is pinned to 1 here.
  const auto start_of = [](long long sweeps) {
    // trex_reversible: the ridge without the sponge, so a roundtrip is exact.
    return make_engine(case_scene("trex_reversible", {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                                      "particles.spacing=1000.0", "initial.relaxation_steps=0",
                                                      "flow.velocity=0.0", "material.background_pressure_fraction=1.0",
                                                      "initial.density_matching_sweeps=" + std::to_string(sweeps)}));
  };
  const auto density_error = [](const StateRecord& state) {
    double worst = 0;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.kind[i] != 0) continue;
      worst = std::max(worst, std::fabs(state.density[i] / (1.393 * std::exp(-state.x[1][i] * 9.81 / (287.05 * 250.0))) - 1.0));
    }
    return worst;
  };
  auto plain = start_of(0);
  auto matched = start_of(1000);
  const StateRecord plain_start = plain->export_state();
  const StateRecord matched_start = matched->export_state();
  const double plain_error = density_error(plain_start);
  const double matched_error = density_error(matched_start);
  // The correction must stay smooth. With the walls' masses left as they
  // were, the gas next to them took a row-by-row pattern of +-1% to make up
  // for them, and on the 100 km proxy the particle-scale noise of w at 4 h
  // was 8 times that of the unmatched start (docs/atmosphere.md).
  double low = 2, high = 0;
  for (std::size_t i = 0; i < matched_start.size(); ++i) {
    const double ratio = matched_start.mass[i] / plain_start.mass[i];
    low = std::min(low, ratio);
    high = std::max(high, ratio);
  }
  CHECK(matched->info().setup_steps.size() == 1);
  plain->advance(100);
  matched->advance(100);
  MESSAGE("max |rho/rho(z) - 1|: ", plain_error, " plain, ", matched_error, " matched; matched/plain mass ", low, " to ",
          high, "; max speed after 100 steps: ", plain->max_speed(), " m/s plain, ", matched->max_speed(), " m/s matched");
  CHECK(plain_error > 1e-3);
  CHECK(matched_error < 1e-6);
  CHECK(high / low - 1.0 < 2e-3);
  // 100 free steps (158 s at dt 1.58 s): the residual imbalance g x error
  // accelerates the gas; matched, what is left is the lattice's rounding.
  CHECK(matched->max_speed() < 1e-3 * plain->max_speed());
  CHECK(roundtrip(*matched, 100).exact);
}

TEST_CASE("a conveyed wall particle takes the t = 0 values of the place it has reached") {
  // Two layers of four columns, spacing 1 m, a 4 m channel; ids out of order.
  std::vector<WallConveyor::Site> sites;
  for (std::size_t row = 0; row < 2; ++row) {
    for (std::size_t column = 0; column < 4; ++column) {
      const double value = 10.0 * static_cast<double>(row) + static_cast<double>(column);
      sites.push_back({7 - (row * 4 + column), column + 0.5, -0.5 - static_cast<double>(row), 1.0 + value, 100.0 + value});
    }
  }
  const WallConveyor conveyor(sites, 8, 1.0, 4.0);
  // id 7 is row 0, column 0; id 2 is row 1, column 1.
  CHECK(conveyor.at(7, 0.0).mass == 1.0);
  CHECK(conveyor.at(2, 0.0).constant == 111.0);
  CHECK(conveyor.at(7, 2.0).mass == 3.0);          // two columns on
  CHECK(conveyor.at(7, 3.0).mass == 4.0);
  CHECK(conveyor.at(7, 4.0).mass == 1.0);          // once round the channel
  CHECK(conveyor.at(7, -1.0).mass == 4.0);         // backward, wrapped
  CHECK(conveyor.at(2, 0.25).mass == doctest::Approx(0.75 * 12.0 + 0.25 * 13.0));
  CHECK(conveyor.at(2, 2.5).constant == doctest::Approx(0.5 * 113.0 + 0.5 * 110.0)); // between the last and first column
  // A channel that is not a whole number of spacings: the setup's columns
  // are 4.2/4 = 1.05 m apart, and so are the conveyor's.
  std::vector<WallConveyor::Site> stretched = sites;
  for (auto& site : stretched) site.x *= 1.05;
  const WallConveyor wider(stretched, 8, 1.0, 4.2);
  CHECK(wider.at(7, 2.1).mass == doctest::Approx(3.0));
  CHECK(wider.at(7, 1.575).mass == doctest::Approx(2.5));
  sites.pop_back();
  CHECK_THROWS_AS(WallConveyor(sites, 8, 1.0, 4.0), std::logic_error); // a gap in a layer
}

TEST_CASE("conveyed over the ridge, the ground's wall keeps the rest pressure of the place it reaches") {
  // A 60 km channel at dr = 1 km with the T-REX ridge. Conveyed with the
  // values it had at t = 0, a wall particle lifted by dh stood up to
  // 17 Pa/m x dh off the rest pressure of its new place
  // (docs/atmosphere.md, "Conveyed walls"); with the values of the place it differs from
  // it only by what the moving gas above does to its density.
  const double spacing = 1000.0;
  // Support 4 dr (the scene has 5): the deepest layer is then out of the
  // gas's reach and the next sees it through the kernel's far tail (W 1.6%
  // of its peak), so they show the conveyor's calibration alone. At 5 dr
  // they feel the moving gas (9% of peak) and give 107 Pa.
  const Scene scene = case_scene("trex_baseline", {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                                   "particles.spacing=1000.0", "initial.relaxation_steps=200",
                                                   "kernel.support=4.0"});
  auto engine = make_engine(scene);
  const auto ground_wall = [&](const StateRecord& state, std::size_t i) { return state.kind[i] == 1 && state.x[1][i] < 13000.0; };
  const auto layer = [&](const StateRecord& state, std::size_t i) {
    return std::llround(state.x[1][i] - scene.terrain.elevation(state.x[0][i]));
  };
  // The rest pressure at t = 0 by layer and column.
  const StateRecord start = engine->export_state();
  const std::size_t columns = 60;
  std::map<long long, std::vector<double>> rest;
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (!ground_wall(start, i)) continue;
    auto& row = rest[layer(start, i)];
    row.resize(columns);
    row[static_cast<std::size_t>(std::llround(start.x[0][i] / spacing - 0.5))] = start.pressure[i];
  }
  REQUIRE(rest.size() == 4);
  engine->advance(400); // 10 km of conveying: a wall particle is lifted or lowered by up to 67 m
  const StateRecord later = engine->export_state();
  double worst = 0, worst_deep = 0; // all four layers; the two more than 2 dr down
  for (std::size_t i = 0; i < later.size(); ++i) {
    if (!ground_wall(later, i)) continue;
    const double place = later.x[0][i] / spacing - 0.5;
    const double whole = std::floor(place);
    const auto wrapped = (static_cast<long long>(whole) + static_cast<long long>(columns)) % static_cast<long long>(columns);
    const std::size_t here = static_cast<std::size_t>(wrapped);
    const auto& row = rest.at(layer(later, i));
    const double expected = (1.0 - (place - whole)) * row[here] + (place - whole) * row[(here + 1) % columns];
    worst = std::max(worst, std::abs(later.pressure[i] - expected));
    if (layer(later, i) < -2 * spacing) worst_deep = std::max(worst_deep, std::abs(later.pressure[i] - expected));
  }
  MESSAGE("ground wall after 10 km: largest |P - rest P of the place| = ", worst, " Pa, ", worst_deep,
          " Pa more than 2 dr down");
  // Flat-ground values gave 1327 Pa here. The deep layers see little gas:
  // what is left there is the linear weighting between columns. The upper
  // ones feel the wave's pressure at the ground, rho0 U N h_m = 55 Pa, a few
  // times over.
  CHECK(worst_deep < 40.0);
  CHECK(worst < 300.0);
}
} // TEST_SUITE
