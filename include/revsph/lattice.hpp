// The integer lattice: quanta, odd rounding, checked arithmetic, and the
// choice of integer width for a scene.
#pragma once

#include "revsph/double_double.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace revsph {

using int128 = __int128;
using checked_int128 = boost::multiprecision::checked_int128_t;

// Width of the state numbers. Plain double is the non-lattice reference for
// cost; double_double (positions and momenta held and summed in double-double,
// increments computed in double) is the high-precision reference trajectory.
enum class Width { int32, int64, int128, checked128, float64, double_double };

std::string width_name(Width width);
bool parse_width(const std::string& text, Width& width);
// The two floating-point states: no lattice, no quanta, not reversible.
inline bool is_floating(Width width) { return width == Width::float64 || width == Width::double_double; }

// Odd-symmetric rounding to the nearest integer, halves away from zero:
// round(-y) == -round(y) exactly, which momentum-flip reversal needs.
inline double round_odd(double y) { return std::round(y); }

// The same rounding straight into a native integer, for |y| < 2^(bits-1):
// truncate (odd), then step away from zero when the exact remainder y - t
// is at least one half (odd too). Avoids a libm call in the pair loop.
// Always inlined: it sits in the pair loop, and out of line (as GCC left it
// for int64) the call was 4% of a step.
template <class T>
[[gnu::always_inline]] inline T round_odd_to(double y) {
  if (std::fabs(y) < 4.0e18) {
    std::int64_t t = static_cast<std::int64_t>(y);
    const double remainder = y - static_cast<double>(t); // exact
    t += (remainder >= 0.5) - (remainder <= -0.5);
    return static_cast<T>(t);
  }
  return static_cast<T>(std::round(y));
}

// The lattice conversions of the batched pair loop, for |value| below
// 2^51, made of double and integer additions that vectorise on any x86-64
// (packed conversions between double and int64 need AVX-512). Both rest on
// 1.5 * 2^52, whose unit in the last place is 1: adding it to an integer v
// gives the double 1.5 * 2^52 + v exactly, and adding it to a real y rounds
// y to the nearest integer.
inline constexpr double small_conversion_limit = 2251799813685248.0; // 2^51
inline constexpr double conversion_magic = 6755399441055744.0;       // 1.5 * 2^52
inline constexpr std::int64_t conversion_magic_bits = 0x4338000000000000;

// int64 to double, exact for |v| < 2^51: the value a conversion instruction gives.
inline double small_to_double(std::int64_t v) {
  return std::bit_cast<double>(v + conversion_magic_bits) - conversion_magic;
}

// round_odd_to<std::int64_t>(y[k]) for k < count (a multiple of
// rounding_lanes), four lanes at a time (one AVX2 vector, two SSE2 ones);
// false (and `out` unusable) unless every |y[k]| < 2^51, NaN included. y + 1.5 * 2^52 rounds to the nearest integer with ties to
// even; an exact tie (y - nearest = +-1/2, exact) on the side of y's sign
// is then moved one away from zero, which is round_odd_to's rule. Written
// with vector types, since GCC does not vectorise the tie's select or the
// range test written per value.
inline constexpr int rounding_lanes = 4;
[[nodiscard, gnu::always_inline]] inline bool round_odd_small(const double* y, std::int64_t* out, int count) {
  using Lanes = double __attribute__((vector_size(8 * rounding_lanes)));
  using IntegerLanes = std::int64_t __attribute__((vector_size(8 * rounding_lanes)));
  constexpr std::int64_t magnitude_bits = 0x7fffffffffffffff;
  static_assert(rounding_lanes == 4); // the lanes named below
  IntegerLanes in_range = {-1, -1, -1, -1};
  for (int k = 0; k < count; k += rounding_lanes) {
    Lanes value;
    std::memcpy(&value, y + k, sizeof value);
    const Lanes magnitude = __builtin_bit_cast(Lanes, __builtin_bit_cast(IntegerLanes, value) & magnitude_bits);
    in_range &= magnitude < small_conversion_limit;
    const Lanes nearest = (value + conversion_magic) - conversion_magic;
    const Lanes tie = value - nearest;
    const IntegerLanes away = ((tie == 0.5) & (value > 0.0)) | ((tie == -0.5) & (value < 0.0));
    const Lanes step = __builtin_bit_cast(Lanes, __builtin_bit_cast(IntegerLanes, tie + tie) & away);
    const IntegerLanes rounded = __builtin_bit_cast(IntegerLanes, (nearest + step) + conversion_magic) - conversion_magic_bits;
    std::memcpy(out + k, &rounded, sizeof rounded);
  }
  return (in_range[0] & in_range[1] & in_range[2] & in_range[3]) != 0;
}

// Per-type lattice arithmetic. Every conversion and addition reports overflow
// instead of wrapping (docs/foundations.md, invariant 5).
template <class T>
struct NumberTraits;

template <class T>
struct NativeIntegerTraits {
  static constexpr bool is_lattice = true;
  static constexpr int bits = sizeof(T) * 8;
  // 2^(bits-1): the largest magnitude a double may have and still convert.
  static constexpr double limit = bits == 32 ? 2147483648.0 : bits == 64 ? 9223372036854775808.0 : 1.7014118346046923e38;
  [[gnu::always_inline]] static bool from_real(double y, T& out) {
    if (!(std::fabs(y) < limit)) return false; // also rejects NaN
    out = round_odd_to<T>(y);
    return true;
  }
  static double to_double(T value) { return static_cast<double>(value); }
  static bool add(T a, T b, T& out) { return !__builtin_add_overflow(a, b, &out); }
  static bool sub(T a, T b, T& out) { return !__builtin_sub_overflow(a, b, &out); }
  static bool negate(T a, T& out) { return !__builtin_sub_overflow(T(0), a, &out); }
  // Two's-complement 128-bit image, for hashing and exact comparison.
  static int128 widen(T value) { return static_cast<int128>(value); }
};

template <>
struct NumberTraits<std::int32_t> : NativeIntegerTraits<std::int32_t> {
  static constexpr const char* name = "int32";
};
template <>
struct NumberTraits<std::int64_t> : NativeIntegerTraits<std::int64_t> {
  static constexpr const char* name = "int64";
};
template <>
struct NumberTraits<int128> : NativeIntegerTraits<int128> {
  static constexpr const char* name = "int128";
};

// Boost's checked 128-bit integer throws on overflow: slow, but an
// independent check of the native arithmetic.
template <>
struct NumberTraits<checked_int128> {
  static constexpr bool is_lattice = true;
  static constexpr int bits = 128;
  static constexpr const char* name = "checked128";
  static double limit() { return std::ldexp(1.0, 127); }
  static bool from_real(double y, checked_int128& out) {
    double r = round_odd(y);
    if (!(std::fabs(r) < limit())) return false;
    if (std::fabs(r) < 9.0e18) {
      out = checked_int128(static_cast<long long>(r));
    } else {
      out = checked_int128(r);
    }
    return true;
  }
  static double to_double(const checked_int128& value) { return value.convert_to<double>(); }
  static bool add(const checked_int128& a, const checked_int128& b, checked_int128& out) {
    try {
      out = a + b;
      return fits(out);
    } catch (const std::overflow_error&) {
      return false;
    }
  }
  static bool sub(const checked_int128& a, const checked_int128& b, checked_int128& out) {
    try {
      out = a - b;
      return fits(out);
    } catch (const std::overflow_error&) {
      return false;
    }
  }
  static bool negate(const checked_int128& a, checked_int128& out) {
    out = -a;
    return fits(out);
  }
  // Boost's signed-magnitude range is +-(2^128 - 1); the lattice keeps to the
  // two's-complement range of the native type so both modes agree bit for bit.
  static bool fits(const checked_int128& value) {
    static const checked_int128 upper = (checked_int128(1) << 127) - 1;
    static const checked_int128 lower = -(checked_int128(1) << 127);
    return value <= upper && value >= lower;
  }
  static int128 widen(const checked_int128& value) {
    checked_int128 magnitude = value < 0 ? checked_int128(-value) : value;
    auto low = static_cast<std::uint64_t>(magnitude & checked_int128(~std::uint64_t(0)));
    auto high = static_cast<std::uint64_t>(magnitude >> 64);
    auto bits_value = static_cast<unsigned __int128>(high) << 64 | low;
    int128 result = static_cast<int128>(bits_value);
    return value < 0 ? -result : result;
  }
};

// Plain double: positions in metres and momenta in kg m/s, nothing rounded.
// The reference for cost and accuracy; not reversible.
template <>
struct NumberTraits<double> {
  static constexpr bool is_lattice = false;
  static constexpr int bits = 64;
  static constexpr const char* name = "double";
  static bool from_real(double y, double& out) {
    out = y;
    return std::isfinite(y);
  }
  static double to_double(double value) { return value; }
  static bool add(double a, double b, double& out) {
    out = a + b;
    return std::isfinite(out);
  }
  static bool sub(double a, double b, double& out) {
    out = a - b;
    return std::isfinite(out);
  }
  static bool negate(double a, double& out) {
    out = -a;
    return true;
  }
};

// Double-double state (double_double.hpp): only the state is held in it;
// kernels, pressures and the increments they give are computed in double,
// so the rounding left is about 1e-16 of each increment instead of 1e-16
// of the state it is added to.
template <>
struct NumberTraits<DoubleDouble> {
  static constexpr bool is_lattice = false;
  static constexpr int bits = 106;
  static constexpr const char* name = "double_double";
  static bool from_real(double y, DoubleDouble& out) {
    out = DoubleDouble(y);
    return std::isfinite(y);
  }
  static double to_double(const DoubleDouble& value) { return value.to_double(); }
  static bool add(const DoubleDouble& a, const DoubleDouble& b, DoubleDouble& out) {
    out = a + b;
    return std::isfinite(out.high);
  }
  static bool sub(const DoubleDouble& a, const DoubleDouble& b, DoubleDouble& out) {
    out = a - b;
    return std::isfinite(out.high);
  }
  static bool negate(const DoubleDouble& a, DoubleDouble& out) {
    out = -a;
    return true;
  }
};

// Quanta of the lattice: q = round(x / dq), p = round(m v / dp), both powers
// of two so that conversions are exact scalings.
struct Quanta {
  int position_exponent = 0; // dq = 2^position_exponent m
  int momentum_exponent = 0; // dp = 2^momentum_exponent kg m/s (per metre of depth in 2D)
  double position() const { return std::ldexp(1.0, position_exponent); }
  double momentum() const { return std::ldexp(1.0, momentum_exponent); }
};

// What a scene asks of the lattice, and what the choice made of it.
struct LatticeRequest {
  Width width = Width::int64;
  bool width_automatic = true;
  double position_resolution = 1e-9; // m
  double velocity_resolution = 1e-9; // m/s
  double max_speed = 100.0;          // m/s
  int headroom_bits = 8;
};

struct LatticeChoice {
  Width width = Width::int64;
  Quanta quanta;
  int bits_extent = 0;  // bits for the largest coordinate, sign included
  int bits_momentum = 0; // bits for the largest expected momentum, sign included
  int bits_needed = 0;  // the larger of the two plus headroom
  int bits_available = 0;
  int bits_headroom = 0;
  double extent = 0;   // m, the largest box extent plus walls
  double momentum = 0; // kg m/s, heaviest particle at max_speed
  std::string reason;
};

// Picks quanta from the resolutions and, for an automatic width, the
// narrowest integer that holds extent and momentum with headroom. Throws
// std::invalid_argument naming the bits when a forced width is too narrow.
LatticeChoice choose_lattice(const LatticeRequest& request, double extent, double min_mass,
                             double max_mass);

int width_bits(Width width);

// Decimal text of a non-negative 128-bit integer (no standard formatter
// handles __int128).
std::string decimal(int128 value);

} // namespace revsph
