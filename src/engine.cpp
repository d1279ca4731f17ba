#include "revsph/engine.hpp"

#include <algorithm>
#include <cmath>

namespace revsph {

std::unique_ptr<Engine> make_engine_2d(const Scene& scene, const LatticeChoice& lattice, EngineStart start);
std::unique_ptr<Engine> make_engine_3d(const Scene& scene, const LatticeChoice& lattice, EngineStart start);

std::unique_ptr<Engine> make_engine(const Scene& scene, EngineStart start) {
  const Vector3 lower = scene.box_lower();
  const Vector3 upper = scene.box_upper();
  double extent = 0;
  for (int axis = 0; axis < scene.dimension; ++axis) extent = std::max(extent, upper[axis] - lower[axis]);
  LatticeChoice lattice;
  try {
    lattice = choose_lattice(scene.lattice, extent, scene.min_particle_mass(), scene.max_particle_mass());
  } catch (const std::invalid_argument& error) {
    throw InputError(scene.source_path + ": lattice.width: " + error.what());
  }
  return scene.dimension == 2 ? make_engine_2d(scene, lattice, start) : make_engine_3d(scene, lattice, start);
}

} // namespace revsph
