// Accuracy of revsph::portable (include/revsph/portable_math.hpp) against
// MPFR: each argument's exact value at 200 bits, the error in ulps of that
// exact value, |ours - exact| / ulp(exact), computed in MPFR. Prints one
// row per function and range: the count, the largest error and where, the
// share of results that are the correctly rounded double, and the share
// identical to glibc's function (for information). Exits 1 when any error
// exceeds max_allowed_ulps or a special value is wrong.
//
// Arguments are deterministic (splitmix64 with fixed seeds, drawn uniform in
// value or uniform in bit pattern, i.e. about log-uniform), plus edge points.
// The last line is a checksum of the bits of every result of ours: builds
// on other compilers, optimisation levels or machines must print the same.
//
// Usage: math_accuracy [scale]   (scale multiplies the random counts; 1 by default)
#include "revsph/portable_math.hpp"

#include <mpfr.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double max_allowed_ulps = 1.0;
constexpr mpfr_prec_t reference_precision = 200;

std::uint64_t bits_of(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

double from_bits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix(state_ += 0x9e3779b97f4a7c15ULL); }
  // Uniform in value on [low, high].
  double uniform(double low, double high) {
    const double unit = static_cast<double>(next() >> 11) * 0x1p-53;
    return low + (high - low) * unit;
  }
  // Uniform in bit pattern on [low, high], 0 < low < high: equally many
  // arguments in each binade, so about log-uniform.
  double log_uniform(double low, double high) {
    const std::uint64_t a = bits_of(low);
    const std::uint64_t b = bits_of(high);
    return from_bits(a + next() % (b - a + 1));
  }
  double signed_log_uniform(double low, double high) {
    const double x = log_uniform(low, high);
    return (next() & 1U) ? -x : x;
  }

 private:
  std::uint64_t state_;
};

struct Argument {
  double x;
  double y; // pow only
};

using Arguments = std::vector<Argument>;

// One row of the table.
struct Row {
  std::string function;
  std::string range;
  long count = 0;
  double max_ulps = 0.0;
  Argument worst{0.0, 0.0};
  long correctly_rounded = 0;
  long same_as_glibc = 0;
  double seconds = 0.0; // wall time of the row, MPFR included
};

std::uint64_t checksum = 0;

void add_to_checksum(double value) { checksum = mix(checksum ^ bits_of(value)); }

// The MPFR side: the exact value of a function and the error of a double.
class Reference {
 public:
  Reference() {
    mpfr_inits2(reference_precision, x_, y_, exact_, second_exact_, difference_, static_cast<mpfr_ptr>(nullptr));
  }
  ~Reference() { mpfr_clears(x_, y_, exact_, second_exact_, difference_, static_cast<mpfr_ptr>(nullptr)); }
  Reference(const Reference&) = delete;
  Reference& operator=(const Reference&) = delete;

  mpfr_ptr x() { return x_; }
  mpfr_ptr y() { return y_; }
  mpfr_ptr exact() { return exact_; }
  mpfr_ptr second_exact() { return second_exact_; }

  // |ours - exact| / ulp(exact), ulp(exact) = 2^(E - 53) for
  // exact = mantissa 2^E, mantissa in [1/2, 1).
  double ulp_error(double ours, mpfr_srcptr exact) {
    if (std::isnan(ours) || std::isinf(ours)) return HUGE_VAL;
    if (mpfr_zero_p(exact)) return ours == 0.0 ? 0.0 : HUGE_VAL;
    mpfr_set_d(difference_, ours, MPFR_RNDN);
    mpfr_sub(difference_, difference_, exact, MPFR_RNDN);
    mpfr_abs(difference_, difference_, MPFR_RNDN);
    mpfr_mul_2si(difference_, difference_, 53 - mpfr_get_exp(exact), MPFR_RNDN);
    return mpfr_get_d(difference_, MPFR_RNDN);
  }

 private:
  mpfr_t x_, y_, exact_, second_exact_, difference_;
};

void record(Row& row, Reference& reference, const Argument& argument, double ours, double glibc, mpfr_srcptr exact) {
  const double error = reference.ulp_error(ours, exact);
  const double rounded = mpfr_get_d(exact, MPFR_RNDN);
  ++row.count;
  if (bits_of(ours) == bits_of(rounded)) ++row.correctly_rounded;
  if (bits_of(ours) == bits_of(glibc)) ++row.same_as_glibc;
  if (error > row.max_ulps || (row.count == 1 && error == 0.0)) {
    if (error > row.max_ulps) row.max_ulps = error;
    row.worst = argument;
  }
  add_to_checksum(ours);
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

using MpfrUnary = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

Row measure_unary(const std::string& function, const std::string& range, const Arguments& arguments,
                  double (*ours)(double), double (*glibc)(double), MpfrUnary exact_function, Reference& reference) {
  const Clock::time_point start = Clock::now();
  Row row{function, range};
  for (const Argument& argument : arguments) {
    const double value = ours(argument.x);
    mpfr_set_d(reference.x(), argument.x, MPFR_RNDN);
    exact_function(reference.exact(), reference.x(), MPFR_RNDN);
    record(row, reference, argument, value, glibc(argument.x), reference.exact());
  }
  row.seconds = seconds_since(start);
  return row;
}

Row measure_pow(const std::string& range, const Arguments& arguments, Reference& reference) {
  const Clock::time_point start = Clock::now();
  Row row{"pow", range};
  for (const Argument& argument : arguments) {
    const double value = revsph::portable::pow(argument.x, argument.y);
    mpfr_set_d(reference.x(), argument.x, MPFR_RNDN);
    mpfr_set_d(reference.y(), argument.y, MPFR_RNDN);
    mpfr_pow(reference.exact(), reference.x(), reference.y(), MPFR_RNDN);
    record(row, reference, argument, value, std::pow(argument.x, argument.y), reference.exact());
  }
  row.seconds = seconds_since(start);
  return row;
}

// sin and cos share one MPFR evaluation per argument.
std::vector<Row> measure_sin_cos(const std::string& range, const Arguments& arguments, Reference& reference) {
  const Clock::time_point start = Clock::now();
  Row sin_row{"sin", range};
  Row cos_row{"cos", range};
  for (const Argument& argument : arguments) {
    const double sin_value = revsph::portable::sin(argument.x);
    const double cos_value = revsph::portable::cos(argument.x);
    mpfr_set_d(reference.x(), argument.x, MPFR_RNDN);
    mpfr_sin_cos(reference.exact(), reference.second_exact(), reference.x(), MPFR_RNDN);
    record(sin_row, reference, argument, sin_value, std::sin(argument.x), reference.exact());
    record(cos_row, reference, argument, cos_value, std::cos(argument.x), reference.second_exact());
  }
  sin_row.seconds = cos_row.seconds = 0.5 * seconds_since(start); // one MPFR call serves both
  return {sin_row, cos_row};
}

double our_exp(double x) { return revsph::portable::exp(x); }
double our_log(double x) { return revsph::portable::log(x); }
double our_cbrt(double x) { return revsph::portable::cbrt(x); }
double glibc_exp(double x) { return std::exp(x); }
double glibc_log(double x) { return std::log(x); }
double glibc_cbrt(double x) { return std::cbrt(x); }

Arguments draw(long count, std::uint64_t seed, const std::function<Argument(Random&)>& generator) {
  Random random(seed);
  Arguments arguments;
  arguments.reserve(static_cast<std::size_t>(count));
  for (long i = 0; i < count; ++i) arguments.push_back(generator(random));
  return arguments;
}

void append(Arguments& to, const Arguments& from) { to.insert(to.end(), from.begin(), from.end()); }

// The doubles nearest to k pi/2 and their two neighbours on each side.
Arguments near_multiples_of_half_pi(long first_k, long last_k, long stride) {
  Arguments arguments;
  mpfr_t half_pi, multiple;
  mpfr_inits2(reference_precision, half_pi, multiple, static_cast<mpfr_ptr>(nullptr));
  mpfr_const_pi(half_pi, MPFR_RNDN);
  mpfr_div_2ui(half_pi, half_pi, 1, MPFR_RNDN);
  for (long k = first_k; k <= last_k; k += stride) {
    mpfr_mul_si(multiple, half_pi, k, MPFR_RNDN);
    const double nearest = mpfr_get_d(multiple, MPFR_RNDN);
    double below = nearest;
    double above = nearest;
    arguments.push_back({nearest, 0.0});
    for (int step = 0; step < 2; ++step) {
      below = std::nextafter(below, -HUGE_VAL);
      above = std::nextafter(above, HUGE_VAL);
      arguments.push_back({below, 0.0});
      arguments.push_back({above, 0.0});
    }
  }
  mpfr_clears(half_pi, multiple, static_cast<mpfr_ptr>(nullptr));
  return arguments;
}

// Random counts are multiplied by scale (the command-line argument).
long scaled_count(double count, double scale) { return static_cast<long>(count * scale); }

// exp on [-50, 50]; the scenes use about [-5, 1].
void add_exp_rows(std::vector<Row>& rows, Reference& reference, double scale) {
  constexpr double ln2_over_64 = 0x1.62e42fefa39efp-7;
  const auto n = [scale](double count) { return scaled_count(count, scale); };
  Arguments edges;
  for (long m = -50 * 93; m <= 50 * 93; ++m) { // interval edges and midpoints of the reduction
    edges.push_back({static_cast<double>(m) * ln2_over_64, 0.0});
    edges.push_back({(static_cast<double>(m) + 0.5) * ln2_over_64, 0.0});
  }
  for (double x : {0.0, -0.0, 0x1p-1074, -0x1p-1074, 0x1p-60, -0x1p-60, 1e-300, 50.0, -50.0, 1.0, -1.0})
    edges.push_back({x, 0.0});
  rows.push_back(measure_unary("exp", "[-50, 50] uniform", draw(n(4e5), 11, [](Random& r) {
                                 return Argument{r.uniform(-50.0, 50.0), 0.0};
                               }),
                               our_exp, glibc_exp, mpfr_exp, reference));
  rows.push_back(measure_unary("exp", "[-5, 1] uniform", draw(n(4e5), 12, [](Random& r) {
                                 return Argument{r.uniform(-5.0, 1.0), 0.0};
                               }),
                               our_exp, glibc_exp, mpfr_exp, reference));
  rows.push_back(measure_unary("exp", "+-[2^-30, 50] log-uniform", draw(n(2e5), 13, [](Random& r) {
                                 return Argument{r.signed_log_uniform(0x1p-30, 50.0), 0.0};
                               }),
                               our_exp, glibc_exp, mpfr_exp, reference));
  rows.push_back(measure_unary("exp", "edges: k ln2/64, (k+1/2) ln2/64", edges, our_exp, glibc_exp, mpfr_exp, reference));
}

// log on [1e-4, 1e4].
void add_log_rows(std::vector<Row>& rows, Reference& reference, double scale) {
  const auto n = [scale](double count) { return scaled_count(count, scale); };
  Arguments edges;
  for (int k = 1; k <= 2000; ++k) {
    edges.push_back({1.0 + k * 0x1p-52, 0.0});
    edges.push_back({1.0 - k * 0x1p-53, 0.0});
  }
  for (int e = -13; e <= 13; ++e) { // around every interval edge of the table
    for (std::uint64_t i = 0; i < 128; ++i) {
      const std::uint64_t edge = revsph::portable::detail::log_offset + (i << 45) + (static_cast<std::uint64_t>(e + 1) << 52);
      for (int d = -2; d <= 2; ++d) edges.push_back({from_bits(edge + static_cast<std::uint64_t>(d)), 0.0});
    }
  }
  for (double x : {1e-4, 1e4, 0.5, 2.0, 0x1p-13, 0x1p13, 10.0, 0.1}) edges.push_back({x, 0.0});
  rows.push_back(measure_unary("log", "[1e-4, 1e4] log-uniform", draw(n(6e5), 21, [](Random& r) {
                                 return Argument{r.log_uniform(1e-4, 1e4), 0.0};
                               }),
                               our_log, glibc_log, mpfr_log, reference));
  rows.push_back(measure_unary("log", "[1e-4, 1e4] uniform", draw(n(2e5), 22, [](Random& r) {
                                 return Argument{r.uniform(1e-4, 1e4), 0.0};
                               }),
                               our_log, glibc_log, mpfr_log, reference));
  rows.push_back(measure_unary("log", "[0.9, 1.1] uniform", draw(n(2e5), 23, [](Random& r) {
                                 return Argument{r.uniform(0.9, 1.1), 0.0};
                               }),
                               our_log, glibc_log, mpfr_log, reference));
  rows.push_back(measure_unary("log", "edges: near 1, table intervals", edges, our_log, glibc_log, mpfr_log, reference));
}

// pow with x in [1e-3, 1e4] and the scenes' exponents, then random ones.
void add_pow_rows(std::vector<Row>& rows, Reference& reference, double scale) {
  const auto n = [scale](double count) { return scaled_count(count, scale); };
  const double exponents[] = {1.4, 0.4, 5.0 / 3.0, 2.0 / 3.0, 7.0, 6.0, 2.0 / 7.0, 1.0 / 1.4};
  const char* names[] = {"1.4", "0.4", "5/3", "2/3", "7", "6", "2/7", "1/1.4"};
  for (int i = 0; i < 8; ++i) {
    const double y = exponents[i];
    rows.push_back(measure_pow(std::string("x in [1e-3, 1e4] log-uniform, y = ") + names[i],
                               draw(n(1e5), 31 + static_cast<std::uint64_t>(i),
                                    [y](Random& r) { return Argument{r.log_uniform(1e-3, 1e4), y}; }),
                               reference));
  }
  rows.push_back(measure_pow("x in [1e-3, 1e4] log-uniform, y in [-4, 4]", draw(n(2e5), 41, [](Random& r) {
                               const double x = r.log_uniform(1e-3, 1e4);
                               return Argument{x, r.uniform(-4.0, 4.0)};
                             }),
                             reference));
  rows.push_back(measure_pow("x in [0.03, 1.5] uniform, y = 1.4 and 7", draw(n(2e5), 42, [](Random& r) {
                               const double x = r.uniform(0.03, 1.5);
                               return Argument{x, (r.next() & 1U) ? 1.4 : 7.0};
                             }),
                             reference));
  // Large |y| (log_double_double_precise), x near 1 so the result stays finite.
  rows.push_back(measure_pow("x in [0.999, 1.001], y in +-[2^10, 2^17]", draw(n(5e4), 43, [](Random& r) {
                               const double x = r.uniform(0.999, 1.001);
                               return Argument{x, r.signed_log_uniform(0x1p10, 0x1p17)};
                             }),
                             reference));
  Arguments edges;
  for (int k = -20; k <= 20; ++k) // exact powers: 2^(k y) and 10^y
    for (int y = -8; y <= 8; ++y) edges.push_back({std::ldexp(1.0, k), static_cast<double>(y)});
  for (int y = -8; y <= 8; ++y) {
    edges.push_back({10.0, static_cast<double>(y)});
    edges.push_back({3.0, static_cast<double>(y)});
  }
  for (double x : {1e-6, 1e6, 1e-3, 1e4, std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0)})
    for (double y : {-8.0, 8.0, 1.4, -4.0, 0.5})
      edges.push_back({x, y});
  rows.push_back(measure_pow("edges: exact powers, range ends", edges, reference));
}

// sin and cos on [-2 pi, 2 pi] and on [-1e4, 1e4], then the whole accepted range.
void add_sin_cos_rows(std::vector<Row>& rows, Reference& reference, double scale) {
  const auto n = [scale](double count) { return scaled_count(count, scale); };
  constexpr double two_pi = 0x1.921fb54442d18p+2;
  for (Row& row : measure_sin_cos("[-2pi, 2pi] uniform", draw(n(5e5), 51, [](Random& r) {
                                    return Argument{r.uniform(-two_pi, two_pi), 0.0};
                                  }),
                                  reference))
    rows.push_back(row);
  for (Row& row : measure_sin_cos("+-[2^-30, 2pi] log-uniform", draw(n(2e5), 52, [](Random& r) {
                                    return Argument{r.signed_log_uniform(0x1p-30, two_pi), 0.0};
                                  }),
                                  reference))
    rows.push_back(row);
  for (Row& row : measure_sin_cos("[-1e4, 1e4] uniform", draw(n(5e5), 53, [](Random& r) {
                                    return Argument{r.uniform(-1e4, 1e4), 0.0};
                                  }),
                                  reference))
    rows.push_back(row);
  for (Row& row : measure_sin_cos("+-[2^-30, 1e4] log-uniform", draw(n(2e5), 54, [](Random& r) {
                                    return Argument{r.signed_log_uniform(0x1p-30, 1e4), 0.0};
                                  }),
                                  reference))
    rows.push_back(row);
  Arguments near = near_multiples_of_half_pi(-6366, 6366, 1);
  append(near, near_multiples_of_half_pi(-667544, 667544, 97));
  for (Row& row : measure_sin_cos("edges: nearest k pi/2 +-2 ulps, |x| <= 2^20", near, reference)) rows.push_back(row);
  for (Row& row : measure_sin_cos("[-2^20, 2^20] uniform", draw(n(1e5), 55, [](Random& r) {
                                    return Argument{r.uniform(-0x1p20, 0x1p20), 0.0};
                                  }),
                                  reference))
    rows.push_back(row);
}

// cbrt: every finite double (uniform in bit pattern, both signs) and exact cubes.
void add_cbrt_rows(std::vector<Row>& rows, Reference& reference, double scale) {
  const auto n = [scale](double count) { return scaled_count(count, scale); };
  Arguments edges;
  for (int k = 1; k <= 2000; ++k) {
    const double cube = static_cast<double>(k) * k * k;
    edges.push_back({cube, 0.0});
    edges.push_back({-cube, 0.0});
    edges.push_back({1.0 / cube, 0.0});
  }
  rows.push_back(measure_unary("cbrt", "+-[2^-1074, 2^1024) log-uniform", draw(n(3e5), 61, [](Random& r) {
                                 return Argument{r.signed_log_uniform(0x1p-1074, 0x1.fffffffffffffp1023), 0.0};
                               }),
                               our_cbrt, glibc_cbrt, mpfr_cbrt, reference));
  rows.push_back(measure_unary("cbrt", "edges: k^3, -k^3, 1/k^3", edges, our_cbrt, glibc_cbrt, mpfr_cbrt, reference));
}

std::vector<Row> run_all(double scale) {
  Reference reference;
  std::vector<Row> rows;
  add_exp_rows(rows, reference, scale);
  add_log_rows(rows, reference, scale);
  add_pow_rows(rows, reference, scale);
  add_sin_cos_rows(rows, reference, scale);
  add_cbrt_rows(rows, reference, scale);
  return rows;
}

// Special values and the documented domain behaviour (expected values from
// MPFR, rounded to nearest).
int check_special_values() {
  namespace pm = revsph::portable;
  const double inf = HUGE_VAL;
  int failures = 0;
  const auto expect_bits = [&failures](const char* what, double got, double expected) {
    if (bits_of(got) != bits_of(expected) && !(std::isnan(got) && std::isnan(expected))) {
      std::printf("FAILED special value: %s = %a, expected %a\n", what, got, expected);
      ++failures;
    }
  };
  expect_bits("exp(0)", pm::exp(0.0), 1.0);
  expect_bits("exp(-inf)", pm::exp(-inf), 0.0);
  expect_bits("exp(inf)", pm::exp(inf), inf);
  expect_bits("exp(710)", pm::exp(710.0), inf);
  expect_bits("exp(-746)", pm::exp(-746.0), 0.0);
  expect_bits("exp(-745)", pm::exp(-745.0), 0x1p-1074);
  expect_bits("exp(709.78)", pm::exp(709.78), 0x1.fe9ce5c4c52b4p+1023);
  expect_bits("exp(-720.5)", pm::exp(-720.5), 0x0.00005cf08fffp-1022);
  expect_bits("exp(nan)", pm::exp(NAN), NAN);
  expect_bits("log(1)", pm::log(1.0), 0.0);
  expect_bits("log(0)", pm::log(0.0), -inf);
  expect_bits("log(-1)", pm::log(-1.0), NAN);
  expect_bits("log(inf)", pm::log(inf), inf);
  expect_bits("log(nan)", pm::log(NAN), NAN);
  expect_bits("log(2^-1074)", pm::log(0x1p-1074), -0x1.74385446d71c3p+9);
  expect_bits("log(DBL_MAX)", pm::log(0x1.fffffffffffffp1023), 0x1.62e42fefa39efp+9);
  expect_bits("pow(0.3, 0)", pm::pow(0.3, 0.0), 1.0);
  expect_bits("pow(1, nan)", pm::pow(1.0, NAN), 1.0);
  expect_bits("pow(2, 10)", pm::pow(2.0, 10.0), 1024.0);
  expect_bits("pow(10, -2)", pm::pow(10.0, -2.0), 0.01);
  expect_bits("pow(4, 0.5)", pm::pow(4.0, 0.5), 2.0);
  expect_bits("pow(0, 2)", pm::pow(0.0, 2.0), NAN);
  expect_bits("pow(-1, 2)", pm::pow(-1.0, 2.0), NAN);
  expect_bits("pow(10, 400)", pm::pow(10.0, 400.0), inf);
  expect_bits("pow(10, -400)", pm::pow(10.0, -400.0), 0.0);
  expect_bits("pow(inf, 2)", pm::pow(inf, 2.0), inf);
  expect_bits("sin(-0)", pm::sin(-0.0), -0.0);
  expect_bits("sin(0)", pm::sin(0.0), 0.0);
  expect_bits("cos(0)", pm::cos(0.0), 1.0);
  expect_bits("sin(nan)", pm::sin(NAN), NAN);
  expect_bits("cos(nan)", pm::cos(NAN), NAN);
  expect_bits("sin(2^20)", pm::sin(0x1p20), 0x1.526ccb2fc8656p-2);
  expect_bits("cos(2^20)", pm::cos(0x1p20), 0x1.e33ada92fe2aep-1);
  expect_bits("cbrt(-8)", pm::cbrt(-8.0), -2.0);
  expect_bits("cbrt(27)", pm::cbrt(27.0), 3.0);
  expect_bits("cbrt(-0)", pm::cbrt(-0.0), -0.0);
  expect_bits("cbrt(2^-1074)", pm::cbrt(0x1p-1074), 0x1p-358);
  expect_bits("cbrt(-inf)", pm::cbrt(-inf), -inf);
  for (double x : {0x1.0000000000001p20, -0x1p21, 1e300, inf, -inf}) {
    for (int function = 0; function < 2; ++function) {
      bool thrown = false;
      try {
        (void)(function == 0 ? pm::sin(x) : pm::cos(x));
      } catch (const std::domain_error&) {
        thrown = true;
      }
      if (!thrown) {
        std::printf("FAILED: %s(%g) did not throw std::domain_error\n", function == 0 ? "sin" : "cos", x);
        ++failures;
      }
    }
  }
  return failures;
}

} // namespace

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;
  if (!(scale > 0.0)) {
    std::fprintf(stderr, "usage: math_accuracy [scale > 0]\n");
    return 2;
  }
  const int special_failures = check_special_values();
  const std::vector<Row> rows = run_all(scale);

  std::printf("revsph::portable against MPFR (%d bits); ulp = ulp of the exact value; limit %.2f ulp\n",
              static_cast<int>(reference_precision), max_allowed_ulps);
  std::printf("%-5s %-46s %9s %9s %-46s %10s %10s %7s\n", "func", "range", "count", "max ulp", "argument of the max",
              "corr.rnd", "= glibc", "seconds");
  long total = 0;
  int failed_rows = 0;
  for (const Row& row : rows) {
    char argument[64];
    if (row.function == "pow")
      std::snprintf(argument, sizeof argument, "%.17g ^ %.17g", row.worst.x, row.worst.y);
    else
      std::snprintf(argument, sizeof argument, "%.17g", row.worst.x);
    const bool ok = row.max_ulps <= max_allowed_ulps;
    if (!ok) ++failed_rows;
    std::printf("%-5s %-46s %9ld %9.4f %-46s %9.5f%% %9.3f%% %7.2f%s\n", row.function.c_str(), row.range.c_str(),
                row.count, row.max_ulps, argument,
                100.0 * static_cast<double>(row.correctly_rounded) / static_cast<double>(row.count),
                100.0 * static_cast<double>(row.same_as_glibc) / static_cast<double>(row.count), row.seconds,
                ok ? "" : "  <- FAILED");
    total += row.count;
  }
  std::printf("%ld arguments; checksum of all results: %016llx\n", total, static_cast<unsigned long long>(checksum));
  if (failed_rows > 0 || special_failures > 0) {
    std::printf("math_accuracy: FAILED (%d rows above %.2f ulp, %d special values wrong)\n", failed_rows,
                max_allowed_ulps, special_failures);
    return 1;
  }
  std::printf("math_accuracy: all within %.2f ulp, special values right\n", max_allowed_ulps);
  return 0;
}
