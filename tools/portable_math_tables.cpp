// Prints the constants and tables of include/revsph/portable_math.hpp as hex
// float literals, each computed with MPFR at 256 bits and rounded to nearest
// double (a double-double pair is hi = round(v), lo = round(v - hi)).
// Run it only to regenerate or audit the header; the build never runs it:
//   g++ -O2 -std=c++20 tools/portable_math_tables.cpp -lmpfr -lgmp -o /tmp/tables && /tmp/tables
#include <mpfr.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace {

constexpr mpfr_prec_t precision = 256;

struct Number {
  mpfr_t value;
  Number() { mpfr_init2(value, precision); }
  ~Number() { mpfr_clear(value); }
  Number(const Number&) = delete;
  Number& operator=(const Number&) = delete;
};

double to_double(const mpfr_t v) { return mpfr_get_d(v, MPFR_RNDN); }

// v rounded to nearest with at most `bits` significant bits.
double round_to_bits(const mpfr_t v, int bits) {
  mpfr_t t;
  mpfr_init2(t, bits);
  mpfr_set(t, v, MPFR_RNDN);
  double result = mpfr_get_d(t, MPFR_RNDN);
  mpfr_clear(t);
  return result;
}

// v = hi + lo, hi = round(v), lo = round(v - hi).
void split_pair(const mpfr_t v, double& hi, double& lo) {
  Number rest;
  hi = to_double(v);
  mpfr_sub_d(rest.value, v, hi, MPFR_RNDN);
  lo = to_double(rest.value);
}

double from_bits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

void print_constant(const char* name, double value, const char* comment) {
  std::printf("inline constexpr double %s = %a; // %s\n", name, value, comment);
}

void print_exp() {
  Number ln2, step, v, rest;
  mpfr_const_log2(ln2.value, MPFR_RNDN);
  mpfr_div_ui(step.value, ln2.value, 64, MPFR_RNDN);
  // step_hi: 36 bits, so m * step_hi is exact for |m| < 2^17.
  double step_hi = round_to_bits(step.value, 36);
  mpfr_sub_d(rest.value, step.value, step_hi, MPFR_RNDN);
  double step_lo = to_double(rest.value);
  mpfr_ui_div(v.value, 64, ln2.value, MPFR_RNDN);
  std::printf("// exp\n");
  print_constant("exp_inverse_step", to_double(v.value), "64 / ln 2");
  print_constant("exp_step_hi", step_hi, "ln 2 / 64, first 36 bits");
  print_constant("exp_step_lo", step_lo, "ln 2 / 64 - exp_step_hi");
  for (int n = 2; n <= 6; ++n) {
    mpfr_set_ui(v.value, 1, MPFR_RNDN);
    for (int i = 2; i <= n; ++i) mpfr_div_ui(v.value, v.value, i, MPFR_RNDN);
    char name[32], comment[32];
    std::snprintf(name, sizeof name, "exp_taylor_%d", n);
    std::snprintf(comment, sizeof comment, "1/%d!", n);
    print_constant(name, to_double(v.value), comment);
  }
  std::printf("// 2^(j/64) = hi + lo, j = 0..63\ninline constexpr double exp_table[64][2] = {\n");
  for (int j = 0; j < 64; ++j) {
    mpfr_set_si(v.value, j, MPFR_RNDN);
    mpfr_div_ui(v.value, v.value, 64, MPFR_RNDN);
    mpfr_exp2(v.value, v.value, MPFR_RNDN);
    double hi, lo;
    split_pair(v.value, hi, lo);
    std::printf("    {%a, %a},\n", hi, lo);
  }
  std::printf("};\n");
}

void print_log() {
  Number ln2, v, lo_edge, hi_edge, log_value;
  mpfr_const_log2(ln2.value, MPFR_RNDN);
  double ln2_hi = round_to_bits(ln2.value, 42);
  mpfr_sub_d(v.value, ln2.value, ln2_hi, MPFR_RNDN);
  std::printf("// log\n");
  print_constant("log_ln2_hi", ln2_hi, "ln 2, first 42 bits");
  print_constant("log_ln2_lo", to_double(v.value), "ln 2 - log_ln2_hi");
  for (int n = 3; n <= 8; ++n) {
    mpfr_set_si(v.value, (n % 2 == 0) ? -1 : 1, MPFR_RNDN);
    mpfr_div_ui(v.value, v.value, n, MPFR_RNDN);
    char name[32], comment[32];
    std::snprintf(name, sizeof name, "log_taylor_%d", n);
    std::snprintf(comment, sizeof comment, "%s1/%d", (n % 2 == 0) ? "-" : "", n);
    print_constant(name, to_double(v.value), comment);
  }
  // Interval i: the doubles whose bits minus log_offset have i in bits 45..51.
  const std::uint64_t offset = 0x3fe5f00000000000ULL;
  std::printf("// interval i = 0..127: {c, -log(c) hi, -log(c) lo}, c = 1/midpoint with 24 bits; c = 1 "
              "for the interval holding 1\ninline constexpr double log_table[128][3] = {\n");
  for (std::uint64_t i = 0; i < 128; ++i) {
    double low = from_bits(offset + (i << 45));
    double high = from_bits(offset + ((i + 1) << 45));
    double c;
    if (low <= 1.0 && 1.0 < high) {
      c = 1.0;
    } else {
      mpfr_set_d(lo_edge.value, low, MPFR_RNDN);
      mpfr_set_d(hi_edge.value, high, MPFR_RNDN);
      mpfr_add(v.value, lo_edge.value, hi_edge.value, MPFR_RNDN);
      mpfr_ui_div(v.value, 2, v.value, MPFR_RNDN);
      c = round_to_bits(v.value, 24);
    }
    mpfr_set_d(v.value, c, MPFR_RNDN);
    mpfr_log(log_value.value, v.value, MPFR_RNDN);
    mpfr_neg(log_value.value, log_value.value, MPFR_RNDN);
    if (mpfr_zero_p(log_value.value)) mpfr_set_zero(log_value.value, 1); // +0 for c = 1
    double hi, lo;
    split_pair(log_value.value, hi, lo);
    std::printf("    {%a, %a, %a},\n", c, hi, lo);
  }
  std::printf("};\n");
}

void print_trigonometric() {
  Number pi, v, rest;
  mpfr_const_pi(pi.value, MPFR_RNDN);
  mpfr_div_2ui(v.value, pi.value, 1, MPFR_RNDN);
  mpfr_set(rest.value, v.value, MPFR_RNDN);
  std::printf("// sin, cos\n");
  // pi/2 = part_1 + part_2 + part_3 + part_4: three 33-bit parts (k * part
  // exact for |k| < 2^20) and the rest rounded to a double.
  const char* names[4] = {"half_pi_1", "half_pi_2", "half_pi_3", "half_pi_4"};
  for (int p = 0; p < 4; ++p) {
    double part = (p < 3) ? round_to_bits(rest.value, 33) : to_double(rest.value);
    print_constant(names[p], part, p < 3 ? "pi/2 part, 33 bits" : "pi/2 - parts 1 to 3");
    mpfr_sub_d(rest.value, rest.value, part, MPFR_RNDN);
  }
  std::printf("// pi/2 - (parts 1 to 4) = %a\n", to_double(rest.value));
  mpfr_ui_div(v.value, 2, pi.value, MPFR_RNDN);
  print_constant("two_over_pi", to_double(v.value), "2/pi");
  mpfr_div_2ui(v.value, pi.value, 2, MPFR_RNDN);
  print_constant("quarter_pi", to_double(v.value), "pi/4");
  // -1/6 as a pair, then the Taylor coefficients 1/n! with sign.
  mpfr_set_si(v.value, -1, MPFR_RNDN);
  mpfr_div_ui(v.value, v.value, 6, MPFR_RNDN);
  double hi, lo;
  split_pair(v.value, hi, lo);
  print_constant("sin_taylor_3_hi", hi, "-1/3!");
  print_constant("sin_taylor_3_lo", lo, "-1/3! - sin_taylor_3_hi");
  mpfr_set_ui(v.value, 1, MPFR_RNDN);
  mpfr_div_ui(v.value, v.value, 24, MPFR_RNDN);
  split_pair(v.value, hi, lo);
  print_constant("cos_taylor_4_hi", hi, "1/4!");
  print_constant("cos_taylor_4_lo", lo, "1/4! - cos_taylor_4_hi");
  for (int n = 5; n <= 18; ++n) {
    mpfr_set_si(v.value, (n / 2) % 2 == 0 ? 1 : -1, MPFR_RNDN);
    for (int i = 2; i <= n; ++i) mpfr_div_ui(v.value, v.value, i, MPFR_RNDN);
    char name[32], comment[32];
    std::snprintf(name, sizeof name, "%s_taylor_%d", n % 2 == 0 ? "cos" : "sin", n);
    std::snprintf(comment, sizeof comment, "%s1/%d!", (n / 2) % 2 == 0 ? "" : "-", n);
    print_constant(name, to_double(v.value), comment);
  }
}

} // namespace

int main() {
  print_exp();
  print_log();
  print_trigonometric();
  return 0;
}
