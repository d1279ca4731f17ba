#include "revsph/setup.hpp"
#include "revsph/math.hpp"

#include <cmath>
#include <random>

namespace revsph {

namespace {

// Coordinates of lattice sites along one axis: interior sites at the
// centres of n equal intervals of [0, size]; on a walled axis, `layers`
// more sites beyond each end, one spacing apart.
std::vector<double> axis_sites(double size, double spacing, bool walled, int layers, std::vector<bool>& outside) {
  const long long n = std::max(1LL, std::llround(size / spacing));
  const double step = size / static_cast<double>(n);
  std::vector<double> sites;
  outside.clear();
  if (walled) {
    for (int k = layers - 1; k >= 0; --k) {
      sites.push_back(-(k + 0.5) * step);
      outside.push_back(true);
    }
  }
  for (long long i = 0; i < n; ++i) {
    sites.push_back((static_cast<double>(i) + 0.5) * step);
    outside.push_back(false);
  }
  if (walled) {
    for (int k = 0; k < layers; ++k) {
      sites.push_back(size + (k + 0.5) * step);
      outside.push_back(true);
    }
  }
  return sites;
}

bool inside_block(const Vector3& x, const FluidBlock& block, int dim) {
  for (int axis = 0; axis < dim; ++axis) {
    if (x[axis] < block.lower[axis] || x[axis] >= block.upper[axis]) return false;
  }
  return true;
}

// Hydrostatic pressure under the free surface of the block above x, gravity
// along the last axis. Wall sites beside a block take the pressure of the
// fluid next to them.
double hydrostatic_pressure(const Scene& scene, const Vector3& x, double margin) {
  const int dim = scene.dimension;
  const int up = dim - 1;
  const double g = -scene.gravity[up];
  double pressure = 0.0;
  for (const auto& block : scene.fluid) {
    bool beside = true;
    for (int axis = 0; axis < up; ++axis) {
      if (x[axis] < block.lower[axis] - margin || x[axis] > block.upper[axis] + margin) beside = false;
    }
    if (beside && x[up] < block.upper[up]) {
      pressure = std::max(pressure, scene.density * g * (block.upper[up] - x[up]));
    }
  }
  return pressure;
}

} // namespace

InitialParticles generate_particles(const Scene& scene) {
  const int dim = scene.dimension;
  InitialParticles result;
  std::array<std::vector<double>, 3> sites;
  std::array<std::vector<bool>, 3> outside;
  for (int axis = 0; axis < dim; ++axis) {
    sites[axis] = axis_sites(scene.size[axis], scene.spacing, !scene.periodic[axis], scene.wall_layers, outside[axis]);
  }
  double volume = 1.0;
  for (int axis = 0; axis < dim; ++axis) volume *= scene.spacing;
  const double mass = scene.density * volume;

  std::mt19937_64 random(scene.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double margin = (scene.wall_layers + 1) * scene.spacing;

  std::array<std::size_t, 3> index{0, 0, 0};
  std::array<std::size_t, 3> count{1, 1, 1};
  for (int axis = 0; axis < dim; ++axis) count[axis] = sites[axis].size();
  const std::size_t total = count[0] * count[1] * count[2];
  const bool moving = scene.initial_velocity != InitialVelocity::rest;
  // Room for every site at once: no regrowth copies, and the pages of sites
  // that hold no particle are never touched.
  for (int axis = 0; axis < dim; ++axis) {
    result.position[axis].reserve(total);
    if (moving) result.velocity[axis].reserve(total);
  }
  result.mass.reserve(total);
  result.kind.reserve(total);
  if (scene.isothermal_atmosphere) result.entropy.reserve(total);
  if (scene.hydrostatic) result.hydrostatic_pressure.reserve(total);
  for (std::size_t linear = 0; linear < total; ++linear) {
    std::size_t rest = linear;
    for (int axis = 0; axis < dim; ++axis) {
      index[axis] = rest % count[axis];
      rest /= count[axis];
    }
    Vector3 x{0, 0, 0};
    bool is_wall = false;
    for (int axis = 0; axis < dim; ++axis) {
      x[axis] = sites[axis][index[axis]];
      is_wall |= outside[axis][index[axis]];
    }
    // Over terrain the column is squeezed between the ground h(x) and the
    // lid: z -> z + h(x)(1 - z/D); the ground's wall layers follow h(x).
    double squeeze = 1.0;
    bool under_ground = false;
    if (scene.terrain.enabled) {
      const int up = dim - 1;
      const double depth = scene.size[up];
      const double h = scene.terrain.elevation(x[0]);
      under_ground = x[up] < 0;
      if (under_ground) x[up] += h;
      else if (x[up] < depth) {
        x[up] += h * (1.0 - x[up] / depth);
        squeeze = 1.0 - h / depth;
      }
    }
    bool is_fluid = false;
    if (!is_wall) {
      for (const auto& block : scene.fluid) is_fluid |= inside_block(x, block, dim);
      if (!is_fluid) continue;
      if (scene.jitter > 0) {
        for (int axis = 0; axis < dim; ++axis) x[axis] += scene.jitter * scene.spacing * unit(random);
      }
    }
    Vector3 v{0, 0, 0};
    if (is_fluid) {
      if (scene.initial_velocity == InitialVelocity::uniform) v = scene.uniform_velocity;
      if (scene.initial_velocity == InitialVelocity::random) {
        for (int axis = 0; axis < dim; ++axis) v[axis] = scene.velocity_amplitude * unit(random);
      }
      if (scene.initial_velocity == InitialVelocity::taylor_green) {
        const double kx = 2.0 * math::pi / scene.size[0];
        const double ky = 2.0 * math::pi / scene.size[1];
        v[0] = scene.velocity_amplitude * std::sin(kx * x[0]) * std::cos(ky * x[1]);
        v[1] = -scene.velocity_amplitude * std::cos(kx * x[0]) * std::sin(ky * x[1]);
      }
      // A standing sound wave at its velocity maximum: density starts
      // uniform, so the wave is the single mode u = A sin(kx) cos(omega t).
      if (scene.initial_velocity == InitialVelocity::sound_wave) {
        v[0] = scene.velocity_amplitude * std::sin(2.0 * math::pi / scene.size[0] * x[0]);
      }
    }
    for (int axis = 0; axis < dim; ++axis) {
      result.position[axis].push_back(x[axis]);
      if (moving) result.velocity[axis].push_back(v[axis]);
    }
    if (scene.isothermal_atmosphere) {
      const double z = x[dim - 1];
      const double rho = scene.atmosphere_density(z);
      result.mass.push_back(rho * volume * squeeze);
      result.entropy.push_back(scene.atmosphere_pressure(z) / std::pow(rho, scene.eos.gamma));
    } else {
      result.mass.push_back(mass);
    }
    result.kind.push_back(is_wall ? Kind::wall : Kind::fluid);
    if (scene.terrain.enabled) result.conveyed.push_back(under_ground);
    if (scene.hydrostatic) result.hydrostatic_pressure.push_back(hydrostatic_pressure(scene, x, margin));
  }
  return result;
}

} // namespace revsph
