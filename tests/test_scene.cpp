#include "helpers.hpp"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <toml++/toml.h>
#include <unistd.h>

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

// The one-line error of a scene file, or "" when it parses.
std::string file_error_of(const std::string& path) {
  try {
    parse_scene_file(path, {});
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

// A scene text with these overrides is refused with one line that holds `expected`.
void check_refused(const std::string& text, const std::vector<std::string>& overrides, const std::string& expected) {
  const std::string message = error_of(text, overrides);
  check_one_line(message);
  CHECK_MESSAGE(message.find(expected) != std::string::npos, message);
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
  CHECK(message == "scene.toml:23: initial.density_matching_sweeps: needs initial.stratification = \"isothermal\" or \"sounding\" (the profile it matches)");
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
  // The estimate is the integrator's (bench/stability_map/stability_map.sh: yoshida4 fails at 0.5 R/c, kahan_li6 holds 0.7).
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

namespace {

struct DocumentedKey {
  std::string section, key, value; // value: TOML text, the documented default when it is a literal
};

// The keys docs/scene-format.md documents, with the section its heading
// (or a "section.key" name) gives them.
std::vector<DocumentedKey> documented_keys() {
  std::ifstream in(std::string(REVSPH_CASES_DIR) + "/../docs/scene-format.md");
  REQUIRE(in);
  std::vector<DocumentedKey> keys;
  std::string section;
  const std::regex heading(R"(^## \[\[?([a-z_]+)\]?\])");
  const std::regex row(R"(^\| `([a-z_.]+)` \| ([^|]*)\|)");
  const std::regex literal(R"(^`([^`]*)` *$)");
  for (std::string line; std::getline(in, line);) {
    std::smatch match;
    if (std::regex_search(line, match, heading)) {
      section = match[1];
    } else if (line.rfind("## ", 0) == 0) {
      section.clear();
    } else if (!section.empty() && std::regex_search(line, match, row)) {
      DocumentedKey entry{section, match[1], "1"};
      if (auto dot = entry.key.find('.'); dot != std::string::npos) {
        entry.section = entry.key.substr(0, dot);
        entry.key = entry.key.substr(dot + 1);
      }
      std::string fallback = match[2];
      fallback.erase(fallback.find_last_not_of(' ') + 1);
      std::smatch value;
      if (std::regex_search(fallback, value, literal)) {
        try {
          (void)toml::parse("v = " + value[1].str()); // throws when not a TOML value
          entry.value = value[1];
        } catch (const toml::parse_error&) {
        }
      }
      keys.push_back(entry);
    }
  }
  return keys;
}

// `text` with section.key = value set (in the first [[fluid]] block for fluid).
std::string with_key(const std::string& text, const DocumentedKey& entry) {
  toml::table document = toml::parse(text);
  toml::table value = toml::parse("v = " + entry.value);
  toml::table* table = nullptr;
  if (entry.section == "fluid") {
    table = document["fluid"].as_array()->get(0)->as_table();
  } else {
    if (!document.contains(entry.section)) document.insert(entry.section, toml::table{});
    table = document[entry.section].as_table();
  }
  table->insert_or_assign(entry.key, *value.get("v"));
  std::ostringstream out;
  out << document;
  return out.str();
}

} // namespace

TEST_CASE("every key docs/scene-format.md documents is known to the parser in the section the doc names") {
  const std::vector<DocumentedKey> keys = documented_keys();
  CHECK(keys.size() > 50);
  // Bases: every scene in cases/ (as resolved over its base scenes), and
  // each equation of state.
  std::vector<std::string> bases;
  for (const auto& entry : std::filesystem::directory_iterator(REVSPH_CASES_DIR)) {
    if (entry.path().extension() == ".toml") bases.push_back(parse_scene_file(entry.path().string(), {}).source_text);
  }
  bases.push_back(replace(good, "eos = \"liquid\"", "eos = \"isothermal\""));
  bases.push_back(replace(replace(good, "eos = \"liquid\"", "eos = \"ideal_gas\""), "sound_speed = 10.0", "pressure = 1e5"));
  int accepted = 0;
  for (const auto& entry : keys) {
    for (std::size_t b = 0; b < bases.size(); ++b) {
      const std::string message = error_of(with_key(bases[b], entry));
      const std::string unknown = entry.section + "." + entry.key + ": unknown key";
      if (message.find(unknown) != std::string::npos || message.find(entry.section + ": unknown section") != std::string::npos) {
        FAIL_CHECK(entry.section << "." << entry.key << " = " << entry.value << " in base " << b << ": " << message);
      }
      accepted += message.empty();
    }
  }
  CHECK(accepted > 100); // most documented defaults are also valid values
  // Control: an undocumented key is refused by the same check.
  const std::string made_up = error_of(with_key(good, {"material", "no_such_key", "1"}));
  CHECK(made_up.find("material.no_such_key: unknown key") != std::string::npos);
}

TEST_CASE("lateral zones: a periodic channel, clear of the crest, one reversibility with the sponge") {
  const std::string trex = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string(), {}).source_text;
  const Scene zoned = parse_scene_text(trex, "trex.toml", {"lateral_zones.width=40000.0"});
  CHECK(zoned.lateral_zones.enabled);
  CHECK(zoned.lateral_zones.width == 40000.0);
  CHECK(zoned.lateral_zones.rate == 0.005);
  CHECK(zoned.lateral_zones.length == 400000.0);
  CHECK(zoned.lateral_zones.damping_rate(0.0) == doctest::Approx(0.005));
  CHECK(zoned.lateral_zones.damping_rate(20000.0) == doctest::Approx(0.0025));
  CHECK(zoned.lateral_zones.damping_rate(390000.0) == doctest::Approx(zoned.lateral_zones.damping_rate(10000.0)));
  CHECK(zoned.lateral_zones.damping_rate(40000.0) == 0.0);
  CHECK_FALSE(parse_scene_text(trex, "trex.toml", {}).lateral_zones.enabled);
  auto refused = [&](const std::vector<std::string>& overrides, const std::string& expected) {
    check_refused(trex, overrides, expected);
  };
  refused({"lateral_zones.width=20000.0", "terrain.crest=30000.0"}, "lateral_zones.width: the zones reach within two terrain half widths of the crest");
  refused({"lateral_zones.width=120000.0", "terrain.crest=0.0"}, "lateral_zones.width: must lie in (0, a quarter of domain.size along x)");
  refused({"lateral_zones.width=-1.0"}, "lateral_zones.width: must lie in (0, a quarter");
  refused({"lateral_zones.rate=2.0"}, "lateral_zones.rate: rate x dt must stay below 1");
  refused({"lateral_zones.reversible=false"}, "lateral_zones.reversible: must equal sponge.reversible");
  CHECK(error_of(good + "[lateral_zones]\nwidth = 0.1\n") ==
        "scene.toml:23: lateral_zones.width: lateral zones need a periodic x axis (domain.periodic)");
  CHECK(error_of(trex, {"lateral_zones.reversible=false", "sponge.reversible=false"}) == "");
}

TEST_CASE("sph.particle_scale_damping: its keys, and the scenes it is refused in") {
  const std::string trex = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string(), {}).source_text;
  const Scene damped = parse_scene_text(trex, "trex.toml", {"sph.particle_scale_damping=0.01", "sph.particle_scale_interval=8"});
  CHECK(damped.particle_scale_damping == 0.01);
  CHECK(damped.particle_scale_radius == 2.5);
  CHECK(damped.particle_scale_order == 2);
  CHECK(damped.particle_scale_interval == 8);
  // The quartic fit's own default radius, and a radius given beside it.
  const Scene quartic = parse_scene_text(trex, "trex.toml", {"sph.particle_scale_damping=0.01", "sph.particle_scale_order=4"});
  CHECK(quartic.particle_scale_order == 4);
  CHECK(quartic.particle_scale_radius == 3.5);
  CHECK(parse_scene_text(trex, "trex.toml", {"sph.particle_scale_order=4", "sph.particle_scale_radius=4.0"}).particle_scale_radius == 4.0);
  CHECK(parse_scene_text(trex, "trex.toml", {}).particle_scale_damping == 0.0);
  auto refused = [&](const std::vector<std::string>& overrides, const std::string& expected) {
    check_refused(trex, overrides, expected);
  };
  refused({"sph.particle_scale_damping=-0.01"}, "sph.particle_scale_damping: must not be negative");
  refused({"sph.particle_scale_radius=2.0"}, "sph.particle_scale_radius: must exceed 2 (units of the spacing) for a fit of degree 2");
  refused({"sph.particle_scale_order=4", "sph.particle_scale_radius=3.0"},
          "sph.particle_scale_radius: must exceed 3 (units of the spacing) for a fit of degree 4");
  refused({"sph.particle_scale_order=3"}, "sph.particle_scale_order: must be 2 or 4");
  refused({"sph.particle_scale_damping=0.01", "sph.particle_scale_radius=6.0"}, "sph.particle_scale_radius: must not exceed kernel.support");
  refused({"sph.particle_scale_interval=0"}, "sph.particle_scale_interval: must be at least 1");
  refused({"sph.particle_scale_damping=0.1", "sph.particle_scale_interval=8"}, "rate * particle_scale_interval * dt must stay below 0.5");
  refused({"sph.particle_scale_damping=0.01", "sponge.reversible=false"}, "needs the reversible sponge and zones");
  refused({"sph.particle_scale_damping=0.01", "lattice.width=double"}, "needs a lattice width");
}

TEST_CASE("flow.ramp_time: impulsive by default, a time in s, refused without a flow") {
  const std::string trex = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string(), {}).source_text;
  CHECK(parse_scene_text(trex, "trex.toml", {}).flow_ramp_time == 0.0);
  CHECK(parse_scene_text(trex, "trex.toml", {"flow.ramp_time=1800.0"}).flow_ramp_time == 1800.0);
  auto refused = [&](const std::vector<std::string>& overrides, const std::string& expected) {
    check_refused(trex, overrides, expected);
  };
  refused({"flow.ramp_time=-1.0"}, "flow.ramp_time: must be a time of at least 0 s");
  refused({"flow.ramp_time=600.0", "flow.velocity=0.0"}, "flow.ramp_time: ramps the background flow");
}

TEST_CASE("an isothermal gas takes material.sound_speed and runs reversibly") {
  const std::string text = replace(replace(good, "eos = \"liquid\"", "eos = \"isothermal\""), "sound_speed = 10.0",
                                   "sound_speed = 10.0\ndensity = 1.0");
  const Scene scene = parse_scene_text(text, "isothermal.toml", {});
  CHECK(scene.eos.type == EosType::isothermal);
  CHECK(scene.eos.sound_speed == 10.0);
  auto engine = make_engine(scene);
  const CompareReport report = testing::roundtrip(*engine, 10);
  CHECK(report.exact);
  CHECK(engine->steps_done() == 20);
  CHECK(engine->max_speed_seen() > 0); // it moved: the pressure c^2 rho pushed it
  CHECK(std::isfinite(engine->energy().total()));
  // Control: without it the isothermal gas is refused, naming the key.
  CHECK(error_of(replace(text, "sound_speed = 10.0\n", "")).find("material.sound_speed: must be positive") != std::string::npos);
  // Keys of another equation of state are named as such.
  CHECK(error_of(text, {"material.gamma=1.4"}).find("material.gamma: only for eos = \"ideal_gas\"") != std::string::npos);
}

TEST_CASE("time.until: the run's length in s in place of time.steps; set as either, it replaces the other") {
  const Scene counted = parse_scene_text(good, "scene.toml", {});
  CHECK(counted.steps == 10);
  CHECK(counted.until == -1.0); // not given: time.steps is the length
  // A --set of one replaces the file's other.
  const Scene timed = parse_scene_text(good, "scene.toml", {"time.until=2.5"});
  CHECK(timed.until == 2.5);
  const Scene recounted = parse_scene_text(good, "scene.toml", {"time.until=2.5", "time.steps=7"});
  CHECK(recounted.until == -1.0);
  CHECK(recounted.steps == 7);
  // The T-REX scenes give their length in s over a base that counts steps.
  const Scene trex = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string(), {});
  CHECK(trex.until == 14400.0);
  // The length does not decide the trajectory: the state hash's scene text is the same.
  CHECK(timed.canonical_text == counted.canonical_text);
  // Control: a value that does decide it changes the text.
  CHECK(parse_scene_text(good, "scene.toml", {"time.courant=0.05"}).canonical_text != counted.canonical_text);
  // Both in one file: refused at the line of until.
  std::string both = good;
  both.replace(both.find("steps = 10"), 10, "steps = 10\nuntil = 1.0");
  const std::string message = error_of(both);
  check_one_line(message);
  CHECK(message == "scene.toml:18: time.until: the run's length is given twice: keep time.until (s) or time.steps, not both");
  check_refused(good, {"time.until=-1.0"}, "time.until: must be a time from 0 to 1e15 s");
  check_refused(good, {"time.until=\"long\""}, "time.until");
}

TEST_CASE("a scene builds on a base scene: its keys override the base's, errors name the file that has the key") {
  const auto folder = std::filesystem::temp_directory_path() / ("revsph_base_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder / "common");
  const auto write = [&](const std::string& name, const std::string& text) { std::ofstream(folder / name) << text; };
  write("common/liquid.toml", good);
  write("scene.toml", "[scene]\nbase = \"common/liquid.toml\"\nname = \"derived\"\n[particles]\nspacing = 0.04\n");
  const Scene plain = parse_scene_text(good, "good.toml", {});
  const Scene derived = parse_scene_file((folder / "scene.toml").string(), {});
  CHECK(derived.name == "derived");
  CHECK(derived.spacing == 0.04);
  CHECK(derived.eos.sound_speed == plain.eos.sound_speed); // from the base
  CHECK(derived.fluid.size() == plain.fluid.size());
  // The resolved text stands alone (a restart needs no base file) and reads back the same scene.
  CHECK(toml::parse(derived.source_text)["scene"]["base"].as_string() == nullptr);
  const Scene again = parse_scene_text(derived.source_text, "snapshot", {});
  CHECK(again.spacing == derived.spacing);
  CHECK(again.name == derived.name);
  CHECK(again.eos.sound_speed == derived.eos.sound_speed);
  // --set applies after the bases.
  CHECK(parse_scene_file((folder / "scene.toml").string(), {"particles.spacing=0.05"}).spacing == 0.05);
  CHECK_THROWS_WITH_AS(parse_scene_file((folder / "scene.toml").string(), {"scene.base=other.toml"}),
                       doctest::Contains("scene.base: a base scene is read with the scene file"), InputError);

  // A bad value in the base is named by the base's file and line.
  write("common/bad.toml", replace(good, "sound_speed = 10.0", "sound_speed = -10.0"));
  write("bad_base.toml", "[scene]\nbase = \"common/bad.toml\"\n");
  std::string message;
  try {
    parse_scene_file((folder / "bad_base.toml").string(), {});
  } catch (const InputError& error) {
    message = error.what();
  }
  CHECK(message.find((folder / "common/bad.toml").string() + ":") == 0);
  CHECK(message.find("material.sound_speed: must be positive") != std::string::npos);

  // A missing base, and a cycle, are refused naming the base key.
  write("missing.toml", "[scene]\nbase = \"nowhere.toml\"\n");
  CHECK_THROWS_WITH_AS(parse_scene_file((folder / "missing.toml").string(), {}),
                       doctest::Contains("missing.toml:2: scene.base: "), InputError);
  write("a.toml", "[scene]\nbase = \"b.toml\"\n");
  write("b.toml", "[scene]\nbase = \"a.toml\"\n");
  CHECK_THROWS_WITH_AS(parse_scene_file((folder / "a.toml").string(), {}), doctest::Contains("a cycle"), InputError);
  std::filesystem::remove_all(folder);
}

TEST_CASE("the atmosphere scenes share one base: beta is one edit") {
  for (const char* name : {"atmosphere_rest", "gravity_wave_modes", "trex_baseline", "trex_reversible", "sounding_jet", "trex_sounding"}) {
    CAPTURE(name);
    const Scene scene = revsph::testing::case_scene(name);
    CHECK(scene.background_pressure_fraction == 0.995);
    std::ifstream in(std::string(REVSPH_CASES_DIR) + "/" + name + ".toml");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    CHECK(text.find("background_pressure_fraction") == std::string::npos);
  }
}

} // TEST_SUITE

TEST_SUITE("scene") {

TEST_CASE("terrain shapes: Agnesi, Gaussian, ripples on a hill, and a table, with their errors") {
  const std::string trex = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string(), {}).source_text;
  const Terrain agnesi = parse_scene_text(trex, "trex.toml", {}).terrain;
  CHECK(agnesi.shape == TerrainShape::agnesi);
  CHECK(agnesi.elevation(200000.0) == 100.0);
  CHECK(agnesi.elevation(210000.0) == doctest::Approx(50.0).epsilon(1e-15));
  // info's line: the steepest slope of the Agnesi ridge is (3 sqrt 3 / 8) h_m / a.
  const std::string line = describe_terrain(agnesi, "agnesi");
  const double steepest = std::stod(line.substr(line.find("steepest slope ") + 15));
  CHECK(steepest == doctest::Approx(3.0 * std::sqrt(3.0) / 8.0 * 100.0 / 10000.0).epsilon(1e-4));
  const Terrain gaussian = parse_scene_text(trex, "trex.toml", {"terrain.shape=\"gaussian\""}).terrain;
  CHECK(gaussian.elevation(200000.0) == 100.0);
  CHECK(gaussian.elevation(210000.0) == doctest::Approx(100.0 * std::exp(-1.0)).epsilon(1e-15));
  const Terrain ripples =
      parse_scene_text(trex, "trex.toml", {"terrain.shape=\"ripples\"", "terrain.ripple_wavelength=4000.0"}).terrain;
  CHECK(ripples.elevation(200000.0) == 100.0);
  CHECK(ripples.elevation(202000.0) == doctest::Approx(0.0).epsilon(1e-12)); // a trough, half a ripple from the crest
  CHECK(ripples.elevation(204000.0) == doctest::Approx(100.0 * std::exp(-0.16)).epsilon(1e-15));
  const std::string table = "terrain.profile=[[0.0, 10.0], [100000.0, 40.0], [200000.0, 100.0], [400000.0, 10.0]]";
  const Terrain tabled = parse_scene_text(trex, "trex.toml", {"terrain.shape=\"table\"", table}).terrain;
  CHECK(tabled.height == 100.0);
  CHECK(tabled.elevation(50000.0) == 25.0);          // linear between the points
  CHECK(tabled.elevation(300000.0) == 55.0);
  CHECK(tabled.elevation(450000.0) == 25.0);         // periodic
  CHECK(tabled.elevation(-350000.0) == 25.0);

  auto refused = [&](const std::vector<std::string>& overrides, const std::string& expected) {
    check_refused(trex, overrides, expected);
  };
  refused({"terrain.shape=\"cone\""}, "terrain.shape: unknown shape 'cone' (agnesi, gaussian, ripples, table)");
  refused({"terrain.shape=\"ripples\""}, "terrain.ripple_wavelength: must be positive");
  refused({"terrain.ripple_wavelength=4000.0"}, "terrain.ripple_wavelength: is for terrain.shape = \"ripples\"");
  refused({"terrain.profile=[[0.0, 1.0], [400000.0, 1.0]]"}, "terrain.profile: is for terrain.shape = \"table\"");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0]]"}, "at least two [x, h] points");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [300000.0, 1.0]]"}, "the table must span the channel");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [300000.0, 1.0], [200000.0, 1.0], [400000.0, 1.0]]"},
          "point 3: x must increase");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [200000.0, -1.0], [400000.0, 1.0]]"},
          "point 2: the height must not be negative");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [200000.0, 100.0], [400000.0, 2.0]]"},
          "h at x = 0 and at x = domain.size x must be equal");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [200000.0, 90.0], [400000.0, 1.0]]"},
          "terrain.height: must equal the table's highest point");
  refused({"terrain.shape=\"table\"", "terrain.profile=[[0.0, 1.0], [200000.0, 2000.0], [400000.0, 1.0]]", "terrain.height=2000.0"},
          "must stay below half the wall-layer depth");
  // A slope of 0.77 thins the 4 layers under the ground below the kernel's
  // reach; 6 layers hold it (the control).
  const std::vector<std::string> steep = {"terrain.shape=\"gaussian\"", "terrain.height=900.0", "terrain.half_width=1000.0"};
  refused(steep, "terrain.height: the steepest slope, 0.77");
  std::vector<std::string> deeper = steep;
  deeper.push_back("domain.wall_layers=6");
  CHECK(error_of(trex, deeper).empty());
}

TEST_CASE("a sounding: T or theta with an optional wind, from the scene or a CSV file, with its errors") {
  const std::string jet = parse_scene_file((std::filesystem::path(REVSPH_CASES_DIR) / "sounding_jet.toml").string(), {}).source_text;
  const Scene scene = parse_scene_text(jet, "jet.toml", {});
  CHECK(scene.sounding.enabled);
  CHECK(scene.stratified());
  CHECK(scene.has_flow());
  CHECK(scene.sounding.wind_at(5500.0) == 25.0);
  CHECK(scene.background_flow().at(15500.0) == 25.0);
  // dt from the warmest level's sound speed: c = sqrt(1.4 x 287.05 x 288.15 K).
  CHECK(scene.time_step() == doctest::Approx(0.1 * 2500.0 / std::sqrt(1.4 * 287.05 * 288.15)).epsilon(1e-15));
  const std::string no_wind = "sounding.levels=[[0.0, 288.15], [30000.0, 216.65]]";
  CHECK(!parse_scene_text(jet, "jet.toml", {no_wind}).has_flow());
  CHECK(parse_scene_text(jet, "jet.toml", {no_wind, "flow.velocity=12.0"}).background_flow().at(3000.0) == 12.0);

  auto refused = [&](const std::vector<std::string>& overrides, const std::string& expected) {
    check_refused(jet, overrides, expected);
  };
  refused({"sounding.levels=[[0.0, 288.15]]"}, "sounding.levels: a sounding needs at least two levels");
  refused({"sounding.levels=[[0.0, 288.15], [11000.0, 216.65]]"}, "sounding.levels: the levels must span the gas");
  refused({"sounding.levels=[[10.0, 288.15], [30000.0, 216.65]]"}, "sounding.levels: the levels must span the gas");
  refused({"sounding.levels=[[0.0, 288.15], [0.0, 250.0], [30000.0, 216.65]]"}, "level 2: z must increase");
  refused({"sounding.levels=[[0.0, 288.15], [30000.0, 0.0]]"}, "level 2: T must be positive");
  refused({"sounding.levels=[[0.0, 288.15, 10.0], [30000.0, 216.65]]"}, "row 2 has 2 numbers, the first row 3");
  refused({"sounding.levels=[[0.0, 288.15, 10.0, 1.0], [30000.0, 216.65, 1.0, 1.0]]"}, "must be an array of [z, T] or [z, T, U] rows");
  refused({"sounding.variable=\"theta\""}, "sounding.variable: unknown variable 'theta' (temperature, potential_temperature)");
  refused({"sounding.ground_pressure=0.0"}, "sounding.ground_pressure: must be positive");
  refused({"flow.velocity=10.0"}, "flow.velocity: the sounding's wind column gives U(z): leave flow.velocity out");
  refused({"sounding.levels=[[0.0, 288.15, 60.0], [30000.0, 216.65, 1.0]]"}, "sounding.levels: must stay below half of lattice.max_speed");
  refused({"initial.temperature=250.0"}, "initial.temperature: the sounding gives the temperature");
  refused({"material.density=1.2"}, "material.density: the sounding gives the density");
  refused({"initial.stratification=\"isothermal\""}, "a [sounding] needs initial.stratification = \"sounding\"");
  refused({"initial.stratification=\"layered\""}, "unknown stratification 'layered' (none, isothermal, sounding)");
  // theta falling fast enough that the pressure reaches zero inside the box.
  refused({"sounding.variable=\"potential_temperature\"", "sounding.levels=[[0.0, 300.0], [30000.0, 10.0]]"},
          "the pressure of this theta profile reaches zero below the top of the box");
  // sounding.table: a CSV file read into sounding.levels, relative to the
  // scene file that names it; it replaces the base scene's levels.
  const auto folder = std::filesystem::temp_directory_path() / ("revsph_sounding_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string scene_path = (folder / "jet.toml").string();
  std::ofstream(scene_path) << "[scene]\nbase = \"" << (std::filesystem::path(REVSPH_CASES_DIR) / "sounding_jet.toml").string()
                            << "\"\n[sounding]\ntable = \"jet.csv\"\n";
  std::ofstream(folder / "jet.csv") << "z, T, U\n# a jet of 40 m/s\n0, 288.15, 15\n11000, 216.65, 40\r\n32000, 228.65, 15\n";
  const Scene tabled = parse_scene_file(scene_path, {});
  CHECK(tabled.sounding.height.size() == 3);
  CHECK(tabled.sounding.wind_at(11000.0) == 40.0);
  CHECK(tabled.source_text.find("jet.csv") == std::string::npos);
  std::filesystem::remove(folder / "jet.csv");
  const Scene again = parse_scene_text(tabled.source_text, scene_path, {}); // the snapshot's text, the CSV gone
  CHECK(again.sounding.wind == tabled.sounding.wind);
  CHECK(again.canonical_text == tabled.canonical_text);
  std::ofstream(folder / "jet.csv") << "z, T, U\n0, 288.15, 15\n11000, 216.65\n32000, 228.65, 15\n";
  CHECK(file_error_of(scene_path) == (folder / "jet.csv").string() + ":3: sounding.table: every line needs the columns of the first");
  std::ofstream(folder / "jet.csv") << "z, T, U\n0, 288.15, 15\n11000, warm, 3\n32000, 228.65, 15\n";
  CHECK(file_error_of(scene_path) == (folder / "jet.csv").string() + ":3: sounding.table: expected two or three numbers, z in m, T or theta in K, U in m/s");
  std::filesystem::remove_all(folder);
}

TEST_CASE("terrain.table: a CSV file read into the scene, so a snapshot needs no other file; errors name the file and line") {
  const auto folder = std::filesystem::temp_directory_path() / ("revsph_terrain_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string base = (std::filesystem::path(REVSPH_CASES_DIR) / "trex_baseline.toml").string();
  const std::string scene_path = (folder / "ridge.toml").string();
  std::ofstream(scene_path) << "[scene]\nbase = \"" << base << "\"\n[terrain]\nshape = \"table\"\ntable = \"ridge.csv\"\n";
  std::ofstream(folder / "ridge.csv") << "x, h\n# a triangle\n0, 10\n200000, 100\r\n400000, 10\n";
  const Scene scene = parse_scene_file(scene_path, {});
  CHECK(scene.terrain.elevation(100000.0) == 55.0);
  CHECK(scene.source_text.find("profile") != std::string::npos);
  CHECK(scene.source_text.find("ridge.csv") == std::string::npos);
  std::filesystem::remove(folder / "ridge.csv");
  const Scene again = parse_scene_text(scene.source_text, scene_path, {}); // the snapshot's text, the CSV gone
  CHECK(again.terrain.table_h == scene.terrain.table_h);
  CHECK(again.canonical_text == scene.canonical_text);

  std::ofstream(folder / "ridge.csv") << "x, h\n0, 10\n200000, 100, 3\n400000, 10\n";
  CHECK(file_error_of(scene_path) == (folder / "ridge.csv").string() + ":3: terrain.table: expected two numbers, x and h in m");
  std::filesystem::remove(folder / "ridge.csv");
  const std::string message = file_error_of(scene_path);
  CHECK(message.find(":5: terrain.table: ") != std::string::npos);
  CHECK(message.find("ridge.csv: cannot read the file") != std::string::npos);
  std::filesystem::remove_all(folder);
}

} // TEST_SUITE
