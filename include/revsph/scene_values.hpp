// Reading typed, located values from a TOML table, with the unknown-key
// check. Every error names where (file:line or the --set argument) and the
// key. Used by scene.cpp only.
#pragma once

#include "revsph/scene.hpp"

#include <set>
#include <string>
#include <vector>
#include <toml++/toml.h>

namespace revsph {

class SectionReader {
public:
  SectionReader(const toml::table* table, std::string section, std::string source_name);

  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback);
  long long integer(const std::string& key, long long fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  // A vector of `dimension` numbers.
  Vector3 vector(const std::string& key, const Vector3& fallback, int dimension);
  std::array<bool, 3> flags(const std::string& key, const std::array<bool, 3>& fallback, int dimension);
  // An array of [a, b] pairs of finite numbers (empty when the key is absent).
  std::vector<std::array<double, 2>> pairs(const std::string& key);
  // An array of rows of finite numbers, every row `fewest` to `most` long
  // and all of one length, `shape` naming a row in the error ("[z, T, U]").
  std::vector<std::vector<double>> rows(const std::string& key, std::size_t fewest, std::size_t most,
                                        const std::string& shape);

  // Throws for the first key present in the table that no read asked for.
  void reject_unknown_keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  std::string location(const std::string& key) const;

private:
  const toml::node* find(const std::string& key);
  const toml::table* table_;
  std::string section_;
  std::string source_name_;
  std::set<std::string> known_;
};

std::string node_location(const toml::node& node, const std::string& source_name);

} // namespace revsph
