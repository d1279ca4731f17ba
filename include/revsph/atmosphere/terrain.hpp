// Mountain, background flow, sponge and lateral zones of the stratified-flow scenes
// (T-REX baseline, Doyle et al. 2011).
#pragma once

#include "revsph/math.hpp"

#include <algorithm>
#include <cmath>

namespace revsph {

// Witch of Agnesi h(x) = h_m a^2 / (x^2 + a^2) around `crest`, on a
// periodic x axis of length `period`: x is the distance to the nearest
// image of the crest (the kink half a period away has slope ~1e-6 for the
// T-REX mountain in a 400 km channel).
struct Terrain {
  bool enabled = false;
  double height = 0.0;     // h_m, m
  double half_width = 0.0; // a, m
  double crest = 0.0;      // x of the crest, m
  double period = 0.0;     // m, the x extent of the domain

  double distance_to_crest(double x) const {
    double d = std::fmod(x - crest, period);
    if (d > 0.5 * period) d -= period;
    if (d < -0.5 * period) d += period;
    return d;
  }
  double elevation(double x) const {
    if (!enabled) return 0.0;
    const double d = distance_to_crest(x);
    return height * half_width * half_width / (d * d + half_width * half_width);
  }
};

// Rayleigh damping under the lid, tau(z) = rate sin^2(pi/2 (z - z_b)/(z_t - z_b))
// for z_b <= z <= z_t, acting on u - U and w (Durran & Klemp 1983).
// Reversible by default: the bits each damping step removes are kept in
// per-particle information buffers (reversible_damping.hpp); with
// `reversible = false` they are discarded and the scene is not reversible.
struct Sponge {
  bool enabled = false;
  bool reversible = true;
  double bottom = 0.0; // z_b, m
  double top = 0.0;    // z_t, m (the lid)
  double rate = 0.0;   // alpha, 1/s

  double damping_rate(double z) const {
    if (!enabled || z <= bottom) return 0.0;
    const double s = math::sine(0.5 * math::pi * std::min(1.0, (z - bottom) / (top - bottom)));
    return rate * s * s;
  }
};

// Relaxation zones at both ends of the periodic channel, tau(x) =
// rate sin^2(pi/2 (w - d)/w) for d < w, d the distance to the nearer end
// of [0, length) and w the zone's width, acting on u - U and w like the
// sponge. The two ends meet across the periodic boundary, so the zones form
// one band of width 2w where the outflow wraps into the inflow: there the
// start-up transient and the lee wave train are relaxed toward the
// undisturbed flow instead of re-entering upstream. Reversible unless
// `reversible = false`, by the same buffers as the sponge.
struct LateralZones {
  bool enabled = false;
  bool reversible = true;
  double width = 0.0;  // w, m, at each end
  double rate = 0.0;   // 1/s at the channel's ends
  double length = 0.0; // m, the periodic x extent

  double distance_to_end(double x) const { return std::min(x, length - x); }
  double damping_rate(double x) const {
    if (!enabled) return 0.0;
    const double d = distance_to_end(x);
    if (d >= width) return 0.0;
    const double s = math::sine(0.5 * math::pi * std::max(0.0, (width - d) / width));
    return rate * s * s;
  }
};

} // namespace revsph
