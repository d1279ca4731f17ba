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

// The lattice sites of the box: per axis the site coordinates and whether
// each lies in the wall band outside the box.
struct SiteGrid {
  std::array<std::vector<double>, 3> sites;
  std::array<std::vector<bool>, 3> outside;
  std::array<std::size_t, 3> count{1, 1, 1};

  std::size_t total() const { return count[0] * count[1] * count[2]; }
};

SiteGrid site_grid(const Scene& scene) {
  SiteGrid grid;
  for (int axis = 0; axis < scene.dimension; ++axis) {
    grid.sites[axis] = axis_sites(scene.size[axis], scene.spacing, !scene.periodic[axis], scene.wall_layers, grid.outside[axis]);
    grid.count[axis] = grid.sites[axis].size();
  }
  return grid;
}

// Room for every site at once: no regrowth copies, and the pages of sites
// that hold no particle are never touched.
void reserve_sites(const Scene& scene, std::size_t total, InitialParticles& result) {
  const bool moving = scene.initial_velocity != InitialVelocity::rest;
  for (int axis = 0; axis < scene.dimension; ++axis) {
    result.position[axis].reserve(total);
    if (moving) result.velocity[axis].reserve(total);
  }
  result.mass.reserve(total);
  result.kind.reserve(total);
  if (scene.stratified()) result.entropy.reserve(total);
  if (scene.hydrostatic) result.hydrostatic_pressure.reserve(total);
}

// Over terrain the column is squeezed between the ground h(x) and the lid:
// z -> z + h(x)(1 - z/D); the ground's wall layers follow h(x). Moves x,
// tells whether the site is under the ground, returns the squeeze of the
// column's volume (1 without terrain).
double follow_terrain(const Scene& scene, Vector3& x, bool& under_ground) {
  under_ground = false;
  if (!scene.terrain.enabled) return 1.0;
  const int up = scene.dimension - 1;
  const double depth = scene.size[up];
  const double h = scene.terrain.elevation(x[0]);
  under_ground = x[up] < 0;
  if (under_ground) {
    x[up] += h;
  } else if (x[up] < depth) {
    x[up] += h * (1.0 - x[up] / depth);
    return 1.0 - h / depth;
  }
  return 1.0;
}

// The starting velocity of a fluid particle at x (random draws from
// `random`, in the order the sites are visited).
Vector3 initial_velocity(const Scene& scene, const Vector3& x, std::mt19937_64& random,
                         std::uniform_real_distribution<double>& unit) {
  Vector3 v{0, 0, 0};
  if (scene.initial_velocity == InitialVelocity::uniform) v = scene.uniform_velocity;
  if (scene.initial_velocity == InitialVelocity::random) {
    for (int axis = 0; axis < scene.dimension; ++axis) v[axis] = scene.velocity_amplitude * unit(random);
  }
  if (scene.initial_velocity == InitialVelocity::taylor_green) {
    const double kx = 2.0 * math::pi / scene.size[0];
    const double ky = 2.0 * math::pi / scene.size[1];
    v[0] = scene.velocity_amplitude * math::sine(kx * x[0]) * math::cosine(ky * x[1]);
    v[1] = -scene.velocity_amplitude * math::cosine(kx * x[0]) * math::sine(ky * x[1]);
  }
  // A standing sound wave at its velocity maximum: density starts uniform,
  // so the wave is the single mode u = A sin(kx) cos(omega t).
  if (scene.initial_velocity == InitialVelocity::sound_wave) {
    v[0] = scene.velocity_amplitude * math::sine(2.0 * math::pi / scene.size[0] * x[0]);
  }
  return v;
}

// What every particle of the scene shares: the site volume, the uniform
// mass and the margin beside a block where walls take its pressure.
struct SiteConstants {
  double volume = 1.0;
  double mass = 0;
  double margin = 0;
};

void append_particle(const Scene& scene, const SiteConstants& constants, const Vector3& x, const Vector3& v, bool is_wall,
                     bool under_ground, double squeeze, InitialParticles& result) {
  const int dim = scene.dimension;
  for (int axis = 0; axis < dim; ++axis) {
    result.position[axis].push_back(x[axis]);
    if (scene.initial_velocity != InitialVelocity::rest) result.velocity[axis].push_back(v[axis]);
  }
  if (scene.stratified()) {
    const double z = x[dim - 1];
    const double rho = scene.atmosphere_density(z);
    result.mass.push_back(rho * constants.volume * squeeze);
    result.entropy.push_back(scene.atmosphere_pressure(z) / math::power(rho, scene.eos.gamma));
  } else {
    result.mass.push_back(constants.mass);
  }
  result.kind.push_back(is_wall ? Kind::wall : Kind::fluid);
  if (scene.terrain.enabled) result.conveyed.push_back(under_ground);
  if (scene.hydrostatic) result.hydrostatic_pressure.push_back(hydrostatic_pressure(scene, x, constants.margin));
}

} // namespace

InitialParticles generate_particles(const Scene& scene, const SiteFilter& keep) {
  const int dim = scene.dimension;
  InitialParticles result;
  const SiteGrid grid = site_grid(scene);
  SiteConstants constants;
  for (int axis = 0; axis < dim; ++axis) constants.volume *= scene.spacing;
  constants.mass = scene.density * constants.volume;
  constants.margin = (scene.wall_layers + 1) * scene.spacing;

  std::mt19937_64 random(scene.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::size_t total = grid.total();
  if (!keep) reserve_sites(scene, total, result);
  for (std::size_t linear = 0; linear < total; ++linear) {
    std::size_t rest = linear;
    Vector3 x{0, 0, 0};
    bool is_wall = false;
    for (int axis = 0; axis < dim; ++axis) {
      const std::size_t index = rest % grid.count[axis];
      rest /= grid.count[axis];
      x[axis] = grid.sites[axis][index];
      is_wall |= grid.outside[axis][index];
    }
    bool under_ground = false;
    const double squeeze = follow_terrain(scene, x, under_ground);
    bool is_fluid = false;
    if (!is_wall) {
      for (const auto& block : scene.fluid) is_fluid |= inside_block(x, block, dim);
      if (!is_fluid) continue;
      if (scene.jitter > 0) {
        for (int axis = 0; axis < dim; ++axis) x[axis] += scene.jitter * scene.spacing * unit(random);
      }
    }
    const Vector3 v = is_fluid ? initial_velocity(scene, x, random, unit) : Vector3{0, 0, 0};
    const std::size_t id = result.generated++;
    if (keep && !keep(x, scene.terrain.enabled && under_ground)) continue;
    append_particle(scene, constants, x, v, is_wall, under_ground, squeeze, result);
    if (keep) result.id.push_back(static_cast<std::uint32_t>(id)); // without a filter the id is the index
  }
  return result;
}

} // namespace revsph
