// The stratified gas the atmosphere scenes are built on: each particle's
// own entropy constant gives the isothermal profile and its buoyancy
// frequency N = g / sqrt(cp T0).
#include "helpers.hpp"
#include "revsph/atmosphere/conveyor.hpp"
#include "revsph/atmosphere/flow_ramp.hpp"
#include "revsph/atmosphere/sounding.hpp"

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

// The lower layers of the US Standard Atmosphere 1976 (T in K), as in
// cases/common/standard_atmosphere.toml.
Sounding standard_atmosphere() {
  Sounding sounding;
  sounding.enabled = true;
  sounding.height = {0.0, 11000.0, 20000.0, 32000.0};
  sounding.value = {288.15, 216.65, 216.65, 228.65};
  sounding.ground_pressure = 101325.0;
  sounding.prepare(9.81, 287.05, 1.4, 1.0e5);
  return sounding;
}

// |dp/dz + rho g| / (rho g) at z by central differences 1 m apart.
double hydrostatic_residual(const Sounding& sounding, double z, double temperature_offset = 0.0) {
  const double dp_dz = (sounding.pressure(z + 1.0) - sounding.pressure(z - 1.0)) / 2.0;
  const double rho = sounding.pressure(z) / (sounding.gas_constant * (sounding.temperature(z) + temperature_offset));
  return std::fabs(dp_dz + rho * sounding.gravity) / (rho * sounding.gravity);
}

TEST_CASE("a sounding is hydrostatic in closed form, continuous at its levels, and the isothermal profile as a special case") {
  const Sounding standard = standard_atmosphere();
  double worst = 0;
  for (double z = -2500.0; z <= 29000.0; z += 250.0) {
    if (std::fmod(z, 1000.0) == 0.0) continue; // the kinks at the levels
    worst = std::max(worst, hydrostatic_residual(standard, z));
  }
  MESSAGE("standard atmosphere: largest |dp/dz + rho g| / (rho g) = " << worst);
  CHECK(worst < 1e-6); // the central difference's own error, of order (1 m / H)^2
  // The control: the same pressure with a density 1 K off is not in balance.
  CHECK(hydrostatic_residual(standard, 5500.0, 1.0) > 3e-3);
  // The textbook forms: p_s (T/T_s)^(g/(R Gamma)) in the troposphere, then exp(-g dz/(R T)) in the isothermal layer.
  const double tropopause = 101325.0 * std::pow(216.65 / 288.15, 9.81 / (287.05 * 0.0065));
  CHECK(standard.pressure(11000.0) == doctest::Approx(tropopause).epsilon(1e-13));
  CHECK(standard.pressure(15000.0) == doctest::Approx(tropopause * std::exp(-9.81 * 4000.0 / (287.05 * 216.65))).epsilon(1e-13));
  CHECK(standard.temperature(5500.0) == doctest::Approx(288.15 - 0.0065 * 5500.0).epsilon(1e-15));
  for (double level : {11000.0, 20000.0}) {
    CHECK(standard.pressure(std::nextafter(level, 0.0)) == doctest::Approx(standard.pressure(level)).epsilon(1e-14));
  }
  // Beyond the levels the end values hold: isothermal at 288.15 K below the ground.
  CHECK(standard.pressure(-1000.0) == doctest::Approx(101325.0 * std::exp(9.81 * 1000.0 / (287.05 * 288.15))).epsilon(1e-13));
  // N^2 = (g/T)(dT/dz + g/cp): 0.0105 1/s at the ground, 0.0211 1/s in the isothermal stratosphere.
  const double cp = 1.4 * 287.05 / 0.4;
  CHECK(standard.buoyancy_frequency_squared(0.0) == doctest::Approx(9.81 / 288.15 * (-0.0065 + 9.81 / cp)).epsilon(1e-12));
  CHECK(standard.buoyancy_frequency_squared(15000.0) == doctest::Approx(9.81 * 9.81 / (cp * 216.65)).epsilon(1e-12));

  // A constant-T table is the isothermal atmosphere of a scene.
  const Scene isothermal = case_scene("atmosphere_rest");
  Sounding flat;
  flat.height = {0.0, 30000.0};
  flat.value = {250.0, 250.0};
  flat.ground_pressure = isothermal.atmosphere_pressure(0.0);
  flat.prepare(9.81, 287.05, 1.4, 1.0e5);
  for (double z : {-2000.0, 0.0, 7000.0, 26000.0}) {
    CHECK(flat.pressure(z) == doctest::Approx(isothermal.atmosphere_pressure(z)).epsilon(1e-13));
    CHECK(flat.density(z) == doctest::Approx(isothermal.atmosphere_density(z)).epsilon(1e-13));
  }

  // A constant-theta table is the adiabatic atmosphere: dT/dz = -g/cp, N = 0.
  Sounding neutral;
  neutral.potential = true;
  neutral.height = {0.0, 30000.0};
  neutral.value = {300.0, 300.0};
  neutral.ground_pressure = 1.0e5;
  neutral.prepare(9.81, 287.05, 1.4, 1.0e5);
  CHECK(neutral.temperature(0.0) == doctest::Approx(300.0).epsilon(1e-15));
  CHECK(neutral.temperature(8000.0) - neutral.temperature(2000.0) == doctest::Approx(-9.81 / cp * 6000.0).epsilon(1e-10));
  CHECK(neutral.buoyancy_frequency_squared(5000.0) == 0.0);
  // A theta table with a slope: hydrostatic too.
  Sounding stable;
  stable.potential = true;
  stable.height = {0.0, 11000.0, 26000.0};
  stable.value = {288.0, 330.0, 600.0};
  stable.prepare(9.81, 287.05, 1.4, 1.0e5);
  worst = 0;
  for (double z = 250.0; z <= 25750.0; z += 500.0) worst = std::max(worst, hydrostatic_residual(stable, z));
  CHECK(worst < 1e-6);
  CHECK(stable.buoyancy_frequency_squared(5000.0) == doctest::Approx(9.81 * (42.0 / 11000.0) / (288.0 + 42.0 * 5.0 / 11.0)));
}

TEST_CASE("a sounding atmosphere at rest: its particles carry T(z) and N of both layers, and it stays at rest") {
  // The standard atmosphere in the 20 km channel, no wind, dr = 500 m.
  const std::string levels = "sounding.levels=[[0.0, 288.15], [11000.0, 216.65], [20000.0, 216.65], [32000.0, 228.65]]";
  auto engine = make_engine(case_scene("sounding_jet", {levels}));
  const StateRecord state = engine->export_state();
  const Sounding standard = standard_atmosphere();
  double worst_temperature = 0;
  // ln(theta) against z in each layer, away from the walls and the tropopause.
  struct Fit {
    double n = 0, z = 0, ln = 0, zz = 0, zln = 0;
    void add(double height, double value) {
      n += 1, z += height, ln += value, zz += height * height, zln += height * value;
    }
    double slope() const { return (n * zln - z * ln) / (n * zz - z * z); }
  } troposphere, stratosphere;
  for (std::size_t i = 0; i < state.size(); ++i) {
    const double z = state.x[1][i];
    if (state.kind[i] != 0 || z < 3000.0 || z > 23000.0) continue;
    worst_temperature = std::max(worst_temperature, std::fabs(state.temperature[i] - standard.temperature(z)));
    if (z > 4000.0 && z < 9000.0) troposphere.add(z, std::log(state.potential_temperature[i]));
    if (z > 13000.0 && z < 19000.0) stratosphere.add(z, std::log(state.potential_temperature[i]));
  }
  const double n_troposphere = std::sqrt(9.81 * troposphere.slope()), n_stratosphere = std::sqrt(9.81 * stratosphere.slope());
  MESSAGE("interior: max |T - T(z)| = " << worst_temperature << " K; N " << n_troposphere << " and " << n_stratosphere << " 1/s");
  CHECK(worst_temperature < 0.05);
  // The sounding's N at 6.5 km (the middle of the fit) and in the isothermal layer.
  CHECK(n_troposphere == doctest::Approx(std::sqrt(standard.buoyancy_frequency_squared(6500.0))).epsilon(0.01));
  CHECK(n_stratosphere == doctest::Approx(std::sqrt(standard.buoyancy_frequency_squared(15000.0))).epsilon(0.01));
  engine->advance(500);
  MESSAGE("after 500 steps at rest: max speed " << engine->max_speed() << " m/s");
  CHECK(engine->max_speed() < 1e-4); // 3.6e-5 m/s: the relaxation's 3000 steps leave 1.4e-5
  CHECK(roundtrip(*engine, 200).exact);
}

TEST_CASE("a sounding's wind: U(z) at t = 0, the sponge relaxing toward it, walls conveyed at the ground wind, bit-reversible") {
  // trex_sounding on a 60 km channel at dr = 1 km.
  const Scene scene = case_scene("trex_sounding", {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                                   "terrain.half_width=4000.0", "particles.spacing=1000.0",
                                                   "initial.relaxation_steps=200"});
  auto engine = make_engine(scene);
  const StateRecord start = engine->export_state();
  double worst = 0, ground_wall_speed = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start.kind[i] == 0) worst = std::max(worst, std::fabs(start.v[0][i] - scene.sounding.wind_at(start.x[1][i])));
  }
  MESSAGE("t = 0: largest |u - U(z)| = " << worst << " m/s");
  CHECK(worst < 1e-2); // the relaxation's residual, on the wind's 15-35 m/s
  const auto ground_walls = [](const StateRecord& state) {
    std::map<std::uint32_t, double> x;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.kind[i] == 1 && state.x[1][i] < 13000.0) x[static_cast<std::uint32_t>(i)] = state.x[0][i];
    }
    return x;
  };
  const auto before = ground_walls(start);
  CHECK(roundtrip(*engine, 150).exact); // the sponge reaches from 19 km to the lid
  engine->advance(100);
  const auto after = ground_walls(engine->export_state());
  REQUIRE(after.size() == before.size());
  for (const auto& [id, x] : before) {
    double moved = after.at(id) - x;
    if (moved < 0) moved += scene.size[0];
    ground_wall_speed = std::max(ground_wall_speed, moved / (100.0 * scene.time_step()));
  }
  CHECK(ground_wall_speed == doctest::Approx(15.0).epsilon(1e-6));
}

TEST_CASE("a ramped flow start: at rest at t = 0, U s(t) on the way, U after, walls moved U S(t), bit-reversible") {
  // trex_baseline on a 60 km channel at dr = 1 km, the flow ramped over 100 s (63 steps).
  const std::vector<std::string> channel = {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                            "terrain.half_width=4000.0", "particles.spacing=1000.0",
                                            "initial.relaxation_steps=200"};
  std::vector<std::string> ramped = channel;
  ramped.push_back("flow.ramp_time=100.0");
  const Scene scene = case_scene("trex_baseline", ramped);
  const FlowRamp ramp{100.0};
  auto engine = make_engine(scene);
  const auto mean_gas_u = [](const StateRecord& state) {
    double sum = 0;
    std::size_t gas = 0;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.kind[i] != 0) continue;
      sum += state.v[0][i];
      ++gas;
    }
    return sum / static_cast<double>(gas);
  };
  const auto ground_walls = [](const StateRecord& state) {
    std::map<std::uint32_t, double> x;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state.kind[i] == 1 && state.x[1][i] < 13000.0) x[static_cast<std::uint32_t>(i)] = state.x[0][i];
    }
    return x;
  };
  const StateRecord start = engine->export_state();
  const auto walls_before = ground_walls(start);
  CHECK(std::fabs(mean_gas_u(start)) < 1e-6); // at rest: the impulsive start gives 20 m/s here
  CHECK(roundtrip(*engine, 90).exact);        // across the ramp's end, with the sponge
  // Mid-ramp and after: the gas's mean u against U s(t). The sponge, the
  // terrain's drag and the trapezoidal sum of s' each move it by less than 0.2%.
  // The roundtrip has brought the engine back to t = 0.
  for (long long steps : {30LL, 60LL}) {
    engine->advance(steps);
    const StateRecord state = engine->export_state();
    const double t = engine->time();
    const double expected = 20.0 * ramp.fraction(t);
    MESSAGE("at t = " << t << " s: mean u " << mean_gas_u(state) << " m/s, U s(t) = " << expected);
    CHECK(mean_gas_u(state) == doctest::Approx(expected).epsilon(2e-3));
    double worst = 0;
    for (const auto& [id, x] : walls_before) {
      double moved = ground_walls(state).at(id) - x;
      if (moved < 0) moved += scene.size[0];
      worst = std::max(worst, std::fabs(moved - 20.0 * ramp.distance_time(t)));
    }
    CHECK(worst < 1e-6); // m: each wall where U S(t) puts it
  }
  // The same bits on 1 and 2 threads and after a restart in the ramp; the
  // control: another ramp time moves them.
  const ThreadsAndRestart runs = threads_and_restart(scene, 25);
  CHECK(runs.one == runs.two);
  CHECK(runs.restarted == runs.two);
  std::vector<std::string> other = channel;
  other.push_back("flow.ramp_time=110.0");
  auto control = make_engine(case_scene("trex_baseline", other));
  control->advance(50);
  CHECK(control->state_hash() != runs.two);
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

TEST_CASE("a restart from a record without the conveyor's table calibrates as a fresh set-up does") {
  // A restart skips the density matching; a record that lacks the table
  // (snapshots written before they kept it) takes a fresh set-up's.
  const Scene scene = case_scene("trex_baseline", {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                                   "particles.spacing=1000.0", "initial.relaxation_steps=20",
                                                   "initial.density_matching_sweeps=10"});
  auto whole = make_engine(scene);
  whole->advance(40);
  auto first = make_engine(scene);
  first->advance(20);
  StateRecord middle = first->export_state();
  REQUIRE_FALSE(middle.conveyor.empty());
  StateRecord without_table = middle;
  without_table.conveyor = ConveyorTable{};
  auto restarted = make_engine(scene, EngineStart::restart);
  restarted->import_state(std::move(without_table));
  restarted->advance(20);
  CHECK(restarted->state_hash() == whole->state_hash());
  // Control: a table calibrated on other masses (every wall column's mass
  // a millionth heavier) ends on other bits.
  StateRecord other_table = middle;
  for (auto& mass : other_table.conveyor.mass) mass *= 1.0 + 1e-6;
  auto miscalibrated = make_engine(scene, EngineStart::restart);
  miscalibrated->import_state(std::move(other_table));
  miscalibrated->advance(20);
  CHECK(miscalibrated->state_hash() != whole->state_hash());
}
} // TEST_SUITE
