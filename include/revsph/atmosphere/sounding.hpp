// An upstream sounding: levels z_k (m, increasing) with the temperature T
// or the potential temperature theta (K), and optionally the wind U (m/s),
// each linear in z between the levels and held at the end values outside
// them. The background it defines is hydrostatic, dp/dz = -rho g, in closed
// form layer by layer (no numerical integration, so the same bits wherever
// it is evaluated with the portable functions of math.hpp):
//   T given:      ln p(z) = ln p_s - (g/R) I(z),     I(z) = int_0^z dz'/T
//   theta given:  pi(z) = pi_s - (g/cp) I(z),        I(z) = int_0^z dz'/theta,
//                 pi = (p/p_ref)^(R/cp) the Exner function, p = p_ref pi^(cp/R), T = theta pi
// with int dz/v over a layer where v = v_k + s (z - z_k) equal to
// ln(1 + s (z - z_k)/v_k) / s (or (z - z_k)/v_k where s = 0), and rho = p/(R T).
#pragma once

#include "revsph/math.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace revsph {

struct Sounding {
  bool enabled = false;
  bool potential = false;           // the second column is theta (else T)
  std::vector<double> height;       // z_k, m, increasing
  std::vector<double> value;        // T_k or theta_k, K
  std::vector<double> wind;         // U_k, m/s; empty without a wind column
  double ground_pressure = 1.0e5;   // p_s at z = 0, Pa
  // Set by prepare(): the gas and gravity the profile is built for.
  double gravity = 9.81;            // |g|, m/s^2
  double gas_constant = 287.05;     // R, J/(kg K)
  double specific_heat = 1004.675;  // cp = gamma R / (gamma - 1), J/(kg K)
  double reference_pressure = 1.0e5; // p_ref of theta, Pa

  bool has_wind() const { return !wind.empty(); }

  // The constants and the integrals at the levels; call once the table and
  // constants are read.
  void prepare(double g, double gas, double gamma, double reference) {
    gravity = g;
    gas_constant = gas;
    specific_heat = gamma * gas / (gamma - 1.0);
    reference_pressure = reference;
    integral_.assign(height.size(), 0.0);
    for (std::size_t k = 1; k < height.size(); ++k) integral_[k] = integral_[k - 1] + segment(k - 1, height[k]);
    ground_integral_ = 0.0;
    ground_integral_ = integral_to(0.0);
    ground_exner_ = potential ? math::power(ground_pressure / reference_pressure, gas_constant / specific_heat) : 1.0;
  }

  double value_at(double z) const { return interpolate(value, z); }
  double wind_at(double z) const { return has_wind() ? interpolate(wind, z) : 0.0; }
  // Exner function (theta table): pi_s - (g/cp) I(z); may reach 0 high up
  // (the parser refuses a sounding where it does inside the box).
  double exner(double z) const { return ground_exner_ - gravity / specific_heat * integral_to(z); }
  double pressure(double z) const {
    if (potential) return reference_pressure * math::power(exner(z), specific_heat / gas_constant);
    return ground_pressure * math::exponential(-gravity / gas_constant * integral_to(z));
  }
  double temperature(double z) const { return potential ? value_at(z) * exner(z) : value_at(z); }
  double density(double z) const {
    if (!potential) return pressure(z) / (gas_constant * value_at(z));
    // pressure(z) / (R temperature(z)), the Exner function evaluated once.
    const double pi = exner(z);
    return reference_pressure * math::power(pi, specific_heat / gas_constant) / (gas_constant * (value_at(z) * pi));
  }
  // N^2 = g d ln(theta)/dz, 1/s^2: from theta's slope, or from T's as
  // (g/T)(dT/dz + g/cp).
  double buoyancy_frequency_squared(double z) const {
    const double slope = slope_at(z);
    if (potential) return gravity * slope / value_at(z);
    return gravity / value_at(z) * (slope + gravity / specific_heat);
  }

  // The highest T at the ends of [lower, upper] (m) and the levels between:
  // the highest T over it for a T table. With a theta table T = theta pi can
  // peak inside a layer whose theta rises faster than g/(cp pi), about
  // 10 K/km (a strong inversion), which this does not see.
  double highest_temperature(double lower, double upper) const {
    double highest = std::max(temperature(lower), temperature(upper));
    for (double z : height) {
      if (z > lower && z < upper) highest = std::max(highest, temperature(z));
    }
    return highest;
  }

private:
  std::vector<double> integral_; // int_{z_0}^{z_k} dz / v
  double ground_integral_ = 0.0; // the same to z = 0
  double ground_exner_ = 1.0;

  // The layer k with z_k <= z < z_{k+1}, clamped to the first and last.
  std::size_t layer(double z) const {
    const auto upper = std::upper_bound(height.begin(), height.end(), z);
    const std::size_t k = static_cast<std::size_t>(upper - height.begin());
    return std::clamp<std::size_t>(k == 0 ? 0 : k - 1, 0, height.size() - 2);
  }
  double interpolate(const std::vector<double>& column, double z) const {
    if (z <= height.front()) return column.front();
    if (z >= height.back()) return column.back();
    const std::size_t k = layer(z);
    const double t = (z - height[k]) / (height[k + 1] - height[k]);
    return column[k] + t * (column[k + 1] - column[k]);
  }
  // dv/dz at z (0 outside the levels).
  double slope_at(double z) const {
    if (z < height.front() || z > height.back()) return 0.0;
    const std::size_t k = layer(z);
    return (value[k + 1] - value[k]) / (height[k + 1] - height[k]);
  }
  // int_{z_k}^{z} dz'/v inside layer k (z in [z_k, z_{k+1}]).
  double segment(std::size_t k, double z) const {
    const double dz = z - height[k];
    const double slope = (value[k + 1] - value[k]) / (height[k + 1] - height[k]);
    if (slope == 0.0) return dz / value[k];
    const double x = slope * dz / value[k];
    // ln(1 + x) without the cancellation of ln near 1 (Goldberg's form).
    const double u = 1.0 + x;
    const double log1p = u == 1.0 ? x : math::logarithm(u) * x / (u - 1.0);
    return log1p / slope;
  }
  // int_0^z dz'/v, the ends extended with the end values.
  double integral_to(double z) const {
    double from_first;
    if (z <= height.front()) from_first = (z - height.front()) / value.front();
    else if (z >= height.back()) from_first = integral_.back() + (z - height.back()) / value.back();
    else {
      const std::size_t k = layer(z);
      from_first = integral_[k] + segment(k, z);
    }
    return from_first - ground_integral_;
  }
};

// The background flow U along x: one speed, or U(z) from a sounding's wind.
struct BackgroundFlow {
  double uniform = 0.0;                    // m/s, without a profile
  std::shared_ptr<const Sounding> profile; // U(z) from its wind column
  double fraction = 1.0;                   // of U the gas is at (below 1 while a ramped start runs)

  bool active() const { return profile != nullptr || uniform != 0.0; }
  double at(double z) const { return (profile ? profile->wind_at(z) : uniform) * fraction; }
  // U at slot a's height (the height is not computed for a uniform flow).
  template <int Dim, class State>
  double at_particle(const State& state, std::size_t a) const {
    return (profile ? profile->wind_at(state.real_coordinate(a, Dim - 1)) : uniform) * fraction;
  }
  // The same flow at a fraction of its speed.
  BackgroundFlow at_fraction(double part) const {
    BackgroundFlow scaled = *this;
    scaled.fraction = part;
    return scaled;
  }
};

// The lines `info` prints for a sounding over the gas [0, top] (m).
inline std::string describe_sounding(const Sounding& sounding, double top) {
  double lowest_n2 = 1e300, highest_n2 = -1e300, lowest_t = 1e300, highest_t = 0, lowest_u = 1e300, highest_u = -1e300;
  constexpr int samples = 2048;
  std::vector<double> heights;
  for (int i = 0; i <= samples; ++i) heights.push_back(top * i / samples);
  for (double z : sounding.height) {
    if (z > 0 && z < top) heights.push_back(z);
  }
  for (double z : heights) {
    const double n2 = sounding.buoyancy_frequency_squared(z), t = sounding.temperature(z), u = sounding.wind_at(z);
    lowest_n2 = std::min(lowest_n2, n2);
    highest_n2 = std::max(highest_n2, n2);
    lowest_t = std::min(lowest_t, t);
    highest_t = std::max(highest_t, t);
    lowest_u = std::min(lowest_u, u);
    highest_u = std::max(highest_u, u);
  }
  auto signed_root = [](double n2) { return n2 < 0 ? -std::sqrt(-n2) : std::sqrt(n2); };
  std::ostringstream text;
  text << "sounding: " << sounding.height.size() << " levels of " << (sounding.potential ? "theta" : "T")
       << (sounding.has_wind() ? " and U" : "") << ", linear between them; hydrostatic from p = " << sounding.ground_pressure
       << " Pa at z = 0 to " << sounding.pressure(top) << " Pa at the lid (" << top << " m); T " << lowest_t << " to "
       << highest_t << " K, N " << signed_root(lowest_n2) << " to " << signed_root(highest_n2) << " 1/s";
  if (sounding.has_wind()) text << ", U " << lowest_u << " to " << highest_u << " m/s";
  return text.str();
}

} // namespace revsph
