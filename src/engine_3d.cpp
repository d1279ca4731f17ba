// The 3D steppers, one translation unit per dimension so the two compile
// in parallel.
#include "make_simulation.hpp"

namespace revsph {

std::unique_ptr<Engine> make_engine_3d(const Scene& scene, const LatticeChoice& lattice, EngineStart start) {
  return make_simulation<3>(scene, lattice, start);
}

} // namespace revsph
