// FNV-1a 64, the hash of states (state_views.hpp). Lattice integers enter
// as 128-bit two's complement, so equal states hash equal whatever the
// width; doubles enter as their 8 bytes, integers as 8 little-endian bytes
// whatever the host, text as its length and bytes.
#pragma once

#include "revsph/lattice.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace revsph {

class StateHash {
public:
  void mix(int128 value) { bytes(&value, sizeof value); }
  void mix(double value) { bytes(&value, sizeof value); }
  void mix(const DoubleDouble& value) {
    mix(value.high);
    mix(value.low);
  }
  void mix_integer(std::int64_t value) {
    const auto bits = static_cast<std::uint64_t>(value);
    for (int shift = 0; shift < 64; shift += 8) byte(static_cast<unsigned char>(bits >> shift));
  }
  void mix_text(std::string_view text) {
    mix_integer(static_cast<std::int64_t>(text.size()));
    bytes(text.data(), text.size());
  }
  std::uint64_t value() const { return hash_; }

private:
  void byte(unsigned char value) {
    hash_ ^= value;
    hash_ *= 1099511628211ull;
  }
  void bytes(const void* data, std::size_t count) {
    const auto* first = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < count; ++i) byte(first[i]);
  }
  std::uint64_t hash_ = 1469598103934665603ull;
};

// A hash as the summaries, snapshots and golden file write it: 16 hex digits.
inline std::string hex64(std::uint64_t value) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

} // namespace revsph
