// The reversible particle-scale damping (sph.particle_scale_damping): it
// damps the velocity a particle has beyond the quadratic fit of its
// neighbours', keeps the destroyed bits, and comes back exactly.
#include "helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

using namespace revsph;
using namespace revsph::testing;

namespace {

constexpr double pi = 3.14159265358979323846;

// The T-REX channel of the sponge tests (60 km, dr = 1 km, sponge from
// 19 km at 0.05 1/s, the flow started) with the particle-scale damping.
Scene damped_channel(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"domain.size=[60000.0,26000.0]",    "terrain.crest=30000.0",
                                        "particles.spacing=1000.0",         "initial.relaxation_steps=20",
                                        "initial.density_matching_sweeps=10", "sponge.rate=0.05",
                                        "sph.particle_scale_damping=0.05"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return case_scene("trex_baseline", overrides);
}

// The atmosphere at rest (20 km x 26 km, dr = 500 m), unrelaxed.
Scene rest(double rate, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"initial.relaxation_steps=0", "initial.density_matching_sweeps=10",
                                        "sph.particle_scale_damping=" + std::to_string(rate)};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return case_scene("atmosphere_rest", overrides);
}

// The fraction of a horizontal velocity pattern u(z) = A f(z) that one step
// of the damping removes: both engines start from the state with u = A f(z)
// given to the gas, one damps and one does not, and the difference of their
// x momenta after the step is projected on m f(z) over the gas from 3 to 20
// km (clear of the walls' one-sided neighbourhoods).
// The atmosphere at rest with u = A f(z) given to the gas (A = 0.1 m/s).
std::unique_ptr<Engine> rest_with(double rate, const std::function<double(double)>& pattern, StateRecord* start_out = nullptr,
                                  const std::vector<std::string>& extra = {}) {
  auto engine = make_engine(rest(rate, extra));
  StateRecord start = engine->export_state();
  const double dp = start.quanta.momentum(), amplitude = 0.1; // m/s
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start.kind[i] != 0) continue;
    start.momentum[0][i] = static_cast<int128>(std::llround(start.mass[i] * amplitude * pattern(start.x[1][i]) / dp));
  }
  engine->import_state(start);
  if (start_out) *start_out = start;
  return engine;
}

// The fraction of a horizontal velocity pattern u(z) = A f(z) that one step
// of the damping removes: one engine damps and one does not, from the same
// state, and the difference of their x momenta after the step is projected
// on m A f(z) over the gas from 3 to 20 km (clear of the walls' one-sided
// neighbourhoods).
struct Removed {
  double fraction = 0; // of the pattern, projected
  double net = 0;      // |change of total x momentum| / sum of |changes|
};
Removed removed_by_one_step(const std::function<double(double)>& pattern, const std::vector<std::string>& extra = {}) {
  StateRecord start;
  auto damped = rest_with(0.05, pattern, &start, extra);
  auto plain = rest_with(0.0, pattern);
  damped->advance(1);
  plain->advance(1);
  const StateRecord a = damped->export_state(), b = plain->export_state();
  const double dp = start.quanta.momentum(), amplitude = 0.1;
  double projected = 0.0, norm = 0.0, net = 0.0, gross = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double change = static_cast<double>(b.momentum[0][i] - a.momentum[0][i]);
    net += change;
    gross += std::fabs(change);
    const double z = start.x[1][i];
    if (a.kind[i] != 0 || z < 3000.0 || z > 20000.0) continue;
    const double shape = a.mass[i] * amplitude * pattern(z) / dp;
    projected += static_cast<double>(b.momentum[0][i] - a.momentum[0][i]) * shape;
    norm += shape * shape;
  }
  return {projected / norm, std::fabs(net) / gross};
}

// Rows alternating: no smooth field through the neighbours has it.
double alternating_rows(double z) { return std::cos(pi * std::round(z / 500.0 - 0.5)); }

} // namespace

TEST_SUITE("dissipation") {

TEST_CASE("particle-scale damping: the 2 dr mode loses about rate dt a step, a 6.4 km wave 1% of that") {
  const double per_step = 1.0 - std::exp(-0.05 * rest(0.05).time_step());
  const double spacing = 500.0;
  // Rows alternating: no smooth field through the neighbours has it.
  const Removed by_rows = removed_by_one_step(alternating_rows);
  const double rows = by_rows.fraction;
  // The T-REX wave's vertical wavelength: damped as (k dr)^4.
  const double wave = removed_by_one_step([](double z) { return std::sin(2.0 * pi * z / 6400.0); }).fraction;
  // Control, a 3 dr wave: mostly not smooth on the fit's scale, so damped.
  const double short_wave = removed_by_one_step([&](double z) { return std::sin(2.0 * pi * z / (3.0 * spacing)); }).fraction;
  MESSAGE("removed in one step, in units of 1 - exp(-rate dt) = ", per_step, ": 2 dr rows ", rows / per_step,
          ", 6.4 km wave ", wave / per_step, ", 3 dr wave ", short_wave / per_step,
          "; the rows' total x momentum changes by ", by_rows.net, " of the momentum moved");
  CHECK(rows > 0.5 * per_step);
  CHECK(rows < 2.0 * per_step);
  CHECK(std::fabs(wave) < 0.01 * per_step);
  CHECK(short_wave > 0.3 * per_step); // the bound above can fail
}

TEST_CASE("particle-scale damping of degree 4: the 2 dr mode as fast, a 6.4 km wave far less than with the quadratic") {
  const double per_step = 1.0 - std::exp(-0.05 * rest(0.05).time_step());
  const double spacing = 500.0;
  const std::vector<std::string> quartic = {"sph.particle_scale_order=4"}; // radius 3.5 dr
  const auto wave_shape = [](double z) { return std::sin(2.0 * pi * z / 6400.0); };
  const double rows = removed_by_one_step(alternating_rows, quartic).fraction;
  const double wave = removed_by_one_step(wave_shape, quartic).fraction;
  const double quadratic_wave = removed_by_one_step(wave_shape).fraction;
  // Control: a 3 dr wave is not smooth on the fit's scale either.
  const double short_wave =
      removed_by_one_step([&](double z) { return std::sin(2.0 * pi * z / (3.0 * spacing)); }, quartic).fraction;
  MESSAGE("degree 4, removed in one step, in units of 1 - exp(-rate dt): 2 dr rows ", rows / per_step, ", 6.4 km wave ",
          wave / per_step, " (degree 2: ", quadratic_wave / per_step, "), 3 dr wave ", short_wave / per_step);
  CHECK(rows > 0.5 * per_step);
  CHECK(rows < 2.5 * per_step);
  // A wave damped as (k r_f)^6 instead of (k r_f)^4: on the lattice's
  // ideal neighbourhood 3.5e-4 against 5.0e-3 of the 2 dr rate.
  CHECK(std::fabs(wave) < 0.002 * per_step);
  CHECK(std::fabs(wave) < 0.25 * std::fabs(quadratic_wave));
  CHECK(short_wave > 0.3 * per_step); // the bounds above can fail
}

TEST_CASE("particle-scale damping with the sponge roundtrips exactly at every width that holds it, every step or every 4th, "
          "quadratic or quartic") {
  for (const std::string variant :
       {"lattice.width=int64", "lattice.width=checked128", "sph.particle_scale_interval=4", "sph.particle_scale_order=4"}) {
    CAPTURE(variant);
    auto engine = make_engine(damped_channel({variant}));
    const auto& terms = engine->info().terms;
    CHECK(std::any_of(terms.begin(), terms.end(), [](const std::string& t) {
      return t.find("particle-scale damping") != std::string::npos && t.find("reversible (buffered)") != std::string::npos;
    }));
    CHECK(engine->info().irreversible_terms.empty());
    const std::uint64_t start = engine->state_hash();
    engine->save_reference();
    engine->advance(150);
    const DissipationReport damped = engine->dissipation();
    MESSAGE(variant, ": after 150 steps ", damped.buffer_bits_total, " buffer bits in all, at most ",
            damped.buffer_bits_max_particle, " for one particle");
    CHECK(damped.buffer_bits_total > 0);
    check_comes_back(*engine, 150, start);
  }
}

TEST_CASE("particle-scale damping: the same bits on one and two threads and after a restart; emptied buffers do not come back") {
  const ThreadsAndRestart run = threads_and_restart(damped_channel(), 30);
  CHECK(run.two == run.one);
  CHECK(run.restarted == run.one);
  // It changes the run: the same channel without it.
  auto undamped = make_engine(damped_channel({"sph.particle_scale_damping=0"}));
  undamped->advance(60);
  CHECK(undamped->state_hash() != run.one);
  // The rows of the first test come back exactly; with the buffers emptied
  // at the turn (the control) they do not.
  for (const bool forget : {false, true}) {
    CAPTURE(forget);
    auto engine = rest_with(0.05, alternating_rows);
    engine->save_reference();
    engine->advance(100);
    if (forget) {
      StateRecord turn = engine->export_state();
      for (auto& buffer : turn.sponge_buffer_x) buffer = InformationBuffer();
      for (auto& buffer : turn.sponge_buffer_z) buffer = InformationBuffer();
      engine->import_state(turn);
    }
    engine->flip_momenta();
    engine->advance(100);
    engine->flip_momenta();
    CHECK(engine->compare_to_reference().exact == !forget);
  }
}

} // TEST_SUITE
