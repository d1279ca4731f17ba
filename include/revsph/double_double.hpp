// Double-double numbers (Dekker; Hida, Li & Bailey's QD library): a value
// is high + low, |low| <= ulp(high) / 2, about 106 significant bits, with
// hardware doubles only. Used as the state of the high-precision reference
// trajectory (Width::double_double); only addition, subtraction, negation,
// comparison and halving are needed there, and each is written out here.
// No fused multiply-add: every operation is an exact IEEE sequence, so the
// result does not depend on the machine or on -ffp-contract.
#pragma once

namespace revsph {

struct DoubleDouble {
  double high = 0.0;
  double low = 0.0;

  DoubleDouble() = default;
  DoubleDouble(double value) : high(value), low(0.0) {} // NOLINT: implicit, like a built-in widening
  DoubleDouble(double high_part, double low_part) : high(high_part), low(low_part) {}

  double to_double() const { return high + low; }

  // a + b = s + e exactly (Knuth's two-sum).
  static void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bb = s - a;
    e = (a - (s - bb)) + (b - bb);
  }
  // The same when |a| >= |b| (Dekker's fast two-sum).
  static void quick_two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    e = b - (s - a);
  }

  // The accurate sum of QD's "ieee add": relative error about 2^-104.
  friend DoubleDouble operator+(const DoubleDouble& a, const DoubleDouble& b) {
    double s, e, t, f;
    two_sum(a.high, b.high, s, e);
    two_sum(a.low, b.low, t, f);
    e += t;
    quick_two_sum(s, e, s, e);
    e += f;
    quick_two_sum(s, e, s, e);
    return {s, e};
  }
  friend DoubleDouble operator-(const DoubleDouble& a) { return {-a.high, -a.low}; }
  friend DoubleDouble operator-(const DoubleDouble& a, const DoubleDouble& b) { return a + (-b); }
  DoubleDouble& operator+=(const DoubleDouble& other) { return *this = *this + other; }
  DoubleDouble& operator-=(const DoubleDouble& other) { return *this = *this - other; }
  // Only halving is needed (half the box extent): exact for a power of two.
  friend DoubleDouble operator/(const DoubleDouble& a, double power_of_two) {
    return {a.high / power_of_two, a.low / power_of_two};
  }

  // Normalised values compare by the high part, then the low part.
  friend bool operator<(const DoubleDouble& a, const DoubleDouble& b) {
    return a.high < b.high || (a.high == b.high && a.low < b.low);
  }
  friend bool operator>(const DoubleDouble& a, const DoubleDouble& b) { return b < a; }
  friend bool operator<=(const DoubleDouble& a, const DoubleDouble& b) { return !(b < a); }
  friend bool operator>=(const DoubleDouble& a, const DoubleDouble& b) { return !(a < b); }
  friend bool operator==(const DoubleDouble& a, const DoubleDouble& b) { return a.high == b.high && a.low == b.low; }
  friend bool operator!=(const DoubleDouble& a, const DoubleDouble& b) { return !(a == b); }
};

} // namespace revsph
