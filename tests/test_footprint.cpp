// The particle count and memory estimated from the scene alone, before any
// allocation, against the engine that is then built.
#include "helpers.hpp"
#include "revsph/footprint.hpp"

#include <doctest/doctest.h>

using namespace revsph;
using namespace revsph::testing;

TEST_SUITE("footprint") {

TEST_CASE("the estimated particle counts are those the engine builds") {
  struct Case {
    std::string name;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases = {{"dam_break_coarse", {}},
                                   {"dam_break_coarse", {"particles.spacing=0.05"}},
                                   {"still_water", {}},
                                   {"taylor_green", {}},
                                   {"perturbed_box", {}},
                                   {"acoustic_box", {}}};
  std::vector<double> counts;
  for (const auto& c : cases) {
    CAPTURE(c.name);
    const Scene scene = case_scene(c.name, c.overrides);
    const Footprint footprint = estimate_footprint(scene);
    const auto engine = make_engine(scene);
    CHECK(footprint.fluid_particles == static_cast<double>(engine->info().fluid_particles));
    CHECK(footprint.wall_particles == static_cast<double>(engine->info().wall_particles));
    CHECK(footprint.cells == static_cast<double>(engine->info().cells));
    counts.push_back(footprint.particles());
  }
  // Control: the scenes differ, so equal counts above are not one constant.
  CHECK(counts[0] != counts[1]);
  CHECK(counts[0] != counts[2]);
}

TEST_CASE("a scene beyond the memory is refused before anything is allocated, naming count and bytes") {
  const Scene fine = case_scene("dam_break_coarse", {"particles.spacing=0.000003"});
  const Footprint footprint = estimate_footprint(fine);
  CHECK(footprint.particles() > 1e11);
  CHECK(footprint.bytes > 1e13);
  std::string message;
  try {
    check_footprint(fine);
  } catch (const InputError& error) {
    message = error.what();
  }
  CHECK(message.find("the scene needs 222236111145 particles") != std::string::npos);
  CHECK(message.find("TB of memory") != std::string::npos);
  CHECK(message.find(" available (") != std::string::npos);
  // Control: the scene as shipped passes.
  CHECK_NOTHROW(check_footprint(case_scene("dam_break_coarse")));
}

TEST_CASE("byte counts are written with decimal prefixes") {
  CHECK(byte_text(512) == "512 B");
  CHECK(byte_text(1.5e9) == "1.5 GB");
  CHECK(byte_text(2.5e13) == "25 TB");
}

} // TEST_SUITE
