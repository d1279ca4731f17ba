// A generated corpus of mutated scene files: every one either parses or is
// refused with a one-line InputError; nothing crashes, hangs or throws
// anything else.
#include "helpers.hpp"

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
    std::ifstream in(entry.path());
    sources.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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

} // TEST_SUITE
