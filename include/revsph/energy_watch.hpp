// Energy blow-up detection. The scenes' dynamics conserve total energy up to
// the integrator's error, so a relative change well above that error means
// the time step is past the stability edge: the run is stopped before the
// blow-up reaches NaN, an overflow or a particle leaving the box. Read-only:
// it never changes the state, only whether the run goes on. A scene with a
// dissipative term by design (the pair viscosity) loses energy on purpose:
// there only a rise above E0 counts.
#pragma once

#include "revsph/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace revsph {

struct EnergyWatch {
  double tolerance = 1e-2;  // relative change that stops the run; 0: never
  long long every = 10;     // steps between checks
  double reference = std::numeric_limits<double>::quiet_NaN(); // J, E0
  double scale = 0;         // J, what the change is relative to
  double largest = 0;       // largest relative change seen at a check
  long long last_good = 0;  // steps_done at the last check within tolerance
  bool dissipative = false; // count only rises of the energy

  bool enabled() const { return tolerance > 0; }
  // E0 and the scale: the sum of the magnitudes of E0's parts (so parts of
  // opposite sign cannot cancel it), at least `floor`, so a scene that
  // starts with almost no energy does not trip on rounding.
  void start(const EnergyReport& report, double floor, long long steps_done) {
    reference = report.total();
    scale = std::max(std::fabs(report.kinetic) + std::fabs(report.internal) + std::fabs(report.gravitational) +
                         std::fabs(report.wall) + std::fabs(report.background),
                     floor);
    largest = 0;
    last_good = steps_done;
  }
  // Continues a run from a restart state: E0 and the scale from its start.
  void resume(double run_reference, double run_scale, long long steps_done) {
    reference = run_reference;
    scale = run_scale;
    largest = 0;
    last_good = steps_done;
  }
  bool due(long long steps_done) const { return enabled() && every > 0 && steps_done % every == 0; }
  // |E - E0| / scale (dissipative: max(E - E0, 0) / scale), remembered
  // when it is the largest so far.
  double change(double total) {
    const double rise = dissipative ? std::max(total - reference, 0.0) : std::fabs(total - reference);
    const double relative = std::isnan(total) ? total : rise / scale;
    if (!(relative <= largest)) largest = relative; // NaN sticks
    return relative;
  }
  // NaN (a non-finite energy) counts as exceeded.
  bool exceeded(double relative) const { return !(relative <= tolerance); }
  std::string cause(double relative) const {
    std::ostringstream text;
    text.precision(3);
    text << "energy blow-up: relative energy change " << relative << " exceeds tolerance " << tolerance;
    return text.str();
  }
};

} // namespace revsph
