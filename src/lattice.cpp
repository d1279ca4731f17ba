#include "revsph/lattice.hpp"
#include "revsph/math.hpp"

#include <algorithm>
#include <sstream>

namespace revsph {

std::string decimal(int128 value) {
  const bool negative = value < 0;
  std::string digits;
  do {
    const int digit = static_cast<int>(value % 10);
    digits.insert(digits.begin(), static_cast<char>('0' + (digit < 0 ? -digit : digit)));
    value /= 10;
  } while (value != 0);
  return negative ? "-" + digits : digits;
}

int width_bits(Width width) {
  switch (width) {
  case Width::int32: return 32;
  case Width::int64: return 64;
  case Width::int128: return 128;
  case Width::checked128: return 128;
  case Width::float64: return 53; // mantissa bits
  case Width::double_double: return 106;
  }
  return 0;
}

namespace {
// Bits for integers of magnitude up to value, sign included.
int signed_bits(double magnitude_in_quanta) {
  return 1 + std::max(1, math::ceil_log2(std::max(magnitude_in_quanta, 2.0)));
}
} // namespace

LatticeChoice choose_lattice(const LatticeRequest& request, double extent, double min_mass,
                             double max_mass) {
  LatticeChoice choice;
  choice.quanta.position_exponent = math::floor_log2(request.position_resolution);
  // dp resolves velocity_resolution for the lightest particle.
  choice.quanta.momentum_exponent = math::floor_log2(min_mass * request.velocity_resolution);
  // Twice the extent: a periodic image of a coordinate lies up to one extent
  // beyond the box.
  choice.bits_extent = signed_bits(2.0 * extent / choice.quanta.position());
  choice.bits_momentum = signed_bits(max_mass * request.max_speed / choice.quanta.momentum());
  choice.bits_needed = std::max(choice.bits_extent, choice.bits_momentum) + request.headroom_bits;
  choice.bits_headroom = request.headroom_bits;
  choice.extent = extent;
  choice.momentum = max_mass * request.max_speed;

  std::ostringstream why;
  why << "extent " << extent << " m at dq = 2^" << choice.quanta.position_exponent << " m needs "
      << choice.bits_extent << " bits; momentum " << max_mass * request.max_speed
      << " kg m/s at dp = 2^" << choice.quanta.momentum_exponent << " needs " << choice.bits_momentum
      << " bits; with " << request.headroom_bits << " bits headroom: " << choice.bits_needed << " bits";

  if (request.width_automatic) {
    if (choice.bits_needed <= 32) {
      choice.width = Width::int32;
    } else if (choice.bits_needed <= 64) {
      choice.width = Width::int64;
    } else if (choice.bits_needed <= 128) {
      choice.width = Width::int128;
    } else {
      throw std::invalid_argument(why.str() + ", more than 128 bits: coarsen position_resolution or velocity_resolution");
    }
    why << " -> " << width_name(choice.width) << " (narrowest that fits)";
  } else {
    choice.width = request.width;
    if (!is_floating(choice.width) && choice.bits_needed > width_bits(choice.width)) {
      throw std::invalid_argument(why.str() + ", more than " + width_name(choice.width) + " holds (" +
                                  std::to_string(width_bits(choice.width)) + " bits)");
    }
    why << " -> " << width_name(choice.width) << " (set by the scene)";
  }
  choice.bits_available = width_bits(choice.width);
  choice.reason = why.str();
  return choice;
}

} // namespace revsph
