// A generated corpus of mutated scene files: every one either parses or is
// refused with a one-line InputError; nothing crashes, hangs or throws
// anything else.
#include "helpers.hpp"
#include "revsph/footprint.hpp"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace revsph;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines.push_back(line);
  return lines;
}

std::string mutate(const std::string& text, std::mt19937_64& random) {
  static const char* values[] = {"-1", "0", "1e300", "-1e-300", "nan", "inf", "\"x\"", "[]", "[1, 2, 3, 4]", "true",
                                 "{ a = 1 }", "\"\"", "9223372036854775807", "1.5", "[0.0, 0.0]", "\"wendland_c2\""};
  std::vector<std::string> lines = lines_of(text);
  const int edits = 1 + static_cast<int>(random() % 4);
  for (int e = 0; e < edits && !lines.empty(); ++e) {
    const std::size_t at = random() % lines.size();
    switch (random() % 7) {
    case 0: lines.erase(lines.begin() + static_cast<long>(at)); break;
    case 1: lines.insert(lines.begin() + static_cast<long>(at), lines[random() % lines.size()]); break;
    case 2: { // replace the value of an assignment
      auto equals = lines[at].find('=');
      if (equals != std::string::npos) lines[at] = lines[at].substr(0, equals + 1) + " " + values[random() % 16];
      break;
    }
    case 3: { // flip a character to a random printable or control byte
      if (!lines[at].empty()) lines[at][random() % lines[at].size()] = static_cast<char>(random() % 128);
      break;
    }
    case 4: lines[at] = lines[at].substr(0, random() % (lines[at].size() + 1)); break;
    case 5: lines.insert(lines.begin() + static_cast<long>(at), "[" + std::string(1, static_cast<char>('a' + random() % 26)) + "]"); break;
    case 6: { // rename a key
      auto equals = lines[at].find('=');
      if (equals != std::string::npos && equals > 1) lines[at][random() % (equals - 1)] = 'q';
      break;
    }
    }
  }
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  if (random() % 10 == 0) out = out.substr(0, random() % (out.size() + 1)); // truncated file
  return out;
}

} // namespace

TEST_SUITE("fuzz") {

TEST_CASE("mutated scene files parse or are refused with one line, never anything else") {
  std::vector<std::string> sources;
  for (const auto& entry : std::filesystem::directory_iterator(REVSPH_CASES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    // As resolved over its base scenes: the mutants need no other file.
    sources.push_back(parse_scene_file(entry.path().string(), {}).source_text);
  }
  REQUIRE(!sources.empty());
  std::mt19937_64 random(20261213);
  int parsed = 0, refused = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::string text = mutate(sources[i % sources.size()], random);
    try {
      parse_scene_text(text, "mutant.toml", {});
      ++parsed;
    } catch (const InputError& error) {
      const std::string message = error.what();
      if (message.empty() || message.find('\n') != std::string::npos || message.rfind("mutant.toml", 0) != 0) {
        FAIL_CHECK("bad message for mutant " << i << ": " << message);
      }
      ++refused;
    } catch (const std::exception& error) {
      FAIL_CHECK("mutant " << i << " threw " << error.what() << "\n" << text);
    }
  }
  MESSAGE("4000 mutants: " << parsed << " parsed, " << refused << " refused");
  CHECK(refused > 1000);
  CHECK(parsed > 100);
}

TEST_CASE("the corpus of bad inputs a user met is refused with one line naming where") {
  std::ifstream in(std::string(REVSPH_CASES_DIR) + "/dam_break_coarse.toml");
  const std::string base{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  struct Bad {
    std::string text;
    std::vector<std::string> overrides;
    std::string where; // the message starts with it
    std::string what;  // and contains this
  };
  auto name = [&](const std::string& value) {
    std::string text = base;
    const auto at = text.find("name = \"dam_break_coarse\"");
    REQUIRE(at != std::string::npos);
    return text.replace(at, std::string("name = \"dam_break_coarse\"").size(), "name = " + value);
  };
  const std::vector<Bad> corpus = {
      {name("\"/tmp/absolute\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\"../../up\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\"\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\".hidden\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\"new\\nline\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\"nul\\u0000byte\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {name("\"" + std::string(101, 'n') + "\""), {}, "mutant.toml:", "scene.name: must be a plain file-name stem"},
      {base, {"scene.name=a/b"}, "--set scene.name=a/b", "scene.name: must be a plain file-name stem"},
      {base, {"time.steps=5\nfoo = 1"}, "--set time.steps=5\\nfoo = 1", "a --set value must be one line"},
      {base, {"time.steps=5\rfoo = 1"}, "--set time.steps=5?foo = 1", "a --set value must be one line"},
      {base, {"a.b.c=1"}, "--set a.b.c=1", "expected section.key=value"},
      {base, {"nosuch.key=1"}, "--set nosuch.key=1", "nosuch: unknown section"},
      {base, {"kernel.type=bogus"}, "--set kernel.type=bogus", "kernel.type: unknown kernel"},
      {base, {"material.gamma=1.4"}, "--set material.gamma=1.4", "material.gamma: only for eos = \"ideal_gas\""},
      {"", {}, "mutant.toml", "the scene is empty"},
      {"# only a comment\n\n", {}, "mutant.toml", "the scene is empty"},
      {std::string(max_scene_bytes + 1, '#'), {}, "mutant.toml", "the scene holds"},
  };
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    CAPTURE(i);
    std::string message;
    try {
      parse_scene_text(corpus[i].text, "mutant.toml", corpus[i].overrides);
    } catch (const InputError& error) {
      message = error.what();
    }
    CAPTURE(message);
    CHECK(message.rfind(corpus[i].where, 0) == 0);
    CHECK(message.find(corpus[i].what) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
  // Scenes that parse but cannot fit: refused by the estimate, one line.
  for (const char* assignment : {"particles.spacing=0.000003", "domain.size=[1e12, 3.0]"}) {
    CAPTURE(assignment);
    const Scene scene = parse_scene_text(base, "mutant.toml", {assignment});
    std::string message;
    try {
      check_footprint(scene);
    } catch (const InputError& error) {
      message = error.what();
    }
    CHECK(message.rfind("mutant.toml: the scene needs ", 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
  }
  // Control: the base scene itself parses and fits.
  CHECK_NOTHROW(check_footprint(parse_scene_text(base, "mutant.toml", {})));
}

} // TEST_SUITE
