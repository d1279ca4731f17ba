// The order-independent sum of doubles (exact_sum.hpp): the same bits for
// any order and any split into partial sums, within a rounding of the
// exact total, and NaN for a non-finite term.
#include "revsph/exact_sum.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace revsph;

namespace {

// Terms of both signs over 30 decades, as an energy sum's are not.
std::vector<double> mixed_terms(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> terms;
  for (std::size_t i = 0; i < count; ++i) terms.push_back(unit(random) * std::ldexp(1.0, static_cast<int>(random() % 100) - 50));
  return terms;
}

double exact_sum_of(const std::vector<double>& terms) {
  ExactSum sum;
  for (double x : terms) sum.add(x);
  return sum.value();
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

} // namespace

TEST_CASE("exact sum: the same bits in any order and for any split into partial sums") {
  std::vector<double> terms = mixed_terms(20000, 7);
  const double forward = exact_sum_of(terms);
  std::mt19937_64 random(3);
  for (int shuffle = 0; shuffle < 5; ++shuffle) {
    std::shuffle(terms.begin(), terms.end(), random);
    CHECK(bits(exact_sum_of(terms)) == bits(forward));
    // Split into 1 to 7 parts, as ranks would, and combined in integers.
    for (int parts = 1; parts <= 7; ++parts) {
      std::vector<ExactSum> partial(static_cast<std::size_t>(parts));
      for (std::size_t i = 0; i < terms.size(); ++i) partial[i % static_cast<std::size_t>(parts)].add(terms[i]);
      for (int p = 1; p < parts; ++p) partial[0].add(partial[static_cast<std::size_t>(p)]);
      CHECK(bits(partial[0].value()) == bits(forward));
    }
  }
  // The control: plain double sums of the same terms in two orders differ,
  // so the equalities above say something.
  double plain_forward = 0, plain_shuffled = 0;
  for (double x : terms) plain_forward += x;
  std::shuffle(terms.begin(), terms.end(), random);
  for (double x : terms) plain_shuffled += x;
  CHECK(bits(plain_forward) != bits(plain_shuffled));
}

TEST_CASE("exact sum: within one part in 2^52 of the exact total") {
  // Pairs x, -x cancel exactly, leaving the known small terms.
  std::vector<double> terms = mixed_terms(5000, 11);
  std::vector<double> with_cancelling = terms;
  for (double x : terms) with_cancelling.push_back(-x);
  with_cancelling.push_back(0.375);
  with_cancelling.push_back(-1e-300);
  std::shuffle(with_cancelling.begin(), with_cancelling.end(), std::mt19937_64(5));
  CHECK(exact_sum_of(with_cancelling) == doctest::Approx(0.375 - 1e-300).epsilon(1e-16));
  CHECK(exact_sum_of({-3.5, 1.25}) == -2.25);
  CHECK(exact_sum_of({1e300, 1e300, -1e300}) == doctest::Approx(1e300).epsilon(1e-15));
  CHECK(exact_sum_of({5e-324, -5e-324, 5e-324}) == 5e-324); // subnormals, exactly
  CHECK(exact_sum_of({}) == 0.0);
  // A long sum of one value: exact up to the final rounding.
  ExactSum many;
  for (int i = 0; i < 3000000; ++i) many.add(0.1);
  CHECK(std::fabs(many.value() - 300000.0) <= 1e-9);
}

TEST_CASE("exact sum: a NaN or infinite term makes the total NaN") {
  CHECK(std::isnan(exact_sum_of({1.0, std::numeric_limits<double>::infinity()})));
  CHECK(std::isnan(exact_sum_of({std::numeric_limits<double>::quiet_NaN(), 2.0})));
  ExactSum left, right;
  left.add(1.0);
  right.add(-std::numeric_limits<double>::infinity());
  left.add(right);
  CHECK(std::isnan(left.value()));
}
