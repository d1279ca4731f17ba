#include "revsph/lattice.hpp"

#include <doctest/doctest.h>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace revsph;

TEST_SUITE("lattice") {

TEST_CASE_TEMPLATE("rounding is odd-symmetric and nearest, halves away from zero", T, std::int32_t, std::int64_t,
                   int128, checked_int128) {
  using Traits = NumberTraits<T>;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double y = unit(random) * std::ldexp(1.0, i % 31);
    T plus{}, minus{};
    REQUIRE(Traits::from_real(y, plus));
    REQUIRE(Traits::from_real(-y, minus));
    T negated{};
    REQUIRE(Traits::negate(plus, negated));
    CHECK(negated == minus);
    CHECK(Traits::to_double(plus) == std::round(y));
  }
  // Exact halves and the values just below them.
  for (double y : {0.5, 1.5, 2.5, 0.49999999999999994, 1e15 + 0.5, 4503599627370495.5}) {
    if (Traits::bits == 32 && y > 1e9) continue;
    T plus{}, minus{};
    REQUIRE(Traits::from_real(y, plus));
    REQUIRE(Traits::from_real(-y, minus));
    CHECK(Traits::to_double(plus) == std::round(y));
    CHECK(Traits::to_double(minus) == -std::round(y));
  }
}

TEST_CASE("the batched pair loop's conversions give round_odd_to's integers and exact doubles below 2^51") {
  // Every magnitude class from 2^-60 to 2^51, random values and the cases
  // that break a naive rounding: exact halves of both parities, the value
  // just below one half, and the largest values allowed.
  std::vector<double> values;
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) values.push_back(unit(random) * std::ldexp(1.0, i % 112 - 60));
  for (double half : {0.5, 1.5, 2.5, 3.5, 2251799813685246.5, 1125899906842623.5, 0.49999999999999994,
                      2251799813685247.0, 2251799813685247.75, 0.0, 1e-300}) {
    values.push_back(half);
    values.push_back(-half);
  }
  while (values.size() % rounding_lanes != 0) values.push_back(0.0);
  std::vector<std::int64_t> rounded(values.size());
  REQUIRE(round_odd_small(values.data(), rounded.data(), static_cast<int>(values.size())));
  std::size_t differ_from_round_odd = 0, differ_from_nearest_even = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    REQUIRE(std::fabs(values[k]) < small_conversion_limit);
    differ_from_round_odd += rounded[k] != round_odd_to<std::int64_t>(values[k]);
    // Control: rounding with ties to even, what y + 1.5 * 2^52 alone gives, differs at the halves.
    differ_from_nearest_even += rounded[k] != static_cast<std::int64_t>(std::nearbyint(values[k]));
  }
  CHECK(differ_from_round_odd == 0);
  CHECK(differ_from_nearest_even >= 6);
  // Out of range, NaN and infinities included, is reported, in either lane.
  for (double outside : {2251799813685248.0, -3e18, std::nan(""), -std::numeric_limits<double>::infinity()}) {
    for (int lane = 0; lane < rounding_lanes; ++lane) {
      double lanes[rounding_lanes] = {1.5, -2.5, 0.5, 7.0};
      std::int64_t out[rounding_lanes];
      lanes[lane] = outside;
      CHECK_FALSE(round_odd_small(lanes, out, rounding_lanes));
      lanes[lane] = 3.5; // control: in range, every lane passes
      CHECK(round_odd_small(lanes, out, rounding_lanes));
    }
  }
  // int64 to double: exact, so equal to the conversion instruction's value, up to |v| < 2^51.
  std::uniform_int_distribution<std::int64_t> integers(-(std::int64_t(1) << 51) + 1, (std::int64_t(1) << 51) - 1);
  std::size_t conversions_differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t v = i % 2 == 0 ? integers(random) : (integers(random) >> (i % 50));
    conversions_differ += small_to_double(v) != static_cast<double>(v);
  }
  for (std::int64_t v : {std::int64_t(0), std::int64_t(-1), (std::int64_t(1) << 51) - 1, -(std::int64_t(1) << 51) + 1}) {
    conversions_differ += small_to_double(v) != static_cast<double>(v);
  }
  CHECK(conversions_differ == 0);
  // Control: outside the range the trick no longer converts.
  CHECK(small_to_double(std::int64_t(1) << 53) != std::ldexp(1.0, 53));
}

TEST_CASE_TEMPLATE("conversion and addition report overflow instead of wrapping", T, std::int32_t, std::int64_t,
                   int128, checked_int128) {
  using Traits = NumberTraits<T>;
  const double edge = std::ldexp(1.0, Traits::bits - 1);
  T value{};
  // Conversion keeps to the symmetric range |y| < 2^(bits-1), so that
  // negating a converted value can never overflow.
  CHECK_FALSE(Traits::from_real(edge, value));
  CHECK_FALSE(Traits::from_real(-edge, value));
  CHECK_FALSE(Traits::from_real(-edge * 1.5, value));
  CHECK_FALSE(Traits::from_real(std::nan(""), value));
  CHECK_FALSE(Traits::from_real(INFINITY, value));
  CHECK(Traits::from_real(std::nextafter(edge, 0.0), value));
  T one{}, out{};
  REQUIRE(Traits::from_real(1.0, one));
  // The extremes (-2^(bits-1) and 2^(bits-1) - 1), built exactly.
  T largest = T(0), smallest = T(0);
  if constexpr (std::is_same_v<T, checked_int128>) {
    largest = (checked_int128(1) << 127) - 1;
    smallest = -(checked_int128(1) << 127);
  } else {
    largest = std::numeric_limits<T>::max();
    smallest = std::numeric_limits<T>::min();
  }
  CHECK_FALSE(Traits::sub(smallest, one, out)); // below the minimum
  CHECK_FALSE(Traits::negate(smallest, out));   // -min does not fit
  CHECK_FALSE(Traits::add(largest, one, out));
  CHECK(Traits::add(largest, -one, out));
}

TEST_CASE("the checked 128-bit mode agrees with native __int128 on the two's-complement image") {
  std::mt19937_64 random(3);
  for (int i = 0; i < 1000; ++i) {
    const double y = (static_cast<double>(random()) - 9.2e18) * std::ldexp(1.0, i % 60);
    int128 native = 0;
    checked_int128 checked = 0;
    REQUIRE(NumberTraits<int128>::from_real(y, native));
    REQUIRE(NumberTraits<checked_int128>::from_real(y, checked));
    CHECK(NumberTraits<checked_int128>::widen(checked) == native);
  }
}

TEST_CASE("128-bit integers print in decimal") {
  CHECK(decimal(0) == "0");
  CHECK(decimal(-42) == "-42");
  CHECK(decimal(static_cast<int128>(1) << 100) == "1267650600228229401496703205376");
  CHECK(decimal(-(static_cast<int128>(1) << 127)) == "-170141183460469231731687303715884105728");
}

TEST_CASE("width choice: the narrowest width that fits, and a forced narrow width is refused with the bits") {
  LatticeRequest request;
  request.position_resolution = 1e-6;
  request.velocity_resolution = 1e-3;
  request.max_speed = 10.0;
  request.headroom_bits = 4;
  LatticeChoice small = choose_lattice(request, 1.0, 1e-3, 1e-3);
  CHECK(small.width == Width::int32);
  CHECK(small.quanta.position_exponent == -20); // 2^-20 <= 1e-6 < 2^-19
  CHECK(small.bits_needed <= 32);

  request.position_resolution = 1e-9;
  LatticeChoice medium = choose_lattice(request, 4.0, 0.1, 0.1);
  CHECK(medium.width == Width::int64);
  CHECK(medium.bits_extent == 1 + 33); // 2 * 4 m / 2^-30 m = 2^33: 33 bits of magnitude (q < 2^33) and a sign

  request.position_resolution = 1e-15;
  request.velocity_resolution = 1e-12;
  LatticeChoice large = choose_lattice(request, 1e5, 1e-3, 1e6);
  CHECK(large.width == Width::int128);

  request.width_automatic = false;
  request.width = Width::int32;
  request.position_resolution = 1e-9;
  request.velocity_resolution = 1e-3;
  try {
    choose_lattice(request, 4.0, 0.1, 0.1);
    FAIL("int32 accepted for a scene that needs more bits");
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    CHECK(message.find("needs 34 bits") != std::string::npos);
    CHECK(message.find("int32") != std::string::npos);
  }
}

} // TEST_SUITE
