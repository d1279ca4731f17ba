// The state hash: FNV-1a 64 over (q, p) per axis of every particle in id
// order. Lattice integers enter as 128-bit two's complement, so equal
// states hash equal whatever the width; the float reference's doubles enter
// as their 8 bytes.
#pragma once

#include "revsph/lattice.hpp"

#include <cstdint>
#include <cstring>

namespace revsph {

class StateHash {
public:
  void mix(int128 value) { bytes(&value, sizeof value); }
  void mix(double value) { bytes(&value, sizeof value); }
  void mix(const DoubleDouble& value) {
    mix(value.high);
    mix(value.low);
  }
  std::uint64_t value() const { return hash_; }

private:
  void bytes(const void* data, std::size_t count) {
    const auto* byte = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < count; ++i) {
      hash_ ^= byte[i];
      hash_ *= 1099511628211ull;
    }
  }
  std::uint64_t hash_ = 1469598103934665603ull;
};

} // namespace revsph
