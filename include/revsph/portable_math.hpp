// Transcendental functions from basic IEEE-754 double operations only, so
// that their results are the same bits on every machine and compiler
// (docs/foundations.md, invariant 6). Each function is a fixed sequence of
// +, -, *, / on doubles in round-to-nearest, exact bit manipulation and
// constants written as hex literals: no libm call, no fused multiply-add, no
// long double, no table computed at run time.
//
// Requirements on the translation unit that includes this header: no
// contraction of a * b + c into FMA (GCC: -ffp-contract=off, the project's
// flag and the default of -std=c++NN but not of -std=gnu++NN; Clang: any
// setting but -ffp-contract=fast, the pragma below turning it off here), no
// -ffast-math, double arithmetic evaluated in double (FLT_EVAL_METHOD == 0:
// SSE2 on x86, not the x87 unit), and the default rounding mode. Fast-math
// and the evaluation method are checked below.
//
// Accuracy, measured against MPFR by tests/math_accuracy.cpp over the
// ranges listed there (which fails above 1 ulp): below 0.52 ulp in every
// row, the correctly rounded double for 99.8 % or more of the arguments.
// Domains (outside them the documented value or exception):
//   exp(x)    all x; +inf where e^x > DBL_MAX (x > 709.78), 0 below
//             -745.13, subnormal results rounded twice (first to 53 bits,
//             then to the subnormal grid).
//   log(x)    x > 0 (subnormals included); log(0) = -inf, log(x < 0) = NaN,
//             log(+inf) = +inf.
//   pow(x, y) x > 0 finite; pow(x, 0) = 1 and pow(1, y) = 1 for every y
//             (NaN included); x <= 0 or NaN gives NaN.
//   sin, cos  |x| <= 2^20 = 1048576; larger |x| (and infinities) throw
//             std::domain_error; NaN gives NaN.
//   cbrt(x)   all x.
// Tables and constants are printed by tools/portable_math_tables.cpp
// (MPFR at 256 bits, rounded to nearest double).
#pragma once

#include <cfloat>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "revsph/portable_math.hpp needs IEEE semantics: compile without -ffast-math and -ffinite-math-only"
#endif
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "revsph/portable_math.hpp needs double operations evaluated in double (FLT_EVAL_METHOD == 0)"
#endif

// Clang contracts a * b + c inside one expression unless told not to; the
// pragma holds for the compound statement it opens and survives inlining.
// GCC has no such pragma: its translation units need -ffp-contract=off.
#if defined(__clang__)
#define REVSPH_PORTABLE_NO_CONTRACTION _Pragma("clang fp contract(off)")
#else
#define REVSPH_PORTABLE_NO_CONTRACTION
#endif

namespace revsph::portable {

namespace detail {

inline std::uint64_t bits_of(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

inline double double_from_bits(std::uint64_t bits) {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// 2^k for -1022 <= k <= 1023, built from its bits (exact).
inline double power_of_two(int k) { return double_from_bits(static_cast<std::uint64_t>(k + 1023) << 52); }

inline double absolute(double x) { return double_from_bits(bits_of(x) & 0x7fffffffffffffffULL); }

// An unevaluated sum hi + lo.
struct DoubleDouble {
  double hi;
  double lo;
};

// hi + lo == a + b exactly and hi == fl(a + b), for any a and b (Knuth).
inline DoubleDouble two_sum(double a, double b) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const double sum = a + b;
  const double b_part = sum - a;
  const double a_part = sum - b_part;
  return {sum, (a - a_part) + (b - b_part)};
}

// The same when |a| >= |b| or a == 0 (Dekker).
inline DoubleDouble fast_two_sum(double a, double b) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const double sum = a + b;
  return {sum, b - (sum - a)};
}

// a == hi + lo with hi and lo of at most 26 significant bits each
// (Veltkamp), for |a| < 2^995.
inline DoubleDouble split(double a) {
  REVSPH_PORTABLE_NO_CONTRACTION
  constexpr double splitter = 0x1p27 + 1.0;
  const double scaled = splitter * a;
  const double hi = scaled - (scaled - a);
  return {hi, a - hi};
}

// hi + lo == a * b exactly and hi == fl(a * b), without FMA (Dekker), when
// neither the product nor the split overflows and the low part does not
// underflow.
inline DoubleDouble two_product(double a, double b) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const double product = a * b;
  const DoubleDouble a_parts = split(a);
  const DoubleDouble b_parts = split(b);
  const double error = (((a_parts.hi * b_parts.hi - product) + a_parts.hi * b_parts.lo) + a_parts.lo * b_parts.hi) +
                       a_parts.lo * b_parts.lo;
  return {product, error};
}

// Adding then subtracting 1.5 * 2^52 rounds |x| < 2^51 to the nearest
// integer (ties to even): the sum's last bit is the units bit.
inline constexpr double round_to_integer_shifter = 0x1.8p52;

// Constants and tables printed by tools/portable_math_tables.cpp.
// exp_of_double_double
inline constexpr double exp_inverse_step = 0x1.71547652b82fep+6; // 64 / ln 2
inline constexpr double exp_step_hi = 0x1.62e42fefap-7; // ln 2 / 64, first 36 bits
inline constexpr double exp_step_lo = 0x1.cf79abc9e3b3ap-46; // ln 2 / 64 - exp_step_hi
inline constexpr double exp_taylor_2 = 0x1p-1; // 1/2!
inline constexpr double exp_taylor_3 = 0x1.5555555555555p-3; // 1/3!
inline constexpr double exp_taylor_4 = 0x1.5555555555555p-5; // 1/4!
inline constexpr double exp_taylor_5 = 0x1.1111111111111p-7; // 1/5!
inline constexpr double exp_taylor_6 = 0x1.6c16c16c16c17p-10; // 1/6!
// 2^(j/64) = hi + lo, j = 0..63
inline constexpr double exp_table[64][2] = {
    {0x1p+0, 0x0p+0},
    {0x1.02c9a3e778061p+0, -0x1.19083535b085dp-56},
    {0x1.059b0d3158574p+0, 0x1.d73e2a475b465p-55},
    {0x1.0874518759bc8p+0, 0x1.186be4bb284ffp-57},
    {0x1.0b5586cf9890fp+0, 0x1.8a62e4adc610bp-54},
    {0x1.0e3ec32d3d1a2p+0, 0x1.03a1727c57b53p-59},
    {0x1.11301d0125b51p+0, -0x1.6c51039449b3ap-54},
    {0x1.1429aaea92dep+0, -0x1.32fbf9af1369ep-54},
    {0x1.172b83c7d517bp+0, -0x1.19041b9d78a76p-55},
    {0x1.1a35beb6fcb75p+0, 0x1.e5b4c7b4968e4p-55},
    {0x1.1d4873168b9aap+0, 0x1.e016e00a2643cp-54},
    {0x1.2063b88628cd6p+0, 0x1.dc775814a8495p-55},
    {0x1.2387a6e756238p+0, 0x1.9b07eb6c70573p-54},
    {0x1.26b4565e27cddp+0, 0x1.2bd339940e9d9p-55},
    {0x1.29e9df51fdee1p+0, 0x1.612e8afad1255p-55},
    {0x1.2d285a6e4030bp+0, 0x1.0024754db41d5p-54},
    {0x1.306fe0a31b715p+0, 0x1.6f46ad23182e4p-55},
    {0x1.33c08b26416ffp+0, 0x1.32721843659a6p-54},
    {0x1.371a7373aa9cbp+0, -0x1.63aeabf42eae2p-54},
    {0x1.3a7db34e59ff7p+0, -0x1.5e436d661f5e3p-56},
    {0x1.3dea64c123422p+0, 0x1.ada0911f09ebcp-55},
    {0x1.4160a21f72e2ap+0, -0x1.ef3691c309278p-58},
    {0x1.44e086061892dp+0, 0x1.89b7a04ef80dp-59},
    {0x1.486a2b5c13cdp+0, 0x1.3c1a3b69062fp-56},
    {0x1.4bfdad5362a27p+0, 0x1.d4397afec42e2p-56},
    {0x1.4f9b2769d2ca7p+0, -0x1.4b309d25957e3p-54},
    {0x1.5342b569d4f82p+0, -0x1.07abe1db13cadp-55},
    {0x1.56f4736b527dap+0, 0x1.9bb2c011d93adp-54},
    {0x1.5ab07dd485429p+0, 0x1.6324c054647adp-54},
    {0x1.5e76f15ad2148p+0, 0x1.ba6f93080e65ep-54},
    {0x1.6247eb03a5585p+0, -0x1.383c17e40b497p-54},
    {0x1.6623882552225p+0, -0x1.bb60987591c34p-54},
    {0x1.6a09e667f3bcdp+0, -0x1.bdd3413b26456p-54},
    {0x1.6dfb23c651a2fp+0, -0x1.bbe3a683c88abp-57},
    {0x1.71f75e8ec5f74p+0, -0x1.16e4786887a99p-55},
    {0x1.75feb564267c9p+0, -0x1.0245957316dd3p-54},
    {0x1.7a11473eb0187p+0, -0x1.41577ee04992fp-55},
    {0x1.7e2f336cf4e62p+0, 0x1.05d02ba15797ep-56},
    {0x1.82589994cce13p+0, -0x1.d4c1dd41532d8p-54},
    {0x1.868d99b4492edp+0, -0x1.fc6f89bd4f6bap-54},
    {0x1.8ace5422aa0dbp+0, 0x1.6e9f156864b27p-54},
    {0x1.8f1ae99157736p+0, 0x1.5cc13a2e3976cp-55},
    {0x1.93737b0cdc5e5p+0, -0x1.75fc781b57ebcp-57},
    {0x1.97d829fde4e5p+0, -0x1.d185b7c1b85d1p-54},
    {0x1.9c49182a3f09p+0, 0x1.c7c46b071f2bep-56},
    {0x1.a0c667b5de565p+0, -0x1.359495d1cd533p-54},
    {0x1.a5503b23e255dp+0, -0x1.d2f6edb8d41e1p-54},
    {0x1.a9e6b5579fdbfp+0, 0x1.0fac90ef7fd31p-54},
    {0x1.ae89f995ad3adp+0, 0x1.7a1cd345dcc81p-54},
    {0x1.b33a2b84f15fbp+0, -0x1.2805e3084d708p-57},
    {0x1.b7f76f2fb5e47p+0, -0x1.5584f7e54ac3bp-56},
    {0x1.bcc1e904bc1d2p+0, 0x1.23dd07a2d9e84p-55},
    {0x1.c199bdd85529cp+0, 0x1.11065895048ddp-55},
    {0x1.c67f12e57d14bp+0, 0x1.2884dff483cadp-54},
    {0x1.cb720dcef9069p+0, 0x1.503cbd1e949dbp-56},
    {0x1.d072d4a07897cp+0, -0x1.cbc3743797a9cp-54},
    {0x1.d5818dcfba487p+0, 0x1.2ed02d75b3707p-55},
    {0x1.da9e603db3285p+0, 0x1.c2300696db532p-54},
    {0x1.dfc97337b9b5fp+0, -0x1.1a5cd4f184b5cp-54},
    {0x1.e502ee78b3ff6p+0, 0x1.39e8980a9cc8fp-55},
    {0x1.ea4afa2a490dap+0, -0x1.e9c23179c2893p-54},
    {0x1.efa1bee615a27p+0, 0x1.dc7f486a4b6bp-54},
    {0x1.f50765b6e454p+0, 0x1.9d3e12dd8a18bp-54},
    {0x1.fa7c1819e90d8p+0, 0x1.74853f3a5931ep-55},
};
// log
// Intervals of log_double_double: bits of x minus this, bits 45..51.
inline constexpr std::uint64_t log_offset = 0x3fe5f00000000000ULL;
inline constexpr double log_ln2_hi = 0x1.62e42fefa38p-1; // ln 2, first 42 bits
inline constexpr double log_ln2_lo = 0x1.ef35793c7673p-45; // ln 2 - log_ln2_hi
inline constexpr double log_taylor_3 = 0x1.5555555555555p-2; // 1/3
inline constexpr double log_taylor_4 = -0x1p-2; // -1/4
inline constexpr double log_taylor_5 = 0x1.999999999999ap-3; // 1/5
inline constexpr double log_taylor_6 = -0x1.5555555555555p-3; // -1/6
inline constexpr double log_taylor_7 = 0x1.2492492492492p-3; // 1/7
inline constexpr double log_taylor_8 = -0x1p-3; // -1/8
// interval i = 0..127: {c, -log(c) hi, -log(c) lo}, c = 1/midpoint with 24 bits; c = 1 for the interval holding 1
inline constexpr double log_table[128][3] = {
    {0x1.745d18p+0, -0x1.7fafa5bd81514p-2, 0x1.218ffa02291ccp-58},
    {0x1.724288p+0, -0x1.79e266a7cfb3ep-2, 0x1.e168817399478p-56},
    {0x1.702e06p+0, -0x1.741d881c67bbp-2, -0x1.bca4ee9f4402dp-56},
    {0x1.6e1f76p+0, -0x1.6e60ec72f196ap-2, -0x1.575efe5eb99f7p-56},
    {0x1.6c16c2p+0, -0x1.68ac8589c6a0fp-2, 0x1.6cd89da30aa26p-57},
    {0x1.6a13cep+0, -0x1.6300334baac3cp-2, 0x1.c7e70325c5726p-57},
    {0x1.681682p+0, -0x1.5d5bdfa595f2ap-2, 0x1.6a087123dc617p-59},
    {0x1.661ec6p+0, -0x1.57bf73648d1f4p-2, -0x1.25ee3bd37932cp-58},
    {0x1.642c86p+0, -0x1.522ae1b38a3d5p-2, 0x1.47bf4b01a8a1cp-56},
    {0x1.623fa8p+0, -0x1.4c9e0b8172c37p-2, 0x1.648d7fb3a7409p-56},
    {0x1.605816p+0, -0x1.4718dc171c41bp-2, -0x1.0fb4c14b01999p-60},
    {0x1.5e75bcp+0, -0x1.419b438d5e8c4p-2, 0x1.41226ae02c643p-56},
    {0x1.5c9882p+0, -0x1.3c2525533317bp-2, 0x1.4ad28b1bfe46dp-56},
    {0x1.5ac056p+0, -0x1.36b67563e110fp-2, 0x1.4e93cecebb6fdp-56},
    {0x1.58ed24p+0, -0x1.314f20fd35cd3p-2, -0x1.452d1e21f20cfp-57},
    {0x1.571ed4p+0, -0x1.2bef087dc9353p-2, 0x1.4adad78e9b5dep-56},
    {0x1.555556p+0, -0x1.269623134db8ap-2, -0x1.e0efb88485a95p-56},
    {0x1.539094p+0, -0x1.21445520eb8cfp-2, 0x1.cc28bd90e2d1cp-56},
    {0x1.51d07ep+0, -0x1.1bf99425a6b8cp-2, -0x1.6ea8982c1b6a6p-56},
    {0x1.501502p+0, -0x1.16b5ced2cfb6bp-2, 0x1.ab042137ccc6dp-56},
    {0x1.4e5e0ap+0, -0x1.1178e6c27e478p-2, -0x1.6338a64271d5p-58},
    {0x1.4cab88p+0, -0x1.0c42d516162dfp-2, -0x1.258b1afe1ef18p-56},
    {0x1.4afd6ap+0, -0x1.071385f4d5862p-2, -0x1.c5b16ed4d3be3p-56},
    {0x1.49539ep+0, -0x1.01eae4aa6c69p-2, 0x1.141487e43eecap-58},
    {0x1.47ae14p+0, -0x1.f991c3cb3b37p-3, -0x1.f664fd6f98079p-57},
    {0x1.460cbcp+0, -0x1.ef5adb2dcffdcp-3, -0x1.aea97b9674356p-59},
    {0x1.446f86p+0, -0x1.e530edde7100ep-3, 0x1.c762822b0494fp-57},
    {0x1.42d662p+0, -0x1.db13d8bd4893bp-3, 0x1.1dee339ef3e0fp-58},
    {0x1.414142p+0, -0x1.d10383e655e65p-3, 0x1.bf3a9408c740ep-58},
    {0x1.3fb014p+0, -0x1.c6ffbc8f00f71p-3, 0x1.9e58b2c54f9fap-57},
    {0x1.3e22ccp+0, -0x1.bd0874c3bd8abp-3, -0x1.fba6ac93f4d84p-57},
    {0x1.3c995ap+0, -0x1.b31d83a5bce39p-3, -0x1.78ac52cb7ac03p-57},
    {0x1.3b13b2p+0, -0x1.a93ed8c8ad9cap-3, -0x1.bcafd38941b76p-57},
    {0x1.3991c2p+0, -0x1.9f6c3b808964cp-3, 0x1.3697c29e2bc83p-57},
    {0x1.381382p+0, -0x1.95a5b2ef70165p-3, 0x1.0bd355c29ddcap-58},
    {0x1.3698ep+0, -0x1.8beb03b38fe73p-3, -0x1.55aadebeecd25p-58},
    {0x1.3521dp+0, -0x1.823c18551a3bep-3, 0x1.1232cbc613cdfp-57},
    {0x1.33ae46p+0, -0x1.7898da4444c6fp-3, -0x1.f3c7b9cb22e4fp-57},
    {0x1.323e34p+0, -0x1.6f01247756aaap-3, 0x1.cde5b5b88c1bap-57},
    {0x1.30d19p+0, -0x1.6574eb68c133ap-3, 0x1.3a69e1f36ee28p-57},
    {0x1.2f684cp+0, -0x1.5bf407b543db1p-3, 0x1.1f5b3f6b8a29ap-61},
    {0x1.2e025cp+0, -0x1.527e5e2a1b58dp-3, 0x1.38d4b41320354p-60},
    {0x1.2c9fb4p+0, -0x1.4913d2733b54p-3, 0x1.8d56835064acfp-58},
    {0x1.2b404ap+0, -0x1.3fb454c9928adp-3, 0x1.9c7ea39427cep-57},
    {0x1.29e412p+0, -0x1.365fc6c159004p-3, -0x1.fa81ce5c7dc22p-59},
    {0x1.288b02p+0, -0x1.2d16169868118p-3, -0x1.b9990f14c08acp-60},
    {0x1.27350cp+0, -0x1.23d715e49c1f7p-3, -0x1.471fd5840ded1p-59},
    {0x1.25e228p+0, -0x1.1aa2bea23f6fcp-3, -0x1.4e449f1d34012p-57},
    {0x1.24924ap+0, -0x1.1178ee227e458p-3, 0x1.0e6315f01cba1p-58},
    {0x1.234568p+0, -0x1.08598e99e39fcp-3, 0x1.d6ffe1ed6a14bp-61},
    {0x1.21fb78p+0, -0x1.fe89129dbd565p-4, -0x1.4d82f752c5c5dp-60},
    {0x1.20b47p+0, -0x1.ec738d30a10e3p-4, -0x1.2e9fc48994b23p-58},
    {0x1.1f7048p+0, -0x1.da727838446ap-4, -0x1.401fa7c1ddac2p-58},
    {0x1.1e2ef4p+0, -0x1.c885845bc4b1ap-4, -0x1.838cbbbf5119cp-58},
    {0x1.1cf06ap+0, -0x1.b6ac7c9ad5ad1p-4, 0x1.4059213275b49p-59},
    {0x1.1bb4a4p+0, -0x1.a4e763cb1bc38p-4, 0x1.7b5ca204397afp-58},
    {0x1.1a7b96p+0, -0x1.9335e4d594988p-4, -0x1.70eaf4f4bbbe8p-59},
    {0x1.194538p+0, -0x1.8197e2740e3fp-4, 0x1.1834803aef5ap-62},
    {0x1.181182p+0, -0x1.700d3deeac089p-4, -0x1.636beb2ea0f07p-59},
    {0x1.16e068p+0, -0x1.5e959c59791a7p-4, -0x1.738712986ee6fp-58},
    {0x1.15b1e6p+0, -0x1.4d31165207eacp-4, -0x1.ed3e85945daedp-59},
    {0x1.1485fp+0, -0x1.3bdf4d7d1ee1p-4, 0x1.42b50077a821fp-58},
    {0x1.135c82p+0, -0x1.2aa0580471746p-4, -0x1.d473f9eb51486p-63},
    {0x1.12358ep+0, -0x1.1973b6346554fp-4, -0x1.7aa7935cffc9ep-59},
    {0x1.111112p+0, -0x1.08599959e39a5p-4, 0x1.dd6f24e581de9p-58},
    {0x1.0fef02p+0, -0x1.eea338406b7b4p-5, -0x1.636418ebdc19dp-60},
    {0x1.0ecf56p+0, -0x1.ccb7265ddb24dp-5, 0x1.2484ecf07bd2fp-62},
    {0x1.0db20ap+0, -0x1.aaef1ccfb10bap-5, -0x1.635255ad357afp-61},
    {0x1.0c9714p+0, -0x1.894a8349fb262p-5, -0x1.a8ba3266070cdp-60},
    {0x1.0b7e6ep+0, -0x1.67c937ed4bad1p-5, -0x1.d04b81ea77462p-61},
    {0x1.0a681p+0, -0x1.466ad942de386p-5, 0x1.cdd79e9f4c30ap-59},
    {0x1.0953f4p+0, -0x1.252f4078d1811p-5, -0x1.5c05d0df52f35p-62},
    {0x1.08421p+0, -0x1.0415c89e74404p-5, -0x1.c05c9c81fdecdp-59},
    {0x1.07326p+0, -0x1.c63d06c14aa2ap-6, 0x1.ce0457bdc1cap-60},
    {0x1.0624dep+0, -0x1.8492858c8c979p-6, -0x1.ae6fe2825ebcbp-60},
    {0x1.05198p+0, -0x1.432ab25980c41p-6, 0x1.8cda48e559ae8p-60},
    {0x1.041042p+0, -0x1.0205a38935667p-6, 0x1.b0647ce7d4d29p-61},
    {0x1.03091cp+0, -0x1.8244e0388a0dcp-7, 0x1.f6904cc57aa6bp-63},
    {0x1.020408p+0, -0x1.01014f588de6dp-7, -0x1.46662bec2797ap-62},
    {0x1.010102p+0, -0x1.0081539588355p-8, -0x1.797b0f23fe90ap-62},
    {0x1p+0, 0x0p+0, 0x0p+0},
    {0x1.fc07fp-1, 0x1.fe02b6b106791p-8, -0x1.e44b538c673f4p-67},
    {0x1.f81f82p-1, 0x1.fc0a890fc03e4p-7, 0x1.f3db4e851a025p-64},
    {0x1.f4465ap-1, 0x1.7b91acfd5b11cp-6, 0x1.893fa9f13608bp-61},
    {0x1.f07c2p-1, 0x1.f82990e78338p-6, 0x1.33e345a474878p-60},
    {0x1.ecc07cp-1, 0x1.39e86e1febd8dp-5, 0x1.c80a727d55e91p-60},
    {0x1.e9131ap-1, 0x1.77459be32dd23p-5, 0x1.58d3f33863dffp-59},
    {0x1.e573acp-1, 0x1.b42de091971d5p-5, 0x1.4a3464fc1289ep-59},
    {0x1.e1e1e2p-1, 0x1.f0a30a01162a7p-5, 0x1.85f3259b11022p-59},
    {0x1.de5d6ep-1, 0x1.1653710a37ae3p-4, 0x1.5312e2535944p-59},
    {0x1.dae608p-1, 0x1.341d7461bd1ddp-4, 0x1.29980db65a305p-60},
    {0x1.d77b66p-1, 0x1.51b06dd061852p-4, 0x1.593c4cf73c323p-59},
    {0x1.d41d42p-1, 0x1.6f0d272e56b4dp-4, -0x1.106d99604b992p-58},
    {0x1.d0cb58p-1, 0x1.8c3465e319b45p-4, 0x1.5acc0f5bb481ap-60},
    {0x1.cd8568p-1, 0x1.a926d8a4ad57p-4, -0x1.af42b3ab91a14p-60},
    {0x1.ca4b3p-1, 0x1.c5e54bf5bc748p-4, -0x1.a8a79e01fa78fp-58},
    {0x1.c71c72p-1, 0x1.e27074e2af2e8p-4, -0x1.615782ac8ac09p-60},
    {0x1.c3f8fp-1, 0x1.fec9141dbeabbp-4, 0x1.51728cfa743d2p-59},
    {0x1.c0e07p-1, 0x1.0d77e8cd08e5ap-3, 0x1.9a5dc63e58601p-57},
    {0x1.bdd2b8p-1, 0x1.1b72b012f67a8p-3, -0x1.1be7e76dbee7fp-57},
    {0x1.bacf92p-1, 0x1.29552c41ff52ep-3, -0x1.1fd1335a9aebep-58},
    {0x1.b7d6c4p-1, 0x1.371fc161e8f75p-3, -0x1.80c9a4ff5c905p-57},
    {0x1.b4e81cp-1, 0x1.44d2b38cb7d29p-3, -0x1.0585316b9acbp-60},
    {0x1.b20364p-1, 0x1.526e5e5a1b438p-3, -0x1.646ff8a44628fp-57},
    {0x1.af286cp-1, 0x1.5ff3060a793d5p-3, -0x1.bc60f05a71a18p-58},
    {0x1.ac5702p-1, 0x1.6d60fce19d21fp-3, -0x1.ab89f5149b2dap-63},
    {0x1.a98ef6p-1, 0x1.7ab890410d909p-3, 0x1.fe36b2d74b0b3p-59},
    {0x1.a6d01ap-1, 0x1.87fa08620c915p-3, -0x1.76ffb21ab1b22p-58},
    {0x1.a41a42p-1, 0x1.9525a80f456b8p-3, -0x1.e6fb3ff47272bp-57},
    {0x1.a16d4p-1, 0x1.a23bbffe2b567p-3, 0x1.9371105cfef01p-59},
    {0x1.9ec8eap-1, 0x1.af3c91880bffep-3, 0x1.e672e728be6fdp-58},
    {0x1.9c2d14p-1, 0x1.bc286be2d8cecp-3, -0x1.c818a4e19ccc6p-57},
    {0x1.99999ap-1, 0x1.c8ff7a79a9a26p-3, -0x1.4f68a22edeab4p-57},
    {0x1.970e5p-1, 0x1.d5c21434fbb98p-3, -0x1.91bbcf9d70802p-57},
    {0x1.948b1p-1, 0x1.e27075e2af2e7p-3, -0x1.61578157356b5p-59},
    {0x1.920fb4p-1, 0x1.ef0adfddc594p-3, 0x1.618e0df41b39bp-59},
    {0x1.8f9c18p-1, 0x1.fb918bd5e3e44p-3, -0x1.caaabca476ee8p-57},
    {0x1.8d3018p-1, 0x1.04025b6b4d04ap-2, -0x1.d1d80fc74adbfp-58},
    {0x1.8acb9p-1, 0x1.0a3250a7390fp-2, -0x1.0460195491c17p-57},
    {0x1.886e6p-1, 0x1.1058bd1ae4ae2p-2, -0x1.9d819228227f2p-56},
    {0x1.861862p-1, 0x1.1675c97aba611p-2, 0x1.1ce6397632e3p-57},
    {0x1.83c978p-1, 0x1.1c898b36999fdp-2, -0x1.f0e5c70fa9c6dp-56},
    {0x1.818182p-1, 0x1.22941e6cf7969p-2, 0x1.442847cb75d73p-58},
    {0x1.7f406p-1, 0x1.2895a0bde86a4p-2, -0x1.0a5b682d74d38p-57},
    {0x1.7d05f4p-1, 0x1.2e8e2bee11d31p-2, -0x1.0f4cdb90968a4p-56},
    {0x1.7ad22p-1, 0x1.347ddb2987d59p-2, 0x1.5915a1bfb7318p-56},
    {0x1.78a4c8p-1, 0x1.3a64c596945eap-2, -0x1.8d0ca31369da2p-58},
    {0x1.767dcep-1, 0x1.404309206a7e5p-2, -0x1.d39f6b12df22ep-57},
};
// reduce_by_half_pi, sin_kernel, cos_kernel
inline constexpr double half_pi_1 = 0x1.921fb544p+0; // pi/2 part, 33 bits
inline constexpr double half_pi_2 = 0x1.0b4611a6p-34; // pi/2 part, 33 bits
inline constexpr double half_pi_3 = 0x1.3198a2ep-69; // pi/2 part, 33 bits
inline constexpr double half_pi_4 = 0x1.b839a252049c1p-104; // pi/2 - parts 1 to 3
// pi/2 - (parts 1 to 4) = 0x1.14cf98e804178p-160
inline constexpr double two_over_pi = 0x1.45f306dc9c883p-1; // 2/pi
inline constexpr double quarter_pi = 0x1.921fb54442d18p-1; // pi/4
inline constexpr double sin_taylor_3_hi = -0x1.5555555555555p-3; // -1/3!
inline constexpr double sin_taylor_3_lo = -0x1.5555555555555p-57; // -1/3! - sin_taylor_3_hi
inline constexpr double cos_taylor_4_hi = 0x1.5555555555555p-5; // 1/4!
inline constexpr double cos_taylor_4_lo = 0x1.5555555555555p-59; // 1/4! - cos_taylor_4_hi
inline constexpr double sin_taylor_5 = 0x1.1111111111111p-7; // 1/5!
inline constexpr double cos_taylor_6 = -0x1.6c16c16c16c17p-10; // -1/6!
inline constexpr double sin_taylor_7 = -0x1.a01a01a01a01ap-13; // -1/7!
inline constexpr double cos_taylor_8 = 0x1.a01a01a01a01ap-16; // 1/8!
inline constexpr double sin_taylor_9 = 0x1.71de3a556c734p-19; // 1/9!
inline constexpr double cos_taylor_10 = -0x1.27e4fb7789f5cp-22; // -1/10!
inline constexpr double sin_taylor_11 = -0x1.ae64567f544e4p-26; // -1/11!
inline constexpr double cos_taylor_12 = 0x1.1eed8eff8d898p-29; // 1/12!
inline constexpr double sin_taylor_13 = 0x1.6124613a86d09p-33; // 1/13!
inline constexpr double cos_taylor_14 = -0x1.93974a8c07c9dp-37; // -1/14!
inline constexpr double sin_taylor_15 = -0x1.ae7f3e733b81fp-41; // -1/15!
inline constexpr double cos_taylor_16 = 0x1.ae7f3e733b81fp-45; // 1/16!
inline constexpr double sin_taylor_17 = 0x1.952c77030ad4ap-49; // 1/17!
inline constexpr double cos_taylor_18 = -0x1.6827863b97d97p-53; // -1/18!

// exp(hi + lo) for |lo| <= ulp(hi) (lo = 0 for a plain double).
// Method: m = round(hi * 64 / ln 2), m = 64 k + j with 0 <= j < 64,
// r = hi + lo - m ln2/64 with |r| <= ln2/128 (r in double-double: m * step_hi
// is exact for |m| < 2^17 and hi - m * step_hi is exact by Sterbenz's lemma),
// exp(hi + lo) = 2^k * 2^(j/64) * exp(r), 2^(j/64) from the table as a pair,
// exp(r) - 1 = r + r^2/2 + ... + r^6/6! (Taylor, truncation below 2^-65).
// The sum before the last rounding is within about 2^-59 of exp relative.
inline double exp_of_double_double(double hi, double lo) {
  REVSPH_PORTABLE_NO_CONTRACTION
  if (!(hi < 0x1.62e6p9)) { // above 709.796875, or NaN
    return hi != hi ? hi : std::numeric_limits<double>::infinity();
  }
  if (hi < -0x1.74910d52d3051p9) return 0.0; // below -745.1332: exp < 2^-1075, rounds to 0
  const double m_rounded = (hi * exp_inverse_step + round_to_integer_shifter) - round_to_integer_shifter;
  const auto m = static_cast<std::int64_t>(m_rounded);
  const int j = static_cast<int>(static_cast<std::uint64_t>(m) & 63U);
  const int k = static_cast<int>((m - j) / 64);
  const double reduced_hi = hi - m_rounded * exp_step_hi;
  const DoubleDouble r = two_sum(reduced_hi, lo - m_rounded * exp_step_lo);
  const double r2 = r.hi * r.hi;
  // Estrin's grouping (a fixed order: the same bits everywhere, shorter chains than Horner's).
  const double higher_terms =
      r2 * ((exp_taylor_2 + r.hi * exp_taylor_3) + r2 * ((exp_taylor_4 + r.hi * exp_taylor_5) + r2 * exp_taylor_6));
  const double exp_r_minus_one = r.hi + (r.lo + higher_terms);
  const double table_hi = exp_table[j][0];
  const double table_lo = exp_table[j][1];
  // 2^(j/64) * exp(r), in [0.9946, 1.99].
  const double scaled = table_hi + (table_lo + table_hi * exp_r_minus_one);
  if (k > 1023) return scaled * power_of_two(k - 1) * 2.0;
  if (k < -1021) return scaled * power_of_two(k + 64) * 0x1p-64;
  return scaled * power_of_two(k);
}

// log(x) = e ln2 + (-log c) + log1p(r), for x > 0 finite.
// Method: x = 2^e z with z in [0.6855, 1.3711) chosen by the bits of x minus
// log_offset, whose bits 45..51 name one of 128 intervals of z; the table
// gives c (about 1/midpoint, 24 bits; c = 1 on the interval around 1) and
// -log(c) as a pair. r = z c - 1 is exact as a pair (z is split into 26 +
// 27 bits, each part times c is exact) and |r| <= 2^-8.
struct LogReduction {
  double exponent; // e
  int interval;
  DoubleDouble r;
};

inline LogReduction reduce_for_log(double x) {
  REVSPH_PORTABLE_NO_CONTRACTION
  int exponent_adjustment = 0;
  if (x < 0x1p-1022) { // subnormal: scale into the normal range (exact)
    x *= 0x1p54;
    exponent_adjustment = -54;
  }
  const std::uint64_t bits = bits_of(x);
  // bits - log_offset + 2^62 is positive for every positive finite x.
  const std::uint64_t shifted = bits + (0x4000000000000000ULL - log_offset);
  const int e = static_cast<int>(shifted >> 52) - 1024;
  const int interval = static_cast<int>((shifted >> 45) & 127U);
  const double z = double_from_bits(bits - (static_cast<std::uint64_t>(static_cast<std::int64_t>(e)) << 52));
  const double z_hi = double_from_bits(bits_of(z) & ~((std::uint64_t{1} << 27) - 1));
  const double z_lo = z - z_hi;
  const double c = log_table[interval][0];
  // z_hi c is within 2^-7 of 1, so z_hi c - 1 is exact (Sterbenz).
  return {static_cast<double>(e + exponent_adjustment), interval, two_sum(z_hi * c - 1.0, z_lo * c)};
}

// log1p(r) - r + r^2/2 = r^3/3 - ... - r^8/8 (Taylor, truncation below
// 2^-75 for |r| <= 2^-8), from r2 = r^2 rounded.
inline double log1p_cubic_and_higher(double r, double r2) {
  REVSPH_PORTABLE_NO_CONTRACTION
  return r2 * r *
         ((log_taylor_3 + r * log_taylor_4) + r2 * ((log_taylor_5 + r * log_taylor_6) + r2 * (log_taylor_7 + r * log_taylor_8)));
}

// log(x) as a pair hi + lo, |lo| <= 2^-8 |hi| (not normalised), for x > 0
// finite: the sum e ln2 + (-log c) + r.hi as a pair, the rest of log1p(r)
// (r.lo (1 - r.hi), -r.hi^2/2 rounded, the cubic and higher terms) in
// double. The absolute error of hi + lo is below about 2^-70, and below
// 2^-62 relative to log x.
inline DoubleDouble log_double_double(double x) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const LogReduction reduction = reduce_for_log(x);
  const DoubleDouble r = reduction.r;
  const double r2 = r.hi * r.hi;
  // log1p(r) - r.hi, dropping r.lo r^2 (below 2^-77).
  const double log1p_rest = (r.lo - r.hi * r.lo) + (log1p_cubic_and_higher(r.hi, r2) - 0.5 * r2);
  const DoubleDouble big = two_sum(reduction.exponent * log_ln2_hi, log_table[reduction.interval][1]);
  const DoubleDouble with_r = two_sum(big.hi, r.hi);
  const double small =
      ((reduction.exponent * log_ln2_lo + log_table[reduction.interval][2]) + (big.lo + with_r.lo)) + log1p_rest;
  return {with_r.hi, small};
}

// The same as a normalised pair (|lo| <= ulp(hi) / 2) with r - r^2/2 summed
// in double-double from r^2 exact, and r.lo times log1p'(r.hi) = 1 - r.hi +
// r.hi^2: absolute error below about 2^-76 plus 2^-104 |log x|, for pow
// with large |y|. (Its longer chain of dependent operations makes it slower.)
inline DoubleDouble log_double_double_precise(double x) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const LogReduction reduction = reduce_for_log(x);
  const DoubleDouble r = reduction.r;
  const DoubleDouble square = two_product(r.hi, r.hi);
  const double r2 = square.hi;
  const DoubleDouble quadratic = fast_two_sum(r.hi, -0.5 * square.hi); // |r.hi| >= r.hi^2/2
  const double log1p_rest =
      (quadratic.lo + (r.lo + r.lo * (r2 - r.hi) - 0.5 * square.lo)) + log1p_cubic_and_higher(r.hi, r2);
  const DoubleDouble big = two_sum(reduction.exponent * log_ln2_hi, log_table[reduction.interval][1]);
  const DoubleDouble with_r = two_sum(big.hi, quadratic.hi);
  const double small =
      ((reduction.exponent * log_ln2_lo + log_table[reduction.interval][2]) + (big.lo + with_r.lo)) + log1p_rest;
  return fast_two_sum(with_r.hi, small); // |small| <= 2^-24 < |with_r.hi| unless both are 0
}

// r = x - k pi/2 as a pair and k mod 4, for |x| <= 2^20 (so |k| < 2^20 and
// k times a 33-bit part of pi/2 is exact). Cody-Waite with pi/2 in four
// parts (the rest is below 2^-160): x - k part_1 is exact (Sterbenz),
// subtracting k part_2 and k part_3 keeps the exact error of each sum, and
// only k part_4 is rounded. No double in range lies closer than 2^-60.5 to
// a multiple of pi/2, so r keeps at least 2^-70 relative accuracy.
struct ReducedAngle {
  double hi;
  double lo;
  unsigned quadrant;
};

[[noreturn]] inline void throw_outside_reduction_range(const char* function) {
  throw std::domain_error(std::string("revsph::portable::") + function +
                          ": |x| > 2^20 = 1048576 (or infinite), outside the range of the exact reduction by pi/2");
}

inline ReducedAngle reduce_by_half_pi(double x, const char* function) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const double magnitude = absolute(x);
  if (magnitude <= quarter_pi || x != x) return {x, 0.0, 0U};
  if (!(magnitude <= 0x1p20)) throw_outside_reduction_range(function);
  const double k_rounded = (x * two_over_pi + round_to_integer_shifter) - round_to_integer_shifter;
  const auto quadrant = static_cast<unsigned>(static_cast<std::uint64_t>(static_cast<std::int64_t>(k_rounded)) & 3U);
  const double first = x - k_rounded * half_pi_1;
  const DoubleDouble second = two_sum(first, -(k_rounded * half_pi_2));
  const DoubleDouble third = two_sum(second.hi, -(k_rounded * half_pi_3));
  const double rest = (second.lo + third.lo) - k_rounded * half_pi_4;
  const DoubleDouble r = two_sum(third.hi, rest);
  return {r.hi, r.lo, quadrant};
}

// sin(hi + lo) for |hi + lo| <= pi/4 + 2^-30, |lo| <= ulp(hi).
// sin(r) = r - r^3/6 + r^5/5! - ... + r^17/17! (Taylor, truncation below
// 2^-62 relative); r - r^3/6 is summed in double-double, and
// sin(hi + lo) = sin(hi) + lo (1 - hi^2/2) to first order in lo.
inline double sin_kernel(double hi, double lo) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const DoubleDouble square = two_product(hi, hi);
  DoubleDouble cube = two_product(square.hi, hi);
  cube.lo += square.lo * hi;
  DoubleDouble cubic_term = two_product(cube.hi, sin_taylor_3_hi);
  cubic_term.lo += cube.hi * sin_taylor_3_lo + cube.lo * sin_taylor_3_hi;
  const double z = square.hi;
  const double z2 = z * z;
  const double higher_terms =
      z2 * hi *
      (((sin_taylor_5 + z * sin_taylor_7) + z2 * (sin_taylor_9 + z * sin_taylor_11)) +
       (z2 * z2) * ((sin_taylor_13 + z * sin_taylor_15) + z2 * sin_taylor_17));
  const DoubleDouble leading = fast_two_sum(hi, cubic_term.hi);
  const double small = leading.lo + (cubic_term.lo + (higher_terms + (lo - (lo * z) * 0.5)));
  return leading.hi + small;
}

// cos(hi + lo) under the same conditions.
// cos(r) = 1 - r^2/2 + r^4/4! - ... - r^18/18! (Taylor, truncation below
// 2^-67); 1 - r^2/2 + r^4/24 is summed in double-double, and
// cos(hi + lo) = cos(hi) - lo hi (1 - hi^2/6) to first order in lo.
inline double cos_kernel(double hi, double lo) {
  REVSPH_PORTABLE_NO_CONTRACTION
  const DoubleDouble square = two_product(hi, hi);
  const double half_hi = 0.5 * square.hi;
  const double half_lo = 0.5 * square.lo;
  const DoubleDouble leading = fast_two_sum(1.0, -half_hi);
  DoubleDouble fourth_power = two_product(square.hi, square.hi);
  fourth_power.lo += 2.0 * square.hi * square.lo;
  DoubleDouble quartic_term = two_product(fourth_power.hi, cos_taylor_4_hi);
  quartic_term.lo += fourth_power.hi * cos_taylor_4_lo + fourth_power.lo * cos_taylor_4_hi;
  const double z = square.hi;
  const double z2 = z * z;
  const double higher_terms =
      fourth_power.hi * z *
      (((cos_taylor_6 + z * cos_taylor_8) + z2 * (cos_taylor_10 + z * cos_taylor_12)) +
       (z2 * z2) * ((cos_taylor_14 + z * cos_taylor_16) + z2 * cos_taylor_18));
  const DoubleDouble sum = fast_two_sum(leading.hi, quartic_term.hi); // leading.hi >= 0.69 > quartic_term.hi
  const double small =
      sum.lo + ((leading.lo + quartic_term.lo) + ((higher_terms - half_lo) - (hi * lo) * (1.0 + z * sin_taylor_3_hi)));
  return sum.hi + small;
}

} // namespace detail

// e^x.
inline double exp(double x) { return detail::exp_of_double_double(x, 0.0); }

// Natural logarithm: the pair of log_double_double rounded once.
inline double log(double x) {
  REVSPH_PORTABLE_NO_CONTRACTION
  if (!(x > 0.0)) return x == 0.0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  if (x == std::numeric_limits<double>::infinity()) return x;
  const detail::DoubleDouble value = detail::log_double_double(x);
  return value.hi + value.lo;
}

// x^y for x > 0: exp(y log x) with log x as a pair, y log x as a pair (the
// product y * log_hi exact by Dekker's method) and exp of that pair. The
// error of y log x is below about |y| 2^-70 with log_double_double, within
// 2^-60 for |y| <= 2^10; beyond, log_double_double_precise keeps it below
// |y| 2^-76 + |y log x| 2^-104 wherever the result is finite and normal.
inline double pow(double x, double y) {
  REVSPH_PORTABLE_NO_CONTRACTION
  if (y == 0.0 || x == 1.0) return 1.0;
  if (!(x > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == std::numeric_limits<double>::infinity()) return y > 0.0 ? x : 0.0;
  const detail::DoubleDouble log_x =
      detail::absolute(y) <= 0x1p10 ? detail::log_double_double(x) : detail::log_double_double_precise(x);
  const double product = y * log_x.hi;
  // Beyond 2^11 the result is 0 or +inf (and y may be too large to split).
  if (!(detail::absolute(product) <= 0x1p11)) return detail::exp_of_double_double(product, 0.0);
  const detail::DoubleDouble exact_product = detail::two_product(y, log_x.hi);
  // |y log_x.lo| <= 2^-8 |y log_x.hi|: the fast two-sum normalises.
  const detail::DoubleDouble exponent = detail::fast_two_sum(exact_product.hi, exact_product.lo + y * log_x.lo);
  return detail::exp_of_double_double(exponent.hi, exponent.lo);
}

// sin(x) for |x| <= 2^20; throws std::domain_error beyond.
inline double sin(double x) {
  // |sin x - x| < x^3/6 < 2^-54.5 |x|, less than half the gap below x: x is
  // the correctly rounded result (and keeps -0 and subnormals).
  if (detail::absolute(x) < 0x1p-26) return x;
  const detail::ReducedAngle r = detail::reduce_by_half_pi(x, "sin");
  switch (r.quadrant) {
    case 0U: return detail::sin_kernel(r.hi, r.lo);
    case 1U: return detail::cos_kernel(r.hi, r.lo);
    case 2U: return -detail::sin_kernel(r.hi, r.lo);
    default: return -detail::cos_kernel(r.hi, r.lo);
  }
}

// cos(x) for |x| <= 2^20; throws std::domain_error beyond.
inline double cos(double x) {
  const detail::ReducedAngle r = detail::reduce_by_half_pi(x, "cos");
  switch (r.quadrant) {
    case 0U: return detail::cos_kernel(r.hi, r.lo);
    case 1U: return -detail::sin_kernel(r.hi, r.lo);
    case 2U: return -detail::cos_kernel(r.hi, r.lo);
    default: return detail::sin_kernel(r.hi, r.lo);
  }
}

// Cube root. x = 2^(3q + s) m with m in [1, 2), s in {0, 1, 2}; the root g
// of a = 2^s m in [1, 8) by five Halley steps g <- g (g^3 + 2a) / (2g^3 + a)
// from g = 1.5 (cubic convergence: within a few ulps after four), then one
// Newton step with the residual a - g^3 in double-double, which leaves an
// error far below the final rounding of g + correction; the result is 2^q g.
inline double cbrt(double x) {
  REVSPH_PORTABLE_NO_CONTRACTION
  if (x == 0.0 || x != x || detail::absolute(x) == std::numeric_limits<double>::infinity()) return x;
  const bool negative = x < 0.0;
  double magnitude = detail::absolute(x);
  int exponent_adjustment = 0;
  if (magnitude < 0x1p-1022) { // subnormal: 2^54 = (2^18)^3
    magnitude *= 0x1p54;
    exponent_adjustment = -18;
  }
  const std::uint64_t bits = detail::bits_of(magnitude);
  const int e = static_cast<int>(bits >> 52) - 1023;
  const int q = e >= 0 ? e / 3 : -((-e + 2) / 3);
  const int s = e - 3 * q;
  const double a = detail::double_from_bits((bits & 0x000fffffffffffffULL) | (static_cast<std::uint64_t>(1023 + s) << 52));
  double g = 1.5;
  for (int step = 0; step < 5; ++step) {
    const double g3 = g * g * g;
    g = g * (g3 + 2.0 * a) / (2.0 * g3 + a);
  }
  const detail::DoubleDouble square = detail::two_product(g, g);
  detail::DoubleDouble cube = detail::two_product(square.hi, g);
  cube.lo += square.lo * g;
  const double residual = (a - cube.hi) - cube.lo; // a - cube.hi is exact (Sterbenz)
  const double root = g + residual / (3.0 * square.hi);
  const double result = root * detail::power_of_two(q + exponent_adjustment);
  return negative ? -result : result;
}

} // namespace revsph::portable

#undef REVSPH_PORTABLE_NO_CONTRACTION
