#include "revsph/integrator.hpp"
#include "revsph/math.hpp"

#include <cmath>

namespace revsph {

int integrator_order(IntegratorType type) {
  switch (type) {
  case IntegratorType::leapfrog: return 2;
  case IntegratorType::yoshida4: return 4;
  case IntegratorType::kahan_li6: return 6;
  }
  return 0;
}

std::vector<double> substeps(IntegratorType type) {
  switch (type) {
  case IntegratorType::leapfrog: return {1.0};
  case IntegratorType::yoshida4: {
    const double cube_root = math::cube_root(2.0);
    const double outer = 1.0 / (2.0 - cube_root);
    return {outer, -cube_root * outer, outer};
  }
  case IntegratorType::kahan_li6: {
    // Kahan & Li (1997) s9odr6a.
    const double g[5] = {0.39216144400731413928, 0.33259913678935943860, -0.70624617255763935981,
                         0.082213596293550800230, 0.79854399093482996340};
    return {g[0], g[1], g[2], g[3], g[4], g[3], g[2], g[1], g[0]};
  }
  }
  return {1.0};
}

double stable_courant(IntegratorType type) {
  switch (type) {
  case IntegratorType::leapfrog: return 0.5;  // first failures at 0.6 (perturbed_box), 0.7 (dam break)
  case IntegratorType::yoshida4: return 0.4;  // first failures at 0.5 in both
  case IntegratorType::kahan_li6: return 0.7; // first failures at 0.8 (perturbed_box), 0.9 (dam break)
  }
  return 0.5;
}

std::vector<double> kick_scales(IntegratorType type) {
  const std::vector<double> gamma = substeps(type);
  std::vector<double> kicks;
  kicks.push_back(gamma.front() / 2.0);
  for (std::size_t i = 1; i < gamma.size(); ++i) kicks.push_back((gamma[i - 1] + gamma[i]) / 2.0);
  kicks.push_back(gamma.back() / 2.0);
  return kicks;
}

} // namespace revsph
