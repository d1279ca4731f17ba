// A sum of doubles that does not depend on the order of its terms: every
// term is added exactly, as an integer multiple of 2^-1074 (the smallest
// double), in bins of 64-bit integers, one per binary exponent. The bins of
// several partial sums (threads, ranks) add in integers, so a total has the
// same bits however the terms were split and in whatever order they came.
// Only the final conversion to a double rounds, once, the same way for the
// same integer. Used for the sums that decide (the energy check) and the
// diagnostics a run reports, so they are the same for any rank count.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace revsph {

class ExactSum {
public:
  // Bits 32 k .. 32 k + 31 of the integer (in units of 2^-1074) in bin k;
  // 2^-1074 .. 2^1024 and the 53 bits of a mantissa, with room for carries.
  static constexpr int bins = 72;

  void add(double x) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    if (biased == 0x7ff) {
      add_nonfinite();
      return;
    }
    // |x| = mantissa 2^(exponent - 1074): the implicit bit for normal numbers.
    std::uint64_t mantissa = bits & ((std::uint64_t(1) << 52) - 1);
    int exponent = 0;
    if (biased != 0) {
      mantissa |= std::uint64_t(1) << 52;
      exponent = biased - 1;
    }
    const unsigned __int128 shifted = static_cast<unsigned __int128>(mantissa) << (exponent & 31);
    const int first = exponent >> 5;
    const bool negative = (bits >> 63) != 0;
    for (int j = 0; j < 3; ++j) {
      const auto piece = static_cast<std::int64_t>(static_cast<std::uint64_t>(shifted >> (32 * j)) & 0xffffffffu);
      bin_[first + j] += negative ? -piece : piece;
    }
    if (++since_carry_ == carry_every_) carry(bin_);
  }

  // Adds another partial sum (its bins, in integers).
  void add(const ExactSum& other) {
    for (int i = 0; i < bins; ++i) bin_[i] += other.bin_[i];
    if (other.has_nonfinite_) add_nonfinite();
    carry(bin_);
  }

  // The bins, carried so each is in (-2^32, 2^32): partial sums of fewer
  // than 2^31 ranks add without overflow (ranks.hpp sums them).
  std::array<std::int64_t, bins>& carried_bins() {
    carry(bin_);
    return bin_;
  }
  // A NaN or infinite term makes the total NaN, whatever else it holds.
  bool has_nonfinite() const { return has_nonfinite_; }
  void add_nonfinite() { has_nonfinite_ = true; }

  // The total rounded to a double: its leading 64 bits (the rest
  // truncated), then one rounding to 53. A function of the exact integer only.
  double value() const {
    if (has_nonfinite_) return std::numeric_limits<double>::quiet_NaN();
    std::array<std::int64_t, bins> bin = bin_;
    // Carried, every bin below the top non-zero one lies in [0, 2^32), so
    // the top one has the sign of the total; a negative total is negated.
    int top = carry(bin);
    if (top < 0) return 0.0;
    const bool negative = bin[top] < 0;
    if (negative) {
      for (auto& value : bin) value = -value;
      top = carry(bin);
    }
    unsigned __int128 magnitude = 0;
    const int low = std::max(0, top - 2);
    for (int i = top; i >= low; --i) magnitude = (magnitude << 32) | static_cast<std::uint64_t>(bin[i]);
    int shift = 0;
    while (magnitude >> 64) {
      magnitude >>= 1;
      ++shift;
    }
    const double result = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(magnitude)), 32 * low + shift - 1074);
    return negative ? -result : result;
  }

private:
  // A bin gains less than 2^32 a term: 2^30 terms keep it below 2^62.
  static constexpr std::int64_t carry_every_ = std::int64_t(1) << 30;

  // Carries every bin below the last into [0, 2^32); returns the index of
  // the top non-zero bin (-1 for a zero total).
  static int carry(std::array<std::int64_t, bins>& bin) {
    for (int i = 0; i + 1 < bins; ++i) {
      const std::int64_t high = bin[i] >> 32; // floor
      bin[i] -= high * (std::int64_t(1) << 32);
      bin[i + 1] += high;
    }
    for (int i = bins - 1; i >= 0; --i) {
      if (bin[i] != 0) return i;
    }
    return -1;
  }

  std::array<std::int64_t, bins> bin_{};
  bool has_nonfinite_ = false;
  std::int64_t since_carry_ = 0;
};

} // namespace revsph
