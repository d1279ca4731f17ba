// Instantiates the 3D stepper for every number type; split by dimension so
// the two compile in parallel.
#include "revsph/simulation.hpp"

namespace revsph {

std::unique_ptr<Engine> make_engine_3d(const Scene& scene, const LatticeChoice& lattice) {
  switch (lattice.width) {
  case Width::int32: return std::make_unique<Simulation<3, std::int32_t>>(scene, lattice);
  case Width::int64: return std::make_unique<Simulation<3, std::int64_t>>(scene, lattice);
  case Width::int128: return std::make_unique<Simulation<3, int128>>(scene, lattice);
  case Width::checked128: return std::make_unique<Simulation<3, checked_int128>>(scene, lattice);
  case Width::float64: return std::make_unique<Simulation<3, double>>(scene, lattice);
  }
  return nullptr;
}

} // namespace revsph
