#include "revsph/information_buffer.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace revsph;

namespace {

namespace detail = information_buffer_detail;

big_integer power_of_two(unsigned exponent) { return big_integer(1) << exponent; }

template <class T>
big_integer big(const T& value) {
  int128 wide = 0;
  REQUIRE(detail::widen(value, wide));
  return detail::to_big(wide);
}

template <class T>
int128 wide(const T& value) {
  int128 out = 0;
  REQUIRE(detail::widen(value, out));
  return out;
}

template <class T>
T from_int128(int128 value) {
  T out{};
  REQUIRE(detail::narrow(value, out));
  return out;
}

// The two's-complement extremes of each lattice width.
template <class T>
int128 lowest() {
  return std::is_same_v<T, std::int32_t>   ? int128(INT32_MIN)
         : std::is_same_v<T, std::int64_t> ? int128(INT64_MIN)
                                           : static_cast<int128>(uint128(1) << 127);
}
template <class T>
int128 highest() {
  return std::is_same_v<T, std::int32_t>   ? int128(INT32_MAX)
         : std::is_same_v<T, std::int64_t> ? int128(INT64_MAX)
                                           : static_cast<int128>((uint128(1) << 127) - 1);
}
template <class T>
constexpr int width_of() {
  return std::is_same_v<T, std::int32_t> ? 32 : std::is_same_v<T, std::int64_t> ? 64 : 128;
}

uint128 random_uint128(std::mt19937_64& random) {
  return static_cast<uint128>(random()) << 64 | random();
}

// A random value of the width, spread over all magnitudes (random bit
// length) so that small values, negative values and extremes all occur.
template <class T>
T random_number(std::mt19937_64& random) {
  const int bits = width_of<T>();
  const int length = static_cast<int>(random() % bits); // magnitude below 2^length
  uint128 magnitude = length == 0 ? 0 : random_uint128(random) >> (128 - length);
  int128 value = static_cast<int128>(magnitude);
  if (random() & 1) value = -value - (random() & 1); // reaches -2^(bits-1)
  return from_int128<T>(value);
}

big_integer random_buffer_value(std::mt19937_64& random) {
  switch (random() % 5) {
  case 0: return 0;
  case 1: return random() % 1000;
  case 2: return detail::to_big(random_uint128(random) >> (random() % 128));
  case 3: return (big_integer(1) << 128) - 1 - (random() % 3); // the top of the inline word
  default: {
    big_integer value = 0;
    const int words = 3 + static_cast<int>(random() % 6);
    for (int i = 0; i < words; ++i) value = value << 64 | big_integer(random());
    return value;
  }
  }
}

big_integer floor_remainder(const big_integer& numerator, const big_integer& divisor) {
  return ((numerator % divisor) + divisor) % divisor;
}

// The rule written directly in big integers, as an independent model:
//     s = B mod a; B = B div a; x = (p - r) a + s;
//     B = B b + (x mod b); p = r + x div b      (floor division, b > 0)
// squeeze is a = n, b = d; unsqueeze is a = d, b = n.
void model_exchange(big_integer& p, const big_integer& reference, big_integer& buffer, std::uint64_t pull,
                    std::uint64_t push) {
  const big_integer s = buffer % pull;
  buffer /= pull;
  const big_integer x = (p - reference) * pull + s;
  const big_integer remainder = floor_remainder(x, big_integer(push));
  buffer = buffer * push + remainder;
  p = reference + (x - remainder) / push;
}

struct Factor {
  std::uint64_t numerator;
  std::uint64_t denominator;
};

// Tabulated factors (d = 2^32), small ones, non-power-of-two denominators
// (the general division path) and the largest 64-bit ones.
const std::array<Factor, 8> factors = {{{keep_factor_numerator(4.0e-3), keep_factor_denominator},
                                        {keep_factor_numerator(0.3), keep_factor_denominator},
                                        {keep_factor_denominator - 1, keep_factor_denominator},
                                        {1, keep_factor_denominator},
                                        {3, 8},
                                        {5, 7},
                                        {~std::uint64_t(0) - 2, ~std::uint64_t(0)},
                                        {(std::uint64_t(1) << 63) - 12345, std::uint64_t(1) << 63}}};

} // namespace

TEST_SUITE("information_buffer") {

TEST_CASE("floor_divmod rounds the quotient down and keeps the remainder in [0, divisor)") {
  std::mt19937_64 random(17);
  const std::array<std::uint64_t, 7> divisors = {1, 2, 7, 1000000007, std::uint64_t(1) << 32,
                                                 std::uint64_t(1) << 63, ~std::uint64_t(0)};
  int truncation_differs = 0;
  for (int i = 0; i < 20000; ++i) {
    int128 numerator = static_cast<int128>(random_uint128(random) >> (random() % 128));
    if (random() & 1) numerator = -numerator;
    if (i == 0) numerator = lowest<int128>();
    if (i == 1) numerator = highest<int128>();
    for (std::uint64_t divisor : divisors) {
      const FloorDivision128 out = floor_divmod(numerator, divisor);
      CHECK(out.remainder < divisor);
      big_integer recombined = detail::to_big(out.quotient);
      recombined *= divisor;
      recombined += out.remainder;
      CHECK(recombined == detail::to_big(numerator));
      const FloorDivisionBig wide = floor_divmod(detail::to_big(numerator), divisor);
      CHECK(wide.quotient == detail::to_big(out.quotient));
      CHECK(wide.remainder == out.remainder);
      // Control: C++ truncation differs exactly for a negative non-multiple.
      const int128 truncated = numerator / static_cast<int128>(divisor);
      const bool exact_multiple = numerator % static_cast<int128>(divisor) == 0;
      CHECK((truncated != out.quotient) == (numerator < 0 && !exact_multiple));
      truncation_differs += truncated != out.quotient;
    }
  }
  CHECK(truncation_differs > 10000);
  CHECK_THROWS_AS(floor_divmod(int128(5), 0), std::invalid_argument);
  CHECK_THROWS_AS(floor_divmod(big_integer(5), 0), std::invalid_argument);
  CHECK_THROWS_AS(floor_divmod(InformationBuffer(5), 0), std::invalid_argument);

  // The buffer's division, on both storages, leaves its argument alone.
  for (const big_integer& value : {big_integer(0), big_integer(1000001), power_of_two(128) - 1,
                                   power_of_two(128) * 3 + 5, power_of_two(777) + 1}) {
    const InformationBuffer buffer = InformationBuffer::from_big_integer(value);
    for (std::uint64_t divisor : divisors) {
      const FloorDivisionBuffer out = floor_divmod(buffer, divisor);
      CHECK(out.quotient.to_big_integer() == value / divisor);
      CHECK(out.remainder == static_cast<std::uint64_t>(value % divisor));
      CHECK(buffer.to_big_integer() == value);
    }
  }
}

TEST_CASE("the buffer moves to cpp_int at 2^128 instead of wrapping, and back when it shrinks") {
  InformationBuffer buffer(~uint128(0)); // 2^128 - 1, the largest inline value
  CHECK(buffer.is_inline());
  CHECK(buffer.bit_length() == 128);
  buffer.multiply_add(1, 1); // 2^128: only the addition overflows
  CHECK_FALSE(buffer.is_inline());
  CHECK(buffer.to_big_integer() == power_of_two(128));
  CHECK(buffer.bit_length() == 129);
  CHECK(buffer.divide_in_place(2) == 0); // 2^127: back inline
  CHECK(buffer.is_inline());
  CHECK(buffer.to_big_integer() == power_of_two(127));

  // Repeated growth by a multiplier whose product overflows.
  big_integer model = 12345;
  InformationBuffer grown(12345);
  std::mt19937_64 random(3);
  for (int i = 0; i < 40; ++i) {
    const std::uint64_t multiplier = random() | 1, addend = random() % multiplier;
    grown.multiply_add(multiplier, addend);
    model = model * multiplier + addend;
    CHECK(grown.to_big_integer() == model);
    CHECK(grown.is_inline() == (model < power_of_two(128)));
    CHECK(grown.bit_length() == boost::multiprecision::msb(model) + 1);
  }
  CHECK(grown.bit_length() > 2000);
  for (int i = 0; i < 60; ++i) {
    const std::uint64_t divisor = random() | 1;
    CHECK(grown.divide_in_place(divisor) == static_cast<std::uint64_t>(model % divisor));
    model /= divisor;
    CHECK(grown.to_big_integer() == model);
    CHECK(grown.is_inline() == (model < power_of_two(128)));
  }
  CHECK(grown.is_zero());
  CHECK(grown.bit_length() == 0);

  // Equality is by value whatever path built it (canonical storage).
  InformationBuffer direct = InformationBuffer::from_big_integer(power_of_two(127));
  CHECK(direct == buffer);
  CHECK(direct.is_inline());
  CHECK_FALSE(InformationBuffer::from_big_integer(power_of_two(128)).is_inline());
  CHECK_THROWS_AS(InformationBuffer::from_big_integer(-1), std::invalid_argument);
  // Copies are deep.
  InformationBuffer large = InformationBuffer::from_big_integer(power_of_two(300) + 7);
  InformationBuffer copy = large;
  CHECK(copy.divide_in_place(2) == 1);
  CHECK(large.to_big_integer() == power_of_two(300) + 7);
  CHECK_FALSE(copy == large);
  // A zero multiplier (not used by the squeeze) also returns to the word.
  copy.multiply_add(0, 9);
  CHECK(copy.is_inline());
  CHECK(copy == InformationBuffer(9));
}

TEST_CASE_TEMPLATE("squeeze and unsqueeze follow the two-line rule exactly, on random (p, B) of every width", T,
                   std::int32_t, std::int64_t, int128, checked_int128) {
  std::mt19937_64 random(width_of<T>() + 100);
  int negative = 0, zero_buffer = 0, unsqueeze_overflow = 0;
  for (int i = 0; i < 4000; ++i) {
    const Factor factor = factors[i % factors.size()];
    T p = random_number<T>(random);
    const T p_start = p;
    const big_integer buffer_start = random_buffer_value(random);
    InformationBuffer buffer = InformationBuffer::from_big_integer(buffer_start);
    negative += p < 0;
    zero_buffer += buffer_start == 0;

    big_integer model_p = big(p), model_buffer = buffer_start;
    model_exchange(model_p, 0, model_buffer, factor.numerator, factor.denominator);
    REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
    CHECK(big(p) == model_p);
    CHECK(buffer.to_big_integer() == model_buffer);

    // The inverse restores exactly.
    REQUIRE(unsqueeze(p, buffer, factor.numerator, factor.denominator));
    CHECK(p == p_start);
    CHECK(buffer.to_big_integer() == buffer_start);

    // And the other composition: unsqueeze, where the result fits, then
    // squeeze is the identity too (the map is onto as well as one-to-one).
    big_integer inverse_p = big(p), inverse_buffer = buffer_start;
    model_exchange(inverse_p, 0, inverse_buffer, factor.denominator, factor.numerator);
    const bool fits = inverse_p >= detail::to_big(lowest<T>()) && inverse_p <= detail::to_big(highest<T>());
    CHECK(unsqueeze(p, buffer, factor.numerator, factor.denominator) == fits);
    if (fits) {
      CHECK(big(p) == inverse_p);
      CHECK(buffer.to_big_integer() == inverse_buffer);
      REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
    } else {
      ++unsqueeze_overflow;
    }
    CHECK(p == p_start);
    CHECK(buffer.to_big_integer() == buffer_start);
  }
  CHECK(negative > 1000);
  CHECK(zero_buffer > 400);
  CHECK(unsqueeze_overflow > 0); // the overflow branch was exercised
}

TEST_CASE_TEMPLATE("squeeze inverts exactly at the extremes of every width", T, std::int32_t, std::int64_t, int128,
                   checked_int128) {
  const std::vector<int128> momenta = {lowest<T>(), lowest<T>() + 1, -(int128(1) << 20) - 1, -2, -1, 0, 1, 2,
                                       highest<T>() - 1, highest<T>()};
  const std::vector<big_integer> buffers = {0, 1, 2, 6, power_of_two(32) - 1, power_of_two(64) - 1,
                                            power_of_two(128) - 1, power_of_two(128), power_of_two(300) + 12345};
  for (const Factor& factor : factors) {
    for (int128 start : momenta) {
      for (const big_integer& buffer_start : buffers) {
        T p = from_int128<T>(start);
        InformationBuffer buffer = InformationBuffer::from_big_integer(buffer_start);
        big_integer model_p = big(p), model_buffer = buffer_start;
        model_exchange(model_p, 0, model_buffer, factor.numerator, factor.denominator);
        REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
        CHECK(big(p) == model_p);
        CHECK(buffer.to_big_integer() == model_buffer);
        REQUIRE(unsqueeze(p, buffer, factor.numerator, factor.denominator));
        CHECK(big(p) == detail::to_big(start));
        CHECK(buffer.to_big_integer() == buffer_start);
      }
    }
  }
}

TEST_CASE("squeeze is one-to-one and onto on a box of (p, B), checked exhaustively") {
  for (const Factor factor : {Factor{3, 8}, Factor{5, 7}, Factor{7, 16}}) {
    // One-to-one: distinct (p, B) give distinct images.
    std::set<std::pair<std::int32_t, std::uint64_t>> images;
    int count = 0;
    for (std::int32_t start = -60; start <= 60; ++start) {
      for (std::uint64_t buffer_start = 0; buffer_start < 300; ++buffer_start, ++count) {
        std::int32_t p = start;
        InformationBuffer buffer(buffer_start);
        REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
        REQUIRE(buffer.is_inline());
        images.insert({p, static_cast<std::uint64_t>(buffer.to_big_integer())});
      }
    }
    CHECK(images.size() == static_cast<std::size_t>(count));
    // Onto: every (p', B') in a box is the image of the (p, B) unsqueeze gives.
    for (std::int32_t target = -20; target <= 20; ++target) {
      for (std::uint64_t buffer_target = 0; buffer_target < 300; ++buffer_target) {
        std::int32_t p = target;
        InformationBuffer buffer(buffer_target);
        REQUIRE(unsqueeze(p, buffer, factor.numerator, factor.denominator));
        REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
        CHECK(p == target);
        CHECK(buffer == InformationBuffer(buffer_target));
      }
    }
  }
}

TEST_CASE_TEMPLATE("the squeezed momentum is within one lattice unit of p n / d", T, std::int32_t, std::int64_t,
                   int128, checked_int128) {
  // p' = floor((p n + s) / d) with 0 <= s < n gives p n - d < p' d < p n + n,
  // so |p' - p n / d| < max(1, n / d) = 1 lattice unit.
  std::mt19937_64 random(width_of<T>() + 7);
  for (int i = 0; i < 5000; ++i) {
    const Factor factor = factors[i % factors.size()];
    T p = random_number<T>(random);
    const big_integer start = big(p);
    InformationBuffer buffer = InformationBuffer::from_big_integer(random_buffer_value(random));
    REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
    const big_integer scaled = big(p) * factor.denominator, target = start * factor.numerator;
    CHECK(scaled > target - factor.denominator);
    CHECK(scaled < target + factor.numerator);
    // The forward step never leaves the interval between p and 0 (or -1).
    if (start >= 0) CHECK((big(p) >= 0 && big(p) <= start));
    else CHECK((big(p) >= start && big(p) <= -1));
  }
}

TEST_CASE("with well-mixed buffer digits the squeeze is biased by -(1 - n/d)/2 lattice units on average") {
  // p' = floor(p n / d + s / d) with the dither s / d spread over [0, n/d)
  // instead of [0, 1): the mean error is -(1 - n/d)/2. Standard error of
  // the mean here about 0.3 / sqrt(10^5) = 0.001; tolerance 0.005.
  for (double rate_dt : {0.5, 0.1, 4.0e-3}) {
    const std::uint64_t n = keep_factor_numerator(rate_dt), d = keep_factor_denominator;
    std::mt19937_64 random(41);
    InformationBuffer buffer(random_uint128(random));
    double sum = 0;
    const int samples = 100000;
    for (int i = 0; i < samples; ++i) {
      const std::int64_t start = static_cast<std::int64_t>(random() >> 20) - (std::int64_t(1) << 43);
      std::int64_t p = start;
      REQUIRE(squeeze(p, buffer, n, d));
      const int128 error_times_d = int128(p) * int128(d) - int128(start) * int128(n); // exact, in (-d, n)
      sum += static_cast<double>(error_times_d) / static_cast<double>(d);
    }
    const double expected = -(1.0 - static_cast<double>(n) / static_cast<double>(d)) / 2.0;
    CHECK(std::fabs(sum / samples - expected) < 0.005);
  }
}

TEST_CASE("control: an inverse with truncating division does not restore a negative p") {
  // The same inverse as unsqueeze but with C++ truncating / and %, as a
  // careless implementation would write it. It agrees with the floor
  // inverse for p >= 0 and must differ for negative p, which shows that the
  // floor convention is what makes the negative half invertible.
  const Factor factor{keep_factor_numerator(4.0e-3), keep_factor_denominator};
  auto truncating_inverse = [&](int128& p, big_integer& buffer) {
    const big_integer s = buffer % factor.denominator;
    buffer /= factor.denominator;
    const big_integer x = detail::to_big(p) * factor.denominator + s;
    const big_integer remainder = x % factor.numerator; // sign of x: negative for x < 0
    buffer = buffer * factor.numerator + remainder;
    p = [&] {
      int128 out = 0;
      REQUIRE(detail::to_int128(x / factor.numerator, out));
      return out;
    }();
  };
  std::mt19937_64 random(23);
  int negative_cases = 0, negative_failures = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::int64_t start = static_cast<std::int64_t>(random() >> 20) * ((i & 1) ? -1 : 1);
    const big_integer buffer_start = random_buffer_value(random);
    std::int64_t p = start;
    InformationBuffer buffer = InformationBuffer::from_big_integer(buffer_start);
    REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
    int128 wrong_p = p;
    big_integer wrong_buffer = buffer.to_big_integer();
    truncating_inverse(wrong_p, wrong_buffer);
    REQUIRE(unsqueeze(p, buffer, factor.numerator, factor.denominator));
    CHECK(p == start); // the floor inverse always restores
    const bool restored = wrong_p == start && wrong_buffer == buffer_start;
    if (start >= 0) {
      CHECK(restored);
    } else {
      // Truncation and floor agree only when x = p n + s is a multiple of
      // n, that is when the digit s = B mod n pulled was 0.
      ++negative_cases;
      CHECK(restored == (buffer_start % factor.numerator == 0));
      negative_failures += !restored;
    }
  }
  CHECK(negative_cases == 1000);
  CHECK(negative_failures > 600);
}

TEST_CASE_TEMPLATE("unsqueeze reports a result beyond the width and leaves p and B unchanged", T, std::int32_t,
                   std::int64_t, int128, checked_int128) {
  const std::uint64_t half = keep_factor_denominator / 2;
  for (int128 start : {highest<T>(), highest<T>() / 2 + 1, lowest<T>(), lowest<T>() / 2 - 1}) {
    for (const big_integer& buffer_start : {big_integer(0), big_integer(12345), power_of_two(200) + 3}) {
      T p = from_int128<T>(start);
      InformationBuffer buffer = InformationBuffer::from_big_integer(buffer_start);
      CHECK_FALSE(unsqueeze(p, buffer, half, keep_factor_denominator)); // p d / n = 2 p
      CHECK(big(p) == detail::to_big(start));
      CHECK(buffer.to_big_integer() == buffer_start);
    }
  }
  // Half the range doubles to within it: no false alarm at the edge.
  T p = from_int128<T>(highest<T>() / 2);
  InformationBuffer buffer; // B = 0: the digit pulled is 0, so p' = 2 p exactly
  REQUIRE(unsqueeze(p, buffer, half, keep_factor_denominator));
  CHECK(big(p) == detail::to_big(highest<T>() / 2) * 2);
  CHECK(buffer.is_zero());
}

TEST_CASE_TEMPLATE("squeeze_deviation damps p - r exactly and inverts, also when p - r exceeds 128 bits", T,
                   std::int32_t, std::int64_t, int128, checked_int128) {
  std::mt19937_64 random(width_of<T>() + 31);
  for (int i = 0; i < 4000; ++i) {
    const Factor factor = factors[i % factors.size()];
    T p = random_number<T>(random);
    T reference = random_number<T>(random);
    if (i % 97 == 0) { // the widest deviation of the width
      p = from_int128<T>(highest<T>());
      reference = from_int128<T>(lowest<T>());
    }
    if (i % 97 == 1) {
      p = from_int128<T>(lowest<T>());
      reference = from_int128<T>(highest<T>());
    }
    const T p_start = p;
    const big_integer buffer_start = random_buffer_value(random);
    InformationBuffer buffer = InformationBuffer::from_big_integer(buffer_start);
    big_integer model_p = big(p), model_buffer = buffer_start;
    model_exchange(model_p, big(reference), model_buffer, factor.numerator, factor.denominator);
    REQUIRE(squeeze_deviation(p, reference, buffer, factor.numerator, factor.denominator));
    CHECK(big(p) == model_p);
    CHECK(buffer.to_big_integer() == model_buffer);
    // Between p and r: the deviation keeps its sign and shrinks.
    const big_integer deviation_start = big(p_start) - big(reference), deviation = big(p) - big(reference);
    if (deviation_start >= 0) CHECK((deviation >= 0 && deviation <= deviation_start));
    else CHECK((deviation >= deviation_start && deviation <= -1));
    REQUIRE(unsqueeze_deviation(p, reference, buffer, factor.numerator, factor.denominator));
    CHECK(p == p_start);
    CHECK(buffer.to_big_integer() == buffer_start);
  }
  // A zero reference is the plain squeeze.
  T a = from_int128<T>(-123456789), b = a;
  InformationBuffer buffer_a(987654321), buffer_b(987654321);
  REQUIRE(squeeze(a, buffer_a, 5, 7));
  REQUIRE(squeeze_deviation(b, T(0), buffer_b, 5, 7));
  CHECK(a == b);
  CHECK(buffer_a == buffer_b);
  // The inverse of a deviation that would leave the width is refused.
  T p = from_int128<T>(highest<T>());
  const T reference = from_int128<T>(0);
  InformationBuffer buffer(77);
  CHECK_FALSE(unsqueeze_deviation(p, reference, buffer, 3, 8));
  CHECK(big(p) == detail::to_big(highest<T>()));
  CHECK(buffer == InformationBuffer(77));
}

TEST_CASE_TEMPLATE("10000 damped steps grow the buffer past 128 bits and 10000 inverse steps restore it", T,
                   std::int32_t, std::int64_t, int128, checked_int128) {
  // A damped trajectory with kicks between the squeezes, as in a stepper:
  // forward squeeze then kick; backward unkick then unsqueeze.
  const Factor factor{keep_factor_numerator(0.1), keep_factor_denominator}; // 0.152 bits a step
  const int steps = 10000;
  std::mt19937_64 random(width_of<T>());
  std::vector<std::int32_t> kicks(steps);
  for (auto& kick : kicks) kick = static_cast<std::int32_t>(random() % 2001) - 1000;
  T p = from_int128<T>(-5000);
  const T p_start = p;
  InformationBuffer buffer;
  std::vector<std::uint64_t> hashes;
  for (int step = 0; step < steps; ++step) {
    StateHash hash;
    hash.mix(wide(p));
    buffer.mix_into(hash);
    hashes.push_back(hash.value());
    REQUIRE(squeeze(p, buffer, factor.numerator, factor.denominator));
    p = from_int128<T>(wide(p) + kicks[step]);
  }
  CHECK_FALSE(buffer.is_inline());
  const double expected_bits = steps * bits_per_squeeze(factor.numerator, factor.denominator);
  CHECK(buffer.bit_length() > expected_bits - 40);
  CHECK(buffer.bit_length() < expected_bits + 40);
  for (int step = steps; step-- > 0;) {
    p = from_int128<T>(wide(p) - kicks[step]);
    REQUIRE(unsqueeze(p, buffer, factor.numerator, factor.denominator));
    StateHash hash;
    hash.mix(wide(p));
    buffer.mix_into(hash);
    REQUIRE(hash.value() == hashes[step]); // every intermediate state comes back
  }
  CHECK(p == p_start);
  CHECK(buffer.is_zero());
  CHECK(buffer.is_inline());
}

TEST_CASE("10^5 squeezes grow the buffer by log2(d / n) bits each") {
  // Bounds (L = log2(d / n), B_k the buffer after k squeezes, from B_0 = 0):
  // B_{k+1} <= B_k d / n + d - 1 gives B_k < c (d / n)^k with
  // c = (d - 1) n / (d - n), so bits_k <= k L + log2 c + 1; and once
  // B_j >> d n / (d - n) the growth from j to k is (k - j) L to within the
  // rounding of the bit length, one bit.
  for (double rate_dt : {1.0e-2, 1.0e-3}) {
    const std::uint64_t n = keep_factor_numerator(rate_dt), d = keep_factor_denominator;
    const double per_step = bits_per_squeeze(n, d);
    CHECK(per_step == doctest::Approx(-std::log2(1.0 - rate_dt)).epsilon(1e-6));
    const double log2_c = std::log2(static_cast<double>(d - 1) * static_cast<double>(n) / static_cast<double>(d - n));
    const int steps = 100000;
    std::int64_t p = 0;
    InformationBuffer buffer;
    std::uint64_t bits_half = 0;
    for (int step = 1; step <= steps; ++step) {
      p = 123456789; // the same p every step: a component damped and driven back
      REQUIRE(squeeze(p, buffer, n, d));
      const auto bits = static_cast<double>(buffer.bit_length());
      if (step % 1000 == 0) {
        CHECK(bits <= step * per_step + log2_c + 1);
        // No proven lower bound from B = 0; observed: never below k L (the
        // first digit pushed gives about log2 d bits to start from), so a
        // 2-bit margin.
        CHECK(bits >= step * per_step - 2);
      }
      if (step == steps / 2) bits_half = buffer.bit_length();
    }
    const double growth = static_cast<double>(buffer.bit_length()) - static_cast<double>(bits_half);
    CHECK(std::fabs(growth - (steps / 2) * per_step) <= 1.0 + 1e-6);
    MESSAGE("rate dt " << rate_dt << ": " << buffer.bit_length() << " bits after " << steps << " squeezes, "
                       << steps * per_step << " expected from " << per_step << " bits a squeeze");
  }
}

TEST_CASE("buffer serialisation to bytes and hexadecimal round-trips, and the hash depends on the value only") {
  std::mt19937_64 random(5);
  std::vector<big_integer> values = {0, 1, 255, 256, power_of_two(64) - 1, power_of_two(64), power_of_two(128) - 1,
                                     power_of_two(128), power_of_two(1000) + 1};
  for (int i = 0; i < 200; ++i) values.push_back(random_buffer_value(random));
  std::set<std::uint64_t> hashes;
  std::set<big_integer> distinct;
  for (const big_integer& value : values) {
    const InformationBuffer buffer = InformationBuffer::from_big_integer(value);
    const std::vector<std::uint8_t> bytes = buffer.to_bytes();
    CHECK((bytes.empty() || bytes.back() != 0)); // shortest form
    CHECK(bytes.size() == (buffer.bit_length() + 7) / 8);
    CHECK(InformationBuffer::from_bytes(bytes) == buffer);
    std::vector<std::uint8_t> padded = bytes;
    padded.resize(bytes.size() + 5, 0);
    CHECK(InformationBuffer::from_bytes(padded) == buffer);
    const std::string hex = buffer.to_hex();
    CHECK(InformationBuffer::from_hex(hex) == buffer);
    CHECK(big_integer("0x" + hex) == value); // Boost's own parser agrees
    std::string upper = "000" + hex;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    CHECK(InformationBuffer::from_hex(upper) == buffer);
    StateHash hash;
    buffer.mix_into(hash);
    if (distinct.insert(value).second) hashes.insert(hash.value());
  }
  CHECK(hashes.size() == distinct.size()); // no collisions among these values
  CHECK(InformationBuffer().to_hex() == "0");
  CHECK(InformationBuffer(uint128(0xabc)).to_hex() == "abc");
  CHECK_THROWS_AS(InformationBuffer::from_hex(""), std::invalid_argument);
  CHECK_THROWS_AS(InformationBuffer::from_hex("12g4"), std::invalid_argument);
  CHECK_THROWS_AS(InformationBuffer::from_hex("-1"), std::invalid_argument);

  // Storage does not enter the hash: a value that went through cpp_int and
  // came back hashes like one built inline.
  InformationBuffer travelled(~uint128(0));
  travelled.multiply_add(3, 2);
  CHECK_FALSE(travelled.is_inline());
  CHECK(travelled.divide_in_place(3) == 2);
  CHECK(travelled.is_inline());
  StateHash first, second;
  travelled.mix_into(first);
  InformationBuffer(~uint128(0)).mix_into(second);
  CHECK(first.value() == second.value());
  // The hash is fixed by the rule (word count, then 128-bit words), not by
  // the implementation of the moment: it equals the same mixing done by hand.
  StateHash by_hand;
  by_hand.mix(int128(2));
  by_hand.mix(int128(7));
  by_hand.mix(int128(1));
  StateHash by_buffer;
  InformationBuffer::from_big_integer(power_of_two(128) + 7).mix_into(by_buffer);
  CHECK(by_buffer.value() == by_hand.value());
}

TEST_CASE("keep_factor_numerator rounds 1 - rate dt to the nearest multiple of 2^-32") {
  const double d = static_cast<double>(keep_factor_denominator);
  CHECK(keep_factor_numerator(0.0) == keep_factor_denominator); // n == d: no damping
  CHECK(keep_factor_numerator(1.0e-12) == keep_factor_denominator);
  CHECK(keep_factor_numerator(0.5) == keep_factor_denominator / 2);
  CHECK(keep_factor_numerator(std::ldexp(1.0, -33)) == keep_factor_denominator - 1); // a half: more damping
  CHECK(keep_factor_numerator(std::nextafter(std::ldexp(1.0, -33), 0.0)) == keep_factor_denominator);
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const double rate_dt = i % 2 ? unit(random) * 0.999 : std::pow(10.0, -12.0 * unit(random));
    const std::uint64_t n = keep_factor_numerator(rate_dt);
    REQUIRE(n >= 1);
    REQUIRE(n <= keep_factor_denominator);
    // Exact in double: removed quanta and rate dt 2^32 differ by at most 1/2.
    const double removed = static_cast<double>(keep_factor_denominator - n);
    CHECK(std::fabs(removed - std::ldexp(rate_dt, 32)) <= 0.5);
    CHECK(std::fabs(static_cast<double>(n) / d - (1.0 - rate_dt)) <= std::ldexp(1.0, -33) + 1e-16);
  }
  CHECK(bits_per_squeeze(keep_factor_numerator(1.0e-3), keep_factor_denominator) ==
        doctest::Approx(1.4434e-3).epsilon(1e-3));
  CHECK_THROWS_AS(keep_factor_numerator(-1.0e-3), std::invalid_argument);
  CHECK_THROWS_AS(keep_factor_numerator(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(keep_factor_numerator(INFINITY), std::invalid_argument);
  CHECK_THROWS_AS(keep_factor_numerator(1.0), std::invalid_argument);
  CHECK(keep_factor_numerator(1.0 - std::ldexp(1.0, -31)) == 2);
}

TEST_CASE("n == d is the identity; a factor outside 0 < n <= d is refused") {
  std::int64_t p = -77;
  InformationBuffer buffer(5);
  REQUIRE(squeeze(p, buffer, keep_factor_denominator, keep_factor_denominator));
  REQUIRE(unsqueeze(p, buffer, keep_factor_denominator, keep_factor_denominator));
  CHECK(p == -77);
  CHECK(buffer == InformationBuffer(5));
  CHECK_THROWS_AS((void)squeeze(p, buffer, 0, 8), std::invalid_argument);
  CHECK_THROWS_AS((void)squeeze(p, buffer, 9, 8), std::invalid_argument);
  CHECK_THROWS_AS((void)unsqueeze(p, buffer, 0, 8), std::invalid_argument);
  CHECK_THROWS_AS((void)squeeze_deviation(p, std::int64_t(3), buffer, 9, 8), std::invalid_argument);
  CHECK(p == -77);
  CHECK(buffer == InformationBuffer(5));
}

} // TEST_SUITE
