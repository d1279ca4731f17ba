// The stepper for dimension Dim with the number type the lattice chose: the
// one place where the runtime width becomes a template argument.
#pragma once

#include "revsph/simulation.hpp"

#include <memory>

namespace revsph {

// The stepper for dimension Dim with the number type the lattice chose.
template <int Dim>
std::unique_ptr<Engine> make_simulation(const Scene& scene, const LatticeChoice& lattice, EngineStart start) {
  switch (lattice.width) {
  case Width::int32: return std::make_unique<Simulation<Dim, std::int32_t>>(scene, lattice, start);
  case Width::int64: return std::make_unique<Simulation<Dim, std::int64_t>>(scene, lattice, start);
  case Width::int128: return std::make_unique<Simulation<Dim, int128>>(scene, lattice, start);
  case Width::checked128: return std::make_unique<Simulation<Dim, checked_int128>>(scene, lattice, start);
  case Width::float64: return std::make_unique<Simulation<Dim, double>>(scene, lattice, start);
  case Width::double_double: return std::make_unique<Simulation<Dim, DoubleDouble>>(scene, lattice, start);
  }
  return nullptr;
}

} // namespace revsph
