// A one-line JSON object writer for the --json summaries.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace revsph {

class JsonObject {
public:
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, long long value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::vector<std::string>& values); // array of strings
  std::string text() const { return "{" + body_ + "}"; }

private:
  void key(const std::string& name);
  std::string body_;
};

std::string json_quote(const std::string& text);

} // namespace revsph
