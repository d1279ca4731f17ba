#include "revsph/scene_values.hpp"

#include <cmath>

namespace revsph {

std::string node_location(const toml::node& node, const std::string& source_name) {
  const auto& source = node.source();
  if (source.path && source.path->rfind("--set", 0) == 0) return *source.path;
  if (source.begin.line == 0) return source_name;
  // A key from a base scene names the base's file.
  return (source.path ? *source.path : source_name) + ":" + std::to_string(source.begin.line);
}

SectionReader::SectionReader(const toml::table* table, std::string section, std::string source_name)
    : table_(table), section_(std::move(section)), source_name_(std::move(source_name)) {}

std::string SectionReader::location(const std::string& key) const {
  if (table_) {
    if (const toml::node* node = table_->get(key)) return node_location(*node, source_name_);
    return node_location(*table_, source_name_);
  }
  return source_name_;
}

void SectionReader::fail(const std::string& key, const std::string& message) const {
  std::string name = section_.empty() ? key : section_ + "." + key;
  throw InputError(location(key) + ": " + name + ": " + message);
}

bool SectionReader::has(const std::string& key) const { return table_ && table_->contains(key); }

const toml::node* SectionReader::find(const std::string& key) {
  known_.insert(key);
  return table_ ? table_->get(key) : nullptr;
}

double SectionReader::number(const std::string& key, double fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (auto value = node->value<double>(); value && (node->is_floating_point() || node->is_integer())) {
    if (!std::isfinite(*value)) fail(key, "must be a finite number");
    return *value;
  }
  fail(key, "must be a number");
}

long long SectionReader::integer(const std::string& key, long long fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (node->is_integer()) return *node->value<long long>();
  fail(key, "must be an integer");
}

bool SectionReader::boolean(const std::string& key, bool fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (node->is_boolean()) return *node->value<bool>();
  fail(key, "must be true or false");
}

std::string SectionReader::text(const std::string& key, const std::string& fallback) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  if (node->is_string()) return *node->value<std::string>();
  fail(key, "must be a string");
}

Vector3 SectionReader::vector(const std::string& key, const Vector3& fallback, int dimension) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  const toml::array* array = node->as_array();
  if (!array || static_cast<int>(array->size()) != dimension) {
    fail(key, "must be an array of " + std::to_string(dimension) + " numbers (one per axis)");
  }
  Vector3 result{0, 0, 0};
  for (int axis = 0; axis < dimension; ++axis) {
    auto value = (*array)[axis].value<double>();
    if (!value || !std::isfinite(*value)) fail(key, "must be an array of finite numbers");
    result[axis] = *value;
  }
  return result;
}

std::vector<std::vector<double>> SectionReader::rows(const std::string& key, std::size_t fewest, std::size_t most,
                                                    const std::string& shape) {
  std::vector<std::vector<double>> result;
  const toml::node* node = find(key);
  if (!node) return result;
  const toml::array* array = node->as_array();
  if (!array) fail(key, "must be an array of " + shape + " rows");
  for (const toml::node& item : *array) {
    const toml::array* row = item.as_array();
    if (!row || row->size() < fewest || row->size() > most) fail(key, "must be an array of " + shape + " rows");
    if (!result.empty() && row->size() != result.front().size()) {
      fail(key, "row " + std::to_string(result.size() + 1) + " has " + std::to_string(row->size()) +
                    " numbers, the first row " + std::to_string(result.front().size()) + ": every row needs the same columns");
    }
    std::vector<double> numbers;
    for (const toml::node& entry : *row) {
      const auto number = entry.value<double>();
      if (!number || !std::isfinite(*number)) fail(key, "row " + std::to_string(result.size() + 1) + ": must hold finite numbers");
      numbers.push_back(*number);
    }
    result.push_back(std::move(numbers));
  }
  return result;
}

std::vector<std::array<double, 2>> SectionReader::pairs(const std::string& key) {
  std::vector<std::array<double, 2>> result;
  for (const auto& row : rows(key, 2, 2, "[x, h]")) result.push_back({row[0], row[1]});
  return result;
}

std::array<bool, 3> SectionReader::flags(const std::string& key, const std::array<bool, 3>& fallback,
                                         int dimension) {
  const toml::node* node = find(key);
  if (!node) return fallback;
  const toml::array* array = node->as_array();
  if (!array || static_cast<int>(array->size()) != dimension) {
    fail(key, "must be an array of " + std::to_string(dimension) + " booleans (one per axis)");
  }
  std::array<bool, 3> result{false, false, false};
  for (int axis = 0; axis < dimension; ++axis) {
    auto value = (*array)[axis].value<bool>();
    if (!value) fail(key, "must be an array of booleans");
    result[axis] = *value;
  }
  return result;
}

void SectionReader::reject_unknown_keys() const {
  if (!table_) return;
  for (auto&& [key, node] : *table_) {
    std::string name(key.str());
    if (!known_.count(name)) {
      std::string full = section_.empty() ? name : section_ + "." + name;
      throw InputError(node_location(node, source_name_) + ": " + full + ": unknown key");
    }
  }
}

} // namespace revsph
