// Reversible damping: an integer information buffer that keeps the bits a
// damping step p <- p n / d destroys, so that the step is a bijection on
// the pair (p, B). Header-only; see docs/reversible-damping.md.
//
// Forward step (squeeze), all divisions floor divisions with a remainder in
// [0, divisor):
//     p1 = p n + (B mod n);  B = B div n;      pull a base-n digit out of B
//     B  = B d + (p1 mod d); p = p1 div d;     push a base-d digit into B
// Inverse step (unsqueeze): the same two lines with n and d exchanged.
// The new p is floor((p n + s) / d) with 0 <= s < n, so that
//     p n - d < p' d < p n + n,  that is  |p' - p n / d| < 1 lattice unit.
//
// Invariants:
// - the buffer is a non-negative integer of unbounded size; it is held in
//   one inline unsigned 128-bit word while it is below 2^128 and in a
//   boost::multiprecision::cpp_int above; the representation is canonical
//   (the overflow storage is in use exactly when the value is >= 2^128), so
//   equality, serialisation and hashing depend on the value only;
// - no operation wraps: intermediate products that do not fit 128 bits are
//   redone in cpp_int, and a result that does not fit the lattice Number is
//   reported (the function returns false and leaves p and B unchanged).
#pragma once

#include "revsph/lattice.hpp"
#include "revsph/state_hash.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace revsph {

using uint128 = unsigned __int128;
using big_integer = boost::multiprecision::cpp_int;

// ---------------------------------------------------------------------------
// Floor division. C++ `/` and `%` truncate towards zero; these round the
// quotient towards minus infinity so that the remainder is always in
// [0, divisor), which is what makes the squeeze invertible for negative p.
// ---------------------------------------------------------------------------

struct FloorDivision128 {
  int128 quotient = 0;
  std::uint64_t remainder = 0; // 0 <= remainder < divisor
};

namespace information_buffer_detail {
[[noreturn]] inline void throw_zero_divisor() {
  throw std::invalid_argument("information buffer: division by zero");
}
} // namespace information_buffer_detail

// numerator = quotient * divisor + remainder, 0 <= remainder < divisor.
// divisor must be positive (std::invalid_argument otherwise). Never
// overflows: |quotient| <= |numerator|.
[[gnu::always_inline]] inline FloorDivision128 floor_divmod(int128 numerator, std::uint64_t divisor) {
  if (divisor == 0) [[unlikely]] information_buffer_detail::throw_zero_divisor();
  FloorDivision128 out;
  if ((divisor & (divisor - 1)) == 0) {
    // A power of two: the arithmetic shift is the floor quotient (C++20
    // defines >> of a negative value as arithmetic), the mask the remainder.
    const int shift = __builtin_ctzll(divisor);
    out.quotient = numerator >> shift;
    out.remainder = static_cast<std::uint64_t>(numerator) & (divisor - 1);
    return out;
  }
  int128 quotient = 0, remainder = 0;
  if (numerator >= INT64_MIN && numerator <= INT64_MAX && divisor <= static_cast<std::uint64_t>(INT64_MAX)) {
    const auto narrow = static_cast<std::int64_t>(numerator);
    const auto narrow_divisor = static_cast<std::int64_t>(divisor);
    quotient = narrow / narrow_divisor;
    remainder = narrow - static_cast<std::int64_t>(quotient) * narrow_divisor;
  } else {
    const auto wide_divisor = static_cast<int128>(divisor);
    quotient = numerator / wide_divisor;
    remainder = numerator - quotient * wide_divisor;
  }
  if (remainder < 0) {
    remainder += static_cast<int128>(divisor);
    quotient -= 1;
  }
  out.quotient = quotient;
  out.remainder = static_cast<std::uint64_t>(remainder);
  return out;
}

struct FloorDivisionBig {
  big_integer quotient;
  std::uint64_t remainder = 0; // 0 <= remainder < divisor
};

// The same rule for an integer of any size.
inline FloorDivisionBig floor_divmod(const big_integer& numerator, std::uint64_t divisor) {
  if (divisor == 0) information_buffer_detail::throw_zero_divisor();
  FloorDivisionBig out;
  big_integer remainder;
  boost::multiprecision::divide_qr(numerator, big_integer(divisor), out.quotient, remainder);
  if (remainder < 0) { // cpp_int truncates like the built-in types
    remainder += divisor;
    out.quotient -= 1;
  }
  out.remainder = remainder.convert_to<std::uint64_t>();
  return out;
}

namespace information_buffer_detail {

inline big_integer to_big(uint128 value) {
  big_integer out = static_cast<std::uint64_t>(value >> 64);
  out <<= 64;
  out |= static_cast<std::uint64_t>(value);
  return out;
}

inline big_integer to_big(int128 value) {
  // Magnitude through unsigned arithmetic: defined for -2^127 as well.
  const uint128 magnitude = value < 0 ? uint128(0) - static_cast<uint128>(value) : static_cast<uint128>(value);
  big_integer out = to_big(magnitude);
  if (value < 0) out = -out;
  return out;
}

// Exact conversion of a big integer in [-2^127, 2^127) to int128; false outside.
inline bool to_int128(const big_integer& value, int128& out) {
  static const big_integer upper = (big_integer(1) << 127) - 1;
  static const big_integer lower = -(big_integer(1) << 127);
  if (value > upper || value < lower) return false;
  const big_integer magnitude = boost::multiprecision::abs(value);
  const auto low = static_cast<std::uint64_t>(magnitude & big_integer(~std::uint64_t(0)));
  const auto high = static_cast<std::uint64_t>(magnitude >> 64);
  const uint128 bits = static_cast<uint128>(high) << 64 | low;
  out = static_cast<int128>(value < 0 ? uint128(0) - bits : bits); // modular conversion, defined in C++20
  return true;
}

// A lattice Number to int128, exactly; false only for a checked_int128 that
// lies outside the two's-complement range the lattice keeps to.
template <class Number>
[[gnu::always_inline]] inline bool widen(const Number& value, int128& out) {
  if constexpr (std::is_same_v<Number, checked_int128>) {
    if (!NumberTraits<checked_int128>::fits(value)) return false;
    if (value >= INT64_MIN && value <= INT64_MAX) {
      out = static_cast<std::int64_t>(value);
      return true;
    }
    const checked_int128 magnitude = value < 0 ? checked_int128(-value) : value;
    const auto low = static_cast<std::uint64_t>(magnitude & checked_int128(~std::uint64_t(0)));
    const auto high = static_cast<std::uint64_t>(magnitude >> 64);
    const uint128 bits = static_cast<uint128>(high) << 64 | low;
    out = static_cast<int128>(value < 0 ? uint128(0) - bits : bits);
    return true;
  } else {
    static_assert(std::is_same_v<Number, std::int32_t> || std::is_same_v<Number, std::int64_t> ||
                      std::is_same_v<Number, int128>,
                  "information buffer: Number must be a lattice integer type");
    out = static_cast<int128>(value);
    return true;
  }
}

// int128 to a lattice Number, exactly; false if it does not fit.
template <class Number>
[[gnu::always_inline]] inline bool narrow(int128 value, Number& out) {
  if constexpr (std::is_same_v<Number, checked_int128>) {
    if (value >= INT64_MIN && value <= INT64_MAX) {
      out = checked_int128(static_cast<std::int64_t>(value));
      return true;
    }
    const uint128 magnitude = value < 0 ? uint128(0) - static_cast<uint128>(value) : static_cast<uint128>(value);
    checked_int128 result = checked_int128(static_cast<std::uint64_t>(magnitude >> 64));
    result <<= 64;
    result |= checked_int128(static_cast<std::uint64_t>(magnitude));
    out = value < 0 ? checked_int128(-result) : result;
    return true;
  } else if constexpr (std::is_same_v<Number, int128>) {
    out = value;
    return true;
  } else {
    if (value < std::numeric_limits<Number>::min() || value > std::numeric_limits<Number>::max()) return false;
    out = static_cast<Number>(value);
    return true;
  }
}

// Unsigned 128-by-64 division with the remainder, one hardware division in
// the common case of a numerator below 2^64.
[[gnu::always_inline]] inline uint128 divide(uint128 numerator, std::uint64_t divisor, std::uint64_t& remainder) {
  if ((divisor & (divisor - 1)) == 0) {
    remainder = static_cast<std::uint64_t>(numerator) & (divisor - 1);
    return numerator >> __builtin_ctzll(divisor);
  }
  if ((numerator >> 64) == 0) {
    const auto narrow_numerator = static_cast<std::uint64_t>(numerator);
    const std::uint64_t quotient = narrow_numerator / divisor;
    remainder = narrow_numerator - quotient * divisor;
    return quotient;
  }
  const uint128 quotient = numerator / divisor;
  remainder = static_cast<std::uint64_t>(numerator - quotient * divisor);
  return quotient;
}

// result = floor((value * multiplier + digit) / divisor) and
// remainder = (value * multiplier + digit) mod divisor, for
// 0 <= digit < multiplier. Writing value = q divisor + r (floor) gives
// value * multiplier + digit = q multiplier divisor + u with
// u = r multiplier + digit < multiplier divisor <= (2^64 - 1)^2 < 2^128, so
// result = q multiplier + u div divisor and remainder = u mod divisor.
// Returns false, with the outputs unspecified, when q multiplier or the sum
// does not fit int128; the caller then redoes the step in big integers.
[[gnu::always_inline]] inline bool affine_floor_step(int128 value, std::uint64_t multiplier, std::uint64_t digit,
                                                     std::uint64_t divisor, int128& result,
                                                     std::uint64_t& remainder) {
  const FloorDivision128 split = floor_divmod(value, divisor);
  const uint128 u = static_cast<uint128>(split.remainder) * multiplier + digit;
  const uint128 low_part = divide(u, divisor, remainder); // < multiplier < 2^64
  int128 high_part = 0;
  if (__builtin_mul_overflow(split.quotient, static_cast<int128>(multiplier), &high_part)) return false;
  return !__builtin_add_overflow(high_part, static_cast<int128>(low_part), &result);
}

// The same step in big integers: never overflows.
inline void affine_floor_step(const big_integer& value, std::uint64_t multiplier, std::uint64_t digit,
                              std::uint64_t divisor, big_integer& result, std::uint64_t& remainder) {
  const FloorDivisionBig split = floor_divmod(value, divisor);
  const uint128 u = static_cast<uint128>(split.remainder) * multiplier + digit;
  const uint128 low_part = divide(u, divisor, remainder);
  result = split.quotient * multiplier + to_big(low_part);
}

} // namespace information_buffer_detail

// ---------------------------------------------------------------------------
// The buffer: a non-negative integer of unbounded size.
// ---------------------------------------------------------------------------

class InformationBuffer {
public:
  InformationBuffer() = default;
  explicit InformationBuffer(uint128 value) : inline_value_(value) {}
  InformationBuffer(const InformationBuffer& other)
      : inline_value_(other.inline_value_),
        overflow_value_(other.overflow_value_ ? std::make_unique<big_integer>(*other.overflow_value_) : nullptr) {}
  InformationBuffer(InformationBuffer&&) noexcept = default;
  InformationBuffer& operator=(const InformationBuffer& other) {
    if (this != &other) {
      inline_value_ = other.inline_value_;
      overflow_value_ = other.overflow_value_ ? std::make_unique<big_integer>(*other.overflow_value_) : nullptr;
    }
    return *this;
  }
  InformationBuffer& operator=(InformationBuffer&&) noexcept = default;

  // Any non-negative big integer; throws std::invalid_argument if negative.
  static InformationBuffer from_big_integer(const big_integer& value) {
    if (value < 0) throw std::invalid_argument("information buffer: a buffer is never negative");
    InformationBuffer out;
    out.overflow_value_ = std::make_unique<big_integer>(value);
    out.normalise();
    return out;
  }

  big_integer to_big_integer() const {
    return overflow_value_ ? *overflow_value_ : information_buffer_detail::to_big(inline_value_);
  }

  bool is_zero() const { return !overflow_value_ && inline_value_ == 0; }
  // True while the value is below 2^128 and held in the inline word.
  bool is_inline() const { return !overflow_value_; }

  // Number of significant bits: 0 for zero, floor(log2 B) + 1 otherwise;
  // the size to report as buffer bits (total, largest particle).
  std::uint64_t bit_length() const {
    if (overflow_value_) return boost::multiprecision::msb(*overflow_value_) + 1;
    const auto high = static_cast<std::uint64_t>(inline_value_ >> 64);
    const auto low = static_cast<std::uint64_t>(inline_value_);
    if (high != 0) return 128 - __builtin_clzll(high);
    if (low != 0) return 64 - __builtin_clzll(low);
    return 0;
  }

  // B <- B div divisor, returns B mod divisor (floor and truncation agree
  // for a non-negative B). divisor must be positive (std::invalid_argument
  // otherwise).
  [[gnu::always_inline]] std::uint64_t divide_in_place(std::uint64_t divisor) {
    if (divisor == 0) [[unlikely]] information_buffer_detail::throw_zero_divisor();
    std::uint64_t remainder = 0;
    if (!overflow_value_) {
      inline_value_ = information_buffer_detail::divide(inline_value_, divisor, remainder);
      return remainder;
    }
    return divide_overflow(divisor);
  }

  // B <- B * multiplier + addend. Moves to the overflow storage instead of
  // wrapping when the result reaches 2^128.
  [[gnu::always_inline]] void multiply_add(std::uint64_t multiplier, std::uint64_t addend) {
    if (multiply_add_inline(multiplier, addend)) return;
    if (!overflow_value_) {
      // Built aside and committed only when complete: an allocation failure
      // leaves the buffer as it was.
      auto promoted = std::make_unique<big_integer>(information_buffer_detail::to_big(inline_value_));
      multiply_add_limbs(*promoted, multiplier, addend);
      overflow_value_ = std::move(promoted); // >= 2^128: canonical
      inline_value_ = 0;
      return;
    }
    multiply_add_limbs(*overflow_value_, multiplier, addend);
    normalise(); // only a zero multiplier can bring the value back below 2^128
  }

  // The same when the value is inline and the result stays below 2^128;
  // otherwise returns false and changes nothing. Never allocates.
  [[gnu::always_inline]] bool multiply_add_inline(std::uint64_t multiplier, std::uint64_t addend) noexcept {
    uint128 product = 0, sum = 0;
    if (overflow_value_ || __builtin_mul_overflow(inline_value_, static_cast<uint128>(multiplier), &product) ||
        __builtin_add_overflow(product, static_cast<uint128>(addend), &sum))
      return false;
    inline_value_ = sum;
    return true;
  }

  // Little-endian bytes of the value, shortest form (no bytes for zero).
  std::vector<std::uint8_t> to_bytes() const {
    std::vector<std::uint8_t> bytes;
    if (overflow_value_) {
      boost::multiprecision::export_bits(*overflow_value_, std::back_inserter(bytes), 8, false);
    } else {
      for (uint128 rest = inline_value_; rest != 0; rest >>= 8) bytes.push_back(static_cast<std::uint8_t>(rest));
    }
    while (!bytes.empty() && bytes.back() == 0) bytes.pop_back();
    return bytes;
  }

  // The inverse of to_bytes; trailing zero bytes (high zeros) are allowed.
  static InformationBuffer from_bytes(std::span<const std::uint8_t> bytes) {
    std::size_t length = bytes.size();
    while (length > 0 && bytes[length - 1] == 0) --length;
    InformationBuffer out;
    if (length <= 16) {
      for (std::size_t i = length; i-- > 0;) out.inline_value_ = out.inline_value_ << 8 | bytes[i];
      return out;
    }
    big_integer value;
    boost::multiprecision::import_bits(value, bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length), 8,
                                       false);
    out.overflow_value_ = std::make_unique<big_integer>(std::move(value));
    return out;
  }

  // Lowercase hexadecimal without prefix or leading zeros; "0" for zero.
  std::string to_hex() const {
    static constexpr char digits[] = "0123456789abcdef";
    const std::vector<std::uint8_t> bytes = to_bytes();
    if (bytes.empty()) return "0";
    std::string text;
    text.reserve(2 * bytes.size());
    for (std::size_t i = bytes.size(); i-- > 0;) {
      text.push_back(digits[bytes[i] >> 4]);
      text.push_back(digits[bytes[i] & 15]);
    }
    if (text[0] == '0') text.erase(0, 1);
    return text;
  }

  // The inverse of to_hex; accepts upper or lower case and leading zeros.
  // Throws std::invalid_argument on an empty string or a non-hex character.
  static InformationBuffer from_hex(std::string_view text) {
    if (text.empty()) throw std::invalid_argument("information buffer: empty hexadecimal text");
    std::vector<std::uint8_t> bytes((text.size() + 1) / 2, 0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[text.size() - 1 - i];
      int nibble = 0;
      if (c >= '0' && c <= '9') nibble = c - '0';
      else if (c >= 'a' && c <= 'f') nibble = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') nibble = c - 'A' + 10;
      else throw std::invalid_argument("information buffer: not a hexadecimal digit in '" + std::string(text) + "'");
      bytes[i / 2] |= static_cast<std::uint8_t>(nibble << (4 * (i % 2)));
    }
    return from_bytes(bytes);
  }

  // Mixes the value into the state hash, independently of its storage and
  // of the platform's byte order: first the number of 128-bit words, then
  // each word, least significant first, as the 128-bit two's-complement
  // image StateHash takes. A zero buffer mixes the single word count 0.
  void mix_into(StateHash& hash) const {
    if (!overflow_value_) {
      hash.mix(static_cast<int128>(inline_value_ == 0 ? 0 : 1));
      if (inline_value_ != 0) hash.mix(static_cast<int128>(inline_value_));
      return;
    }
    const std::vector<std::uint8_t> bytes = to_bytes();
    const std::size_t words = (bytes.size() + 15) / 16;
    hash.mix(static_cast<int128>(words));
    for (std::size_t word = 0; word < words; ++word) {
      uint128 value = 0;
      for (std::size_t i = 16; i-- > 0;) {
        const std::size_t index = 16 * word + i;
        value = value << 8 | (index < bytes.size() ? bytes[index] : 0);
      }
      hash.mix(static_cast<int128>(value));
    }
  }

  friend bool operator==(const InformationBuffer& a, const InformationBuffer& b) {
    if (a.overflow_value_ && b.overflow_value_) return *a.overflow_value_ == *b.overflow_value_;
    return !a.overflow_value_ && !b.overflow_value_ && a.inline_value_ == b.inline_value_; // canonical form
  }

private:
  // The overflow storage is operated on in place, limb by limb (64-bit
  // limbs, least significant first), so that a step allocates nothing
  // unless the value needs one more limb.
  using Limb = std::remove_pointer_t<decltype(std::declval<big_integer&>().backend().limbs())>;
  static_assert(sizeof(Limb) == sizeof(std::uint64_t), "information buffer: cpp_int limbs must be 64-bit");

  std::uint64_t divide_overflow(std::uint64_t divisor) {
    auto& backend = overflow_value_->backend();
    Limb* limbs = backend.limbs();
    const unsigned size = backend.size();
    std::uint64_t remainder = 0;
    if ((divisor & (divisor - 1)) == 0) {
      const int shift = __builtin_ctzll(divisor);
      if (shift == 0) return 0; // divisor 1
      remainder = limbs[0] & (divisor - 1);
      for (unsigned i = 0; i < size; ++i)
        limbs[i] = limbs[i] >> shift | (i + 1 < size ? limbs[i + 1] << (64 - shift) : 0);
    } else {
      for (unsigned i = size; i-- > 0;) {
        const uint128 current = static_cast<uint128>(remainder) << 64 | limbs[i]; // < divisor 2^64
        const auto quotient = static_cast<std::uint64_t>(current / divisor);
        remainder = static_cast<std::uint64_t>(current - static_cast<uint128>(quotient) * divisor);
        limbs[i] = quotient;
      }
    }
    backend.normalize();
    normalise();
    return remainder;
  }

  // value <- value * multiplier + addend. The one limb the result may add
  // is reserved before any limb changes, so an allocation failure leaves
  // the value as it was.
  static void multiply_add_limbs(big_integer& value, std::uint64_t multiplier, std::uint64_t addend) {
    auto& backend = value.backend();
    const unsigned size = backend.size();
    backend.resize(size + 1, size + 1); // keeps the low limbs; allocates only beyond the capacity
    Limb* limbs = backend.limbs();
    uint128 carry = addend;
    for (unsigned i = 0; i < size; ++i) {
      const uint128 term = static_cast<uint128>(limbs[i]) * multiplier + carry; // <= 2^128 - 2^64
      limbs[i] = static_cast<std::uint64_t>(term);
      carry = term >> 64;
    }
    limbs[size] = static_cast<std::uint64_t>(carry);
    backend.normalize(); // drops a zero top limb
  }

  // Canonical form: a value below 2^128 (at most two limbs) goes back to
  // the inline word.
  void normalise() {
    if (!overflow_value_) return;
    const auto& backend = overflow_value_->backend();
    if (backend.size() > 2) return;
    const Limb* limbs = backend.limbs();
    inline_value_ = backend.size() == 2 ? static_cast<uint128>(limbs[1]) << 64 | limbs[0] : limbs[0];
    overflow_value_.reset();
  }

  uint128 inline_value_ = 0;                    // the value while it is below 2^128
  std::unique_ptr<big_integer> overflow_value_; // the value once it is >= 2^128, else null
};

struct FloorDivisionBuffer {
  InformationBuffer quotient;
  std::uint64_t remainder = 0; // 0 <= remainder < divisor
};

// The floor division of a buffer, leaving the buffer itself unchanged.
inline FloorDivisionBuffer floor_divmod(const InformationBuffer& numerator, std::uint64_t divisor) {
  FloorDivisionBuffer out{numerator, 0};
  out.remainder = out.quotient.divide_in_place(divisor);
  return out;
}

// ---------------------------------------------------------------------------
// The squeeze and its inverse.
// ---------------------------------------------------------------------------

namespace information_buffer_detail {

inline void check_factor(std::uint64_t numerator, std::uint64_t denominator) {
  if (numerator == 0 || numerator > denominator)
    throw std::invalid_argument("information buffer: the keep factor n/d needs 0 < n <= d");
}

// B <- B push + remainder beyond the inline word; if that throws, undoes the
// division that produced digit (B <- B pull + digit) and rethrows.
[[gnu::noinline]] inline void push_or_restore(InformationBuffer& buffer, std::uint64_t push, std::uint64_t remainder,
                                              std::uint64_t pull, std::uint64_t digit) {
  try {
    buffer.multiply_add(push, remainder);
  } catch (...) {
    buffer.multiply_add(pull, digit);
    throw;
  }
}

// Pushes the new digit and then sets p; on an exception (allocation
// failure in the overflow storage) restores B and passes the exception on,
// p untouched.
template <class Number>
[[gnu::always_inline]] inline void commit(Number& momentum, const Number& out, InformationBuffer& buffer,
                                          std::uint64_t push, std::uint64_t remainder, std::uint64_t pull,
                                          std::uint64_t digit) {
  if (!buffer.multiply_add_inline(push, remainder)) push_or_restore(buffer, push, remainder, pull, digit);
  momentum = out;
}

// One exchange: digit s = B mod pull; B <- B div pull;
// x = (p - r) pull + s; B <- B push + (x mod push); p <- r + x div push.
// Forward (squeeze) is pull = n, push = d; the inverse is pull = d, push = n.
// On a result that does not fit Number, restores B and returns false.
template <class Number>
[[gnu::always_inline]] inline bool exchange(Number& momentum, int128 reference, InformationBuffer& buffer,
                                            std::uint64_t pull, std::uint64_t push) {
  int128 value = 0;
  if (!widen(momentum, value)) return false;
  const std::uint64_t digit = buffer.divide_in_place(pull); // allocates nothing
  int128 deviation = 0, stepped = 0, result = 0;
  std::uint64_t remainder = 0;
  Number out{};
  if (!__builtin_sub_overflow(value, reference, &deviation) &&
      affine_floor_step(deviation, pull, digit, push, stepped, remainder) &&
      !__builtin_add_overflow(stepped, reference, &result)) {
    if (narrow(result, out)) {
      commit(momentum, out, buffer, push, remainder, pull, digit);
      return true;
    }
    buffer.multiply_add(pull, digit); // exact undo of divide_in_place
    return false;
  }
  // An intermediate beyond int128 (only for 128-bit lattices): redo exactly.
  big_integer wide_result;
  try {
    affine_floor_step(to_big(value) - to_big(reference), pull, digit, push, wide_result, remainder);
    wide_result += to_big(reference);
  } catch (...) {
    buffer.multiply_add(pull, digit);
    throw;
  }
  if (to_int128(wide_result, result) && narrow(result, out)) {
    commit(momentum, out, buffer, push, remainder, pull, digit);
    return true;
  }
  buffer.multiply_add(pull, digit);
  return false;
}

} // namespace information_buffer_detail

// Damping p <- p n / d, reversibly: p becomes floor((p n + s) / d) with the
// digit 0 <= s < n taken from the buffer, and the remainder goes into the
// buffer. Requires 0 < n <= d (std::invalid_argument otherwise); n == d is
// the identity and leaves the buffer alone. Number is int32_t, int64_t,
// int128 or checked_int128. Always returns true for a p inside the
// lattice's range (the result lies between p and 0, or is -1), false only
// for a checked_int128 outside the two's-complement range.
template <class Number>
[[nodiscard, gnu::always_inline]] inline bool squeeze(Number& momentum, InformationBuffer& buffer,
                                                      std::uint64_t numerator, std::uint64_t denominator) {
  information_buffer_detail::check_factor(numerator, denominator);
  if (numerator == denominator) return true;
  return information_buffer_detail::exchange(momentum, 0, buffer, numerator, denominator);
}

// The exact inverse of squeeze with the same n and d. The restored p is
// about p d / n and may not fit Number: then returns false and leaves p and
// the buffer unchanged. Applied to a state that squeeze produced it always
// succeeds.
template <class Number>
[[nodiscard, gnu::always_inline]] inline bool unsqueeze(Number& momentum, InformationBuffer& buffer,
                                                        std::uint64_t numerator, std::uint64_t denominator) {
  information_buffer_detail::check_factor(numerator, denominator);
  if (numerator == denominator) return true;
  return information_buffer_detail::exchange(momentum, 0, buffer, denominator, numerator);
}

// Damping of the deviation from a reference r (for relaxation towards a
// reference flow, r = m U_ref in momentum quanta):
//     p - r <- floor(((p - r) n + s) / d),
// exact because adding and subtracting the integer r is exact. The
// deviation is formed in int128, or in big integers if it does not fit.
// The result lies between p and r (or is r - 1), so the forward step always
// fits Number; the same return rules as squeeze.
template <class Number>
[[nodiscard, gnu::always_inline]] inline bool squeeze_deviation(Number& momentum, const Number& reference,
                                                                InformationBuffer& buffer, std::uint64_t numerator,
                                                                std::uint64_t denominator) {
  information_buffer_detail::check_factor(numerator, denominator);
  if (numerator == denominator) return true;
  int128 wide_reference = 0;
  if (!information_buffer_detail::widen(reference, wide_reference)) return false;
  return information_buffer_detail::exchange(momentum, wide_reference, buffer, numerator, denominator);
}

// The exact inverse of squeeze_deviation; the same return rules as unsqueeze.
template <class Number>
[[nodiscard, gnu::always_inline]] inline bool unsqueeze_deviation(Number& momentum, const Number& reference,
                                                                  InformationBuffer& buffer, std::uint64_t numerator,
                                                                  std::uint64_t denominator) {
  information_buffer_detail::check_factor(numerator, denominator);
  if (numerator == denominator) return true;
  int128 wide_reference = 0;
  if (!information_buffer_detail::widen(reference, wide_reference)) return false;
  return information_buffer_detail::exchange(momentum, wide_reference, buffer, denominator, numerator);
}

// ---------------------------------------------------------------------------
// Keep-factor tables.
// ---------------------------------------------------------------------------

// The denominator d of every tabulated keep factor n / d.
inline constexpr std::uint64_t keep_factor_denominator = std::uint64_t(1) << 32;

// Squeezes (or unsqueezes) p - reference by n / 2^32, for a damping that
// follows the step forward and precedes it, inverted, when the run is
// reversed. `flipped`: the stored momentum is -p (a reversed run), so it is
// negated before and after; the reference is p's. False, with the momentum
// and the buffer unchanged, when a value does not fit Number.
template <class Number>
inline bool exchange_deviation(Number& momentum, const Number& reference, InformationBuffer& buffer,
                                             std::uint64_t n, bool flipped, bool unsqueezing) {
  using Traits = NumberTraits<Number>;
  Number p = momentum;
  if (flipped && !Traits::negate(momentum, p)) return false;
  const bool fits = unsqueezing ? unsqueeze_deviation(p, reference, buffer, n, keep_factor_denominator)
                                : squeeze_deviation(p, reference, buffer, n, keep_factor_denominator);
  if (!fits) return false;
  Number result = p;
  if (flipped && !Traits::negate(p, result)) {
    // Undo the exchange: the buffer goes back with the momentum untouched.
    const bool restored = unsqueezing ? squeeze_deviation(p, reference, buffer, n, keep_factor_denominator)
                                      : unsqueeze_deviation(p, reference, buffer, n, keep_factor_denominator);
    (void)restored;
    return false;
  }
  momentum = result;
  return true;
}

// n for d = 2^32 such that n / d is the keep factor 1 - rate dt rounded to
// the nearest multiple of 2^-32 (|n / d - (1 - rate dt)| <= 2^-33):
// n = 2^32 - round(rate dt 2^32), with halves rounded away from zero (more
// damping). The scaling by 2^32 is exact, so n depends only on the double
// rate dt and not on the floating-point environment. n == d means no
// damping: skip the squeeze. Throws std::invalid_argument for a negative or
// non-finite rate dt, or one so close to 1 that n would be 0.
inline std::uint64_t keep_factor_numerator(double rate_times_time_step) {
  if (!std::isfinite(rate_times_time_step) || rate_times_time_step < 0.0)
    throw std::invalid_argument("information buffer: rate * dt must be finite and non-negative");
  const double removed = std::round(std::ldexp(rate_times_time_step, 32));
  if (!(removed < std::ldexp(1.0, 32)))
    throw std::invalid_argument("information buffer: rate * dt = " + std::to_string(rate_times_time_step) +
                                " leaves no momentum (keep factor rounds to 0)");
  return keep_factor_denominator - static_cast<std::uint64_t>(removed);
}

// Bits one squeeze adds to a large buffer: log2(d / n) (each squeeze pulls
// a base-n digit and pushes a base-d digit). For n / d = 1 - eps this is
// -log2(1 - eps), about 1.44 eps.
inline double bits_per_squeeze(std::uint64_t numerator, std::uint64_t denominator) {
  return std::log2(static_cast<double>(denominator)) - std::log2(static_cast<double>(numerator));
}

} // namespace revsph
