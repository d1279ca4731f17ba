#include "helpers.hpp"

#include <doctest/doctest.h>
#include <filesystem>

using namespace revsph;

namespace {

const std::string good = R"(# a small valid scene
[scene]
name = "box"
dimension = 2

[domain]
size = [1.0, 1.0]

[particles]
spacing = 0.05

[material]
eos = "liquid"
sound_speed = 10.0

[time]
steps = 10

[[fluid]]
lower = [0.0, 0.0]
upper = [0.5, 0.5]
)";

// The one-line error message for `text` with `overrides`; empty if none.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene_text(text, "scene.toml", overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

void check_one_line(const std::string& message) {
  CHECK_FALSE(message.empty());
  CHECK(message.find('\n') == std::string::npos);
}

} // namespace

TEST_SUITE("scene") {

TEST_CASE("every scene in cases/ parses") {
  for (const auto& entry : std::filesystem::directory_iterator(REVSPH_CASES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    CAPTURE(entry.path().string());
    CHECK_NOTHROW(parse_scene_file(entry.path().string(), {}));
  }
  CHECK_NOTHROW(parse_scene_text(default_scene_text(), "<embedded>", {}));
}

TEST_CASE("a valid scene reads its values in SI units") {
  Scene scene = parse_scene_text(good, "scene.toml", {});
  CHECK(scene.spacing == 0.05);
  CHECK(scene.eos.sound_speed == 10.0);
  CHECK(scene.steps == 10);
  CHECK(scene.fluid.size() == 1);
  CHECK(scene.time_step() == doctest::Approx(0.1 * 3 * 0.05 / 10.0));
}

TEST_CASE("malformed TOML names the file and line") {
  std::string message = error_of(replace(good, "spacing = 0.05", "spacing = = 0.05"));
  check_one_line(message);
  CHECK(message.rfind("scene.toml:10:", 0) == 0);
}

TEST_CASE("an unknown key names file, line and key") {
  std::string message = error_of(replace(good, "spacing = 0.05", "spacing = 0.05\nspacnig = 0.1"));
  check_one_line(message);
  CHECK(message == "scene.toml:11: particles.spacnig: unknown key");
  message = error_of(good + "\n[viscosity]\nalpha = 0.1\n");
  CHECK(message.rfind("scene.toml:23: viscosity: unknown section", 0) == 0);
}

TEST_CASE("a missing file is named") {
  try {
    parse_scene_file("/nonexistent/dir/scene.toml", {});
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()) == "/nonexistent/dir/scene.toml: cannot open the scene file");
  }
}

TEST_CASE("non-physical values name file, line and key") {
  std::string message = error_of(replace(good, "spacing = 0.05", "spacing = -0.05"));
  check_one_line(message);
  CHECK(message.rfind("scene.toml:10: particles.spacing: must be positive", 0) == 0);

  message = error_of(replace(good, "steps = 10", "steps = 10\ndt = 0.0"));
  CHECK(message.rfind("scene.toml:18: time.dt: must be positive", 0) == 0);
  message = error_of(replace(good, "steps = 10", "steps = 10\ndt = -1e-3"));
  CHECK(message.rfind("scene.toml:18: time.dt: must be positive", 0) == 0);

  message = error_of(replace(good, "upper = [0.5, 0.5]", "upper = [0.5, 1.5]"));
  check_one_line(message);
  CHECK(message.rfind("scene.toml:21: fluid[0].upper: lies outside the domain: the box (domain.size) is smaller than its fluid", 0) == 0);

  message = error_of(replace(good, "sound_speed = 10.0", "sound_speed = 0"));
  CHECK(message.rfind("scene.toml:14: material.sound_speed: must be positive", 0) == 0);
  message = error_of(replace(good, "size = [1.0, 1.0]", "size = [1.0]"));
  CHECK(message.rfind("scene.toml:7: domain.size: must be an array of 2 numbers", 0) == 0);
  message = error_of(replace(good, "eos = \"liquid\"", "eos = \"plasma\""));
  CHECK(message.rfind("scene.toml:13: material.eos: unknown equation of state 'plasma'", 0) == 0);
}

TEST_CASE("a sound wave needs a periodic first axis, named at its line") {
  const std::string wave = "[initial]\nvelocity = \"sound_wave\"\namplitude = 0.1\n";
  std::string message = error_of(good + wave);
  check_one_line(message);
  CHECK(message == "scene.toml:23: initial.velocity: sound_wave needs a periodic first axis (domain.periodic)");
  CHECK(error_of(replace(good, "size = [1.0, 1.0]", "size = [1.0, 1.0]\nperiodic = [true, false]") + wave) == "");
}

TEST_CASE("density matching needs the atmosphere it matches") {
  const std::string message = error_of(good + "[initial]\ndensity_matching_sweeps = 10\n");
  check_one_line(message);
  CHECK(message == "scene.toml:23: initial.density_matching_sweeps: needs initial.stratification = \"isothermal\" (the profile it matches)");
}

TEST_CASE("wall layers too few for the kernel support are refused") {
  const std::string walled = replace(good, "size = [1.0, 1.0]", "size = [1.0, 1.0]\nwall_layers = 3");
  CHECK(error_of(walled + "[kernel]\nsupport = 4.0\n") == "");
  const std::string message = error_of(walled + "[kernel]\nsupport = 4.5\n");
  check_one_line(message);
  CHECK(message == "scene.toml:8: domain.wall_layers: must be at least 4 for a kernel support of 4.5 spacings (got 3)");
}

TEST_CASE("--set overrides any value and is validated like the file") {
  Scene scene = parse_scene_text(good, "scene.toml", {"particles.spacing=0.025", "lattice.width=int128", "time.steps=7"});
  CHECK(scene.spacing == 0.025);
  CHECK(scene.lattice.width == Width::int128);
  CHECK_FALSE(scene.lattice.width_automatic);
  CHECK(scene.steps == 7);

  std::string message = error_of(good, {"particles.spacing=-1"});
  check_one_line(message);
  CHECK(message == "--set particles.spacing=-1: particles.spacing: must be positive (got -1)");
  CHECK(error_of(good, {"particles.spacnig=1"}) == "--set particles.spacnig=1: particles.spacnig: unknown key");
  CHECK(error_of(good, {"nonsense"}) == "--set nonsense: expected section.key=value");
  CHECK(error_of(good, {"lattice.width=int24"}).find("lattice.width: unknown width 'int24'") != std::string::npos);
}

TEST_CASE("a time step above the stability estimate is refused, unless the scene says otherwise") {
  std::string message = error_of(good, {"time.courant=0.8"});
  check_one_line(message);
  CHECK(message.find("time.courant: dt = ") != std::string::npos);
  CHECK(message.find("above the stability estimate") != std::string::npos);
  message = error_of(replace(good, "steps = 10", "steps = 10\ndt = 0.1"));
  CHECK(message.rfind("scene.toml:18: time.dt: dt = 0.1 s is above the stability estimate 0.0075 s", 0) == 0);
  CHECK_NOTHROW(parse_scene_text(good, "scene.toml", {"time.courant=0.8", "time.check_stability=false"}));
  // The estimate is the integrator's (bench/stability_map.sh: yoshida4 fails at 0.5 R/c, kahan_li6 holds 0.7).
  CHECK_NOTHROW(parse_scene_text(good, "scene.toml", {"time.courant=0.45"}));
  message = error_of(good, {"time.courant=0.45", "time.integrator=yoshida4"});
  CHECK(message.find("(0.4 R / c for yoshida4)") != std::string::npos);
  CHECK_NOTHROW(parse_scene_text(good, "scene.toml", {"time.courant=0.7", "time.integrator=kahan_li6"}));
  CHECK(error_of(good, {"time.courant=0.75", "time.integrator=kahan_li6"}).find("(0.7 R / c for kahan_li6)") != std::string::npos);
}

TEST_CASE("a forced width too narrow for the scene is refused naming the bits needed") {
  Scene scene = parse_scene_text(good, "scene.toml", {"lattice.width=int32"});
  try {
    make_engine(scene);
    FAIL("int32 accepted");
  } catch (const InputError& error) {
    const std::string message = error.what();
    check_one_line(message);
    CHECK(message.find("lattice.width") != std::string::npos);
    CHECK(message.find("bits") != std::string::npos);
    CHECK(message.find("more than int32 holds (32 bits)") != std::string::npos);
  }
}

} // TEST_SUITE
