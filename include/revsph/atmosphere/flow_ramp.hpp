// How the background flow starts. Impulsive (ramp time 0): every gas
// particle has U(z) from t = 0. Ramped over T: the gas starts at rest and a
// body force U(z) s'(t) along x brings it to U(z), with
//   s(t) = sin^2(pi t / 2T) for 0 <= t <= T, 1 after, 0 before,
// whose rate s'(t) = (pi / 2T) sin(pi t / T) is continuous and vanishes at
// both ends. The walls under the terrain move U S(t), S(t) the integral of s
// from 0: T/2 less than the impulsive start's U t once the ramp is over.
// Every value is a function of the time index alone (t = n dt), so a
// reversed run meets the same forces and wall positions on its way back.
// The force does work on the gas: the total energy grows by the flow's
// kinetic energy during the ramp.
#pragma once

#include "revsph/math.hpp"

#include <numbers>

namespace revsph {

struct FlowRamp {
  double time = 0.0; // T, s; 0 for the impulsive start

  bool active() const { return time > 0.0; }
  // s(t): the fraction of U the gas has been driven to.
  double fraction(double t) const {
    if (!active() || t >= time) return 1.0;
    if (t <= 0.0) return 0.0;
    const double sine = math::sine(0.5 * std::numbers::pi * t / time);
    return sine * sine;
  }
  // s'(t), 1/s: the body force per unit mass is U(z) times this.
  double rate(double t) const {
    if (!active() || t <= 0.0 || t >= time) return 0.0;
    return 0.5 * std::numbers::pi / time * math::sine(std::numbers::pi * t / time);
  }
  // S(t) = integral of s from 0 to t, s: the walls have moved U S(t).
  double distance_time(double t) const {
    if (!active()) return t;
    if (t <= 0.0) return 0.0;
    if (t >= time) return t - 0.5 * time;
    return 0.5 * t - 0.5 * time / std::numbers::pi * math::sine(std::numbers::pi * t / time);
  }
};

} // namespace revsph
