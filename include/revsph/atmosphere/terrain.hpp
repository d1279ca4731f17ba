// Mountain, background flow, sponge and lateral zones of the stratified-flow scenes
// (T-REX baseline, Doyle et al. 2011).
#pragma once

#include "revsph/math.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

// The ground h(x) on a periodic x axis of length `period`, one of
//   agnesi    h_m a^2 / (d^2 + a^2)                    (Witch of Agnesi)
//   gaussian  h_m exp(-(d/a)^2)
//   ripples   h_m exp(-(d/a)^2) cos^2(pi d / lambda)   (small ripples on a broad hill)
//   table     linear interpolation between [x, h] points spanning [0, period]
// with d the distance from x to the nearest image of the crest (the kink of
// the Agnesi ridge half a period away has slope ~1e-6 for the T-REX
// mountain in a 400 km channel).
enum class TerrainShape { agnesi, gaussian, ripples, table };

struct Terrain {
  bool enabled = false;
  TerrainShape shape = TerrainShape::agnesi;
  double height = 0.0;            // h_m, m (table: its highest point)
  double half_width = 0.0;        // a, m (table: the scale of the picture's window)
  double crest = 0.0;             // x of the crest, m (table: the window's centre)
  double period = 0.0;            // m, the x extent of the domain
  double ripple_wavelength = 0.0; // lambda, m (ripples)
  std::vector<double> table_x, table_h; // table: x from 0 to period, increasing; h(0) = h(period)

  double distance_to_crest(double x) const {
    double d = std::fmod(x - crest, period);
    if (d > 0.5 * period) d -= period;
    if (d < -0.5 * period) d += period;
    return d;
  }
  double elevation(double x) const {
    if (!enabled) return 0.0;
    switch (shape) {
    case TerrainShape::agnesi: {
      const double d = distance_to_crest(x);
      return height * half_width * half_width / (d * d + half_width * half_width);
    }
    case TerrainShape::gaussian: {
      const double r = distance_to_crest(x) / half_width;
      return height * math::exponential(-r * r);
    }
    case TerrainShape::ripples: {
      const double d = distance_to_crest(x);
      const double r = d / half_width;
      const double c = math::cosine(math::pi * d / ripple_wavelength);
      return height * math::exponential(-r * r) * c * c;
    }
    case TerrainShape::table: return table_elevation(x);
    }
    return 0.0;
  }

private:
  double table_elevation(double x) const {
    double at = std::fmod(x, period);
    if (at < 0) at += period;
    const auto upper = std::upper_bound(table_x.begin(), table_x.end(), at);
    if (upper == table_x.begin()) return table_h.front();
    if (upper == table_x.end()) return table_h.back();
    const std::size_t i = static_cast<std::size_t>(upper - table_x.begin());
    const double t = (at - table_x[i - 1]) / (table_x[i] - table_x[i - 1]);
    return table_h[i - 1] + t * (table_h[i] - table_h[i - 1]);
  }
};

// The steepest slope |dh/dx| of the ground: differences over 65536 equal
// steps of the channel.
inline double steepest_slope(const Terrain& terrain) {
  constexpr int samples = 65536;
  const double step = terrain.period / samples;
  double steepest = 0.0;
  double previous = terrain.elevation(0.0);
  for (int i = 1; i <= samples; ++i) {
    const double here = terrain.elevation(i * step);
    steepest = std::max(steepest, std::fabs(here - previous) / step);
    previous = here;
  }
  return steepest;
}

// The line `info` prints for the ground: its shape, highest point and
// steepest slope.
inline std::string describe_terrain(const Terrain& terrain, const std::string& shape_name) {
  std::ostringstream text;
  text << "terrain: " << shape_name << ", highest point " << terrain.height << " m, steepest slope " << steepest_slope(terrain);
  return text.str();
}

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
