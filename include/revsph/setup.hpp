// Initial particles of a scene in real coordinates: fluid blocks on a
// square lattice, wall layers outside the domain on non-periodic axes,
// initial velocities, and the hydrostatic pressure the liquid starts from.
#pragma once

#include "revsph/particles.hpp"
#include "revsph/scene.hpp"

#include <array>
#include <vector>

namespace revsph {

// Only what the scene uses is filled (it is the peak of the memory while the
// lattice state is built from it): axes beyond the dimension, the velocity
// of a scene at rest and the pressure of a non-hydrostatic one stay empty.
struct InitialParticles {
  std::array<std::vector<double>, 3> position; // m, absolute, per axis
  std::array<std::vector<double>, 3> velocity; // m/s, per axis; empty at rest
  std::vector<double> mass;      // kg (per metre of depth in 2D)
  std::vector<Kind> kind;
  std::vector<double> hydrostatic_pressure; // Pa, [initial] hydrostatic only, else empty
  std::vector<double> entropy;              // K_a of an isothermal atmosphere, else empty
  std::vector<bool> conveyed;               // terrain only: wall particle that moves with the flow along it
  std::size_t size() const { return mass.size(); }
};

InitialParticles generate_particles(const Scene& scene);

} // namespace revsph
