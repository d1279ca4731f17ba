// The reversible Rayleigh sponge and lateral relaxation zones: damping that
// keeps the bits it destroys in per-particle information buffers, so a
// damped run comes back exactly.
#include "helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace revsph;
using namespace revsph::testing;

namespace {

// A 60 km T-REX channel at dr = 1 km with its sponge from 19 km, a short
// relaxation, and the flow started: a third of the gas is in the sponge.
Scene damped_channel(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0",
                                        "particles.spacing=1000.0",      "initial.relaxation_steps=20",
                                        "initial.density_matching_sweeps=10", "sponge.rate=0.05"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return case_scene("trex_baseline", overrides);
}

// The same channel with relaxation zones 8 km wide at its ends (the crest
// at 30 km stays two half widths clear of them).
Scene zoned_channel(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> overrides = {"lateral_zones.width=8000.0", "lateral_zones.rate=0.05"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  Scene scene = damped_channel(overrides);
  return scene;
}

// Largest |difference| of any momentum component between two states, over
// the particles that `select` picks by their record index.
template <class Select>
int128 largest_momentum_difference(const StateRecord& a, const StateRecord& b, Select select) {
  int128 largest = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!select(i)) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const int128 d = a.momentum[axis][i] - b.momentum[axis][i];
      largest = std::max(largest, d < 0 ? -d : d);
    }
  }
  return largest;
}

} // namespace

TEST_SUITE("dissipation") {

TEST_CASE("the sponge is reversible by default and info says so; sponge.reversible = false is listed as irreversible") {
  auto buffered = make_engine(damped_channel());
  CHECK(buffered->info().irreversible_terms.empty());
  const auto& terms = buffered->info().terms;
  CHECK(std::any_of(terms.begin(), terms.end(), [](const std::string& t) { return t.find("reversible (buffered)") != std::string::npos; }));
  auto plain = make_engine(damped_channel({"sponge.reversible=false"}));
  REQUIRE(plain->info().irreversible_terms.size() == 1);
  CHECK(plain->info().irreversible_terms[0].find("irreversible") != std::string::npos);
}

TEST_CASE("a damped channel roundtrips exactly, buffers included, at every width that holds it") {
  for (const std::string width : {"int64", "int128", "checked128"}) {
    CAPTURE(width);
    auto engine = make_engine(damped_channel({"lattice.width=" + width}));
    const std::uint64_t start = engine->state_hash();
    engine->save_reference();
    engine->advance(200);
    const DissipationReport damped = engine->dissipation();
    MESSAGE(width, ": after 200 steps ", damped.buffer_bits_total, " buffer bits in all, at most ",
            damped.buffer_bits_max_particle, " for one particle, ", damped.damped_particle_steps, " damped particle-steps");
    CHECK(damped.buffered);
    CHECK(damped.damped_particle_steps > 0);
    CHECK(damped.buffer_bits_total > 0);
    CHECK(engine->compare_to_reference().buffers_differing > 0); // the buffers are state: they differ mid-run
    check_comes_back(*engine, 200, start);
    CHECK(engine->dissipation().damped_particle_steps == 0);
  }
}

TEST_CASE("control: the irreversible sponge does not come back") {
  auto engine = make_engine(damped_channel({"sponge.reversible=false"}));
  CHECK(!engine->dissipation().buffered);
  CHECK(!roundtrip(*engine, 200).exact);
}

TEST_CASE("the buffered damping is the irreversible one to within three lattice units per component and step") {
  // One step from the same state: positions are the same (the damping acts
  // after the drift); momenta differ by the rounding of m U (0.5), the keep
  // factor's 2^-32 grid and its interpolation, and floor-with-digit against
  // round (1).
  // No relaxation: it damps with the scene's sponge too, so the two would
  // start from different relaxed states.
  auto buffered = make_engine(damped_channel({"initial.relaxation_steps=0"}));
  auto plain = make_engine(damped_channel({"initial.relaxation_steps=0", "sponge.reversible=false"}));
  {
    const StateRecord a = buffered->export_state(), b = plain->export_state();
    CHECK((a.position[0] == b.position[0] && a.position[1] == b.position[1] && a.momentum[0] == b.momentum[0] &&
           a.momentum[1] == b.momentum[1])); // the same start
  }
  buffered->advance(1);
  plain->advance(1);
  const StateRecord a = buffered->export_state();
  const StateRecord b = plain->export_state();
  int128 largest_momentum = 0, largest_position = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      int128 dp = a.momentum[axis][i] - b.momentum[axis][i];
      int128 dq = a.position[axis][i] - b.position[axis][i];
      largest_momentum = std::max(largest_momentum, dp < 0 ? -dp : dp);
      largest_position = std::max(largest_position, dq < 0 ? -dq : dq);
    }
  }
  MESSAGE("largest momentum difference after one damped step: ", decimal(largest_momentum), " lattice units");
  CHECK(largest_position == 0);
  CHECK(largest_momentum <= 3);
  CHECK(buffered->state_hash() != plain->state_hash()); // the buffers differ, and so does the hash
}

TEST_CASE("the damped channel gives the same bits on one and two threads, and restarts exactly") {
  const ThreadsAndRestart run = threads_and_restart(damped_channel(), 30);
  CHECK(run.two == run.one);
  CHECK(run.restarted == run.one);
  // Control: a state without its buffers is refused.
  StateRecord stripped = run.middle;
  stripped.sponge_buffer_x.clear();
  stripped.sponge_buffer_z.clear();
  auto refusing = make_engine(damped_channel(), EngineStart::restart);
  CHECK_THROWS_AS(refusing->import_state(stripped), InputError);
}

TEST_CASE("lateral zones damp only near the channel's ends, within three lattice units of their irreversible form") {
  // One step from the same unrelaxed state, with and without the zones: the
  // gas farther than the zones' width from both ends is untouched by them.
  auto zoned = make_engine(zoned_channel({"initial.relaxation_steps=0"}));
  auto sponge_only = make_engine(damped_channel({"initial.relaxation_steps=0"}));
  auto plain = make_engine(zoned_channel({"initial.relaxation_steps=0", "sponge.reversible=false", "lateral_zones.reversible=false"}));
  const auto& zone_terms = zoned->info().terms;
  CHECK(std::any_of(zone_terms.begin(), zone_terms.end(), [](const std::string& t) {
    return t.find("lateral relaxation zones") != std::string::npos && t.find("reversible (buffered)") != std::string::npos;
  }));
  REQUIRE(plain->info().irreversible_terms.size() == 2);
  CHECK(plain->info().irreversible_terms[1].find("lateral relaxation zones") != std::string::npos);
  zoned->advance(1);
  sponge_only->advance(1);
  plain->advance(1);
  const StateRecord a = zoned->export_state(), b = sponge_only->export_state(), c = plain->export_state();
  auto distance_to_end = [&](std::size_t i) { return std::min(a.x[0][i], 60000.0 - a.x[0][i]); };
  auto fluid = [&](std::size_t i) { return a.kind[i] == 0; };
  CHECK(largest_momentum_difference(a, b, [&](std::size_t i) { return fluid(i) && distance_to_end(i) > 8000.0; }) == 0);
  CHECK(largest_momentum_difference(a, b, [&](std::size_t i) { return fluid(i) && distance_to_end(i) < 4000.0; }) > 0);
  const int128 against_irreversible = largest_momentum_difference(a, c, fluid);
  MESSAGE("largest momentum difference, buffered against irreversible zones, one step: ", decimal(against_irreversible));
  CHECK(against_irreversible <= 3);
  CHECK(zoned->dissipation().damped_particle_steps > sponge_only->dissipation().damped_particle_steps);
}

TEST_CASE("a channel with lateral zones and its sponge roundtrips exactly; the irreversible zones do not") {
  auto engine = make_engine(zoned_channel());
  const std::uint64_t start = engine->state_hash();
  engine->save_reference();
  engine->advance(200);
  CHECK(engine->dissipation().buffer_bits_total > 0);
  engine->flip_momenta();
  engine->advance(200);
  engine->flip_momenta();
  CHECK(engine->compare_to_reference().exact);
  CHECK(engine->state_hash() == start);
  CHECK(engine->dissipation().buffer_bits_total == 0);
  auto plain = make_engine(zoned_channel({"sponge.reversible=false", "lateral_zones.reversible=false"}));
  CHECK(!roundtrip(*plain, 200).exact);
}

TEST_CASE("lateral zones: restart in the middle gives the uninterrupted hash on one and two threads") {
  const ThreadsAndRestart run = threads_and_restart(zoned_channel(), 30);
  CHECK(run.two == run.one);
  CHECK(run.restarted == run.one);
}

TEST_CASE("the pair viscosity keeps total momentum to the bit, changes nothing at alpha = 0, and info lists it") {
  // One step from the same state with and without the viscosity: positions
  // agree (it acts after the drift), the momenta differ, their sum does not.
  auto viscous = make_engine(case_scene("dam_break_coarse", {"sph.viscosity=0.5"}));
  auto inviscid = make_engine(case_scene("dam_break_coarse", {}));
  const auto& terms = viscous->info().terms;
  CHECK(std::any_of(terms.begin(), terms.end(), [](const std::string& t) {
    return t.find("pairwise artificial viscosity") != std::string::npos && t.find("reversible (buffered)") != std::string::npos;
  }));
  CHECK(viscous->info().irreversible_terms.empty());
  viscous->advance(1);
  inviscid->advance(1);
  const StateRecord a = viscous->export_state(), b = inviscid->export_state();
  CHECK(a.position[0] == b.position[0]);
  CHECK(a.position[1] == b.position[1]);
  CHECK(largest_momentum_difference(a, b, [](std::size_t) { return true; }) > 0);
  for (int axis = 0; axis < 2; ++axis) {
    int128 sum_a = 0, sum_b = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sum_a += a.momentum[axis][i];
      sum_b += b.momentum[axis][i];
    }
    CHECK(decimal(sum_a) == decimal(sum_b));
  }
  CHECK(viscous->dissipation().buffer_bits_total > 0);
  auto off = make_engine(case_scene("dam_break_coarse", {"sph.viscosity=0.0"}));
  off->advance(1);
  CHECK(off->phase_space_hash() == inviscid->phase_space_hash()); // the scene texts differ
}

TEST_CASE("a viscous dam break roundtrips exactly at every width that holds it, the same on one and two threads") {
  for (const std::string width : {"int64", "checked128"}) {
    CAPTURE(width);
    auto engine = make_engine(case_scene("dam_break_coarse", {"sph.viscosity=0.5", "lattice.width=" + width}));
    const std::uint64_t start = engine->state_hash();
    engine->save_reference();
    engine->advance(150);
    const DissipationReport damped = engine->dissipation();
    MESSAGE(width, ": after 150 viscous steps ", damped.buffer_bits_total, " buffer bits in all, at most ",
            damped.buffer_bits_max_particle, " for one particle, ", damped.damped_particle_steps, " damped pair-steps");
    CHECK(damped.buffer_bits_total > 0);
    engine->flip_momenta();
    engine->advance(150);
    engine->flip_momenta();
    CHECK(engine->compare_to_reference().exact);
    CHECK(engine->state_hash() == start);
    CHECK(engine->dissipation().buffer_bits_total == 0);
  }
  const ThreadsAndRestart run = threads_and_restart(case_scene("dam_break_coarse", {"sph.viscosity=0.5"}), 30);
  CHECK(run.two == run.one);
  CHECK(run.restarted == run.one);
  // Control: the same roundtrip with its buffers emptied at the turn does not come back.
  auto forgetful = make_engine(case_scene("dam_break_coarse", {"sph.viscosity=0.5"}));
  forgetful->save_reference();
  forgetful->advance(150);
  StateRecord turn = forgetful->export_state();
  for (auto& buffer : turn.sponge_buffer_x) buffer = InformationBuffer();
  for (auto& buffer : turn.sponge_buffer_z) buffer = InformationBuffer();
  forgetful->import_state(turn);
  forgetful->flip_momenta();
  forgetful->advance(150);
  forgetful->flip_momenta();
  CHECK_FALSE(forgetful->compare_to_reference().exact);
}

TEST_CASE("a restart moves the record's information buffers into the state; a record the caller keeps is copied") {
  // The large buffers (past the inline 128 bits) are heap values: moved,
  // the record is left without them, so a restart holds one copy.
  const Scene scene = damped_channel();
  auto engine = make_engine(scene);
  const long long steps = 1200; // the largest buffers pass 128 bits after about 700 steps here
  engine->advance(steps);
  const StateRecord exported = engine->export_state();
  auto heap_buffers = [](const StateRecord& record) {
    std::size_t count = 0;
    for (const auto* buffers : {&record.sponge_buffer_x, &record.sponge_buffer_z}) {
      count += static_cast<std::size_t>(std::count_if(buffers->begin(), buffers->end(),
                                                      [](const InformationBuffer& buffer) { return !buffer.is_inline(); }));
    }
    return count;
  };
  const std::size_t large = heap_buffers(exported);
  MESSAGE(large, " buffers past 128 bits after ", steps, " damped steps, the largest ", engine->dissipation().buffer_bits_max_particle, " bits");
  REQUIRE(large > 0);
  StateRecord handed_over = exported;
  auto restarted = make_engine(scene, EngineStart::restart);
  restarted->import_state(std::move(handed_over));
  CHECK(heap_buffers(handed_over) == 0);
  const StateRecord again = restarted->export_state();
  CHECK(again.sponge_buffer_x == exported.sponge_buffer_x);
  CHECK(again.sponge_buffer_z == exported.sponge_buffer_z);
  CHECK(restarted->state_hash() == engine->state_hash());
  // Control: imported from a record the caller keeps, the record stays whole.
  auto from_kept = make_engine(scene, EngineStart::restart);
  from_kept->import_state(exported);
  CHECK(heap_buffers(exported) == large);
  CHECK(from_kept->state_hash() == engine->state_hash());
}

} // TEST_SUITE
