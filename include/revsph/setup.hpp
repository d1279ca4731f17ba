// Initial particles of a scene in real coordinates: fluid blocks on a
// square lattice, wall layers outside the domain on non-periodic axes,
// initial velocities, and the hydrostatic pressure the liquid starts from.
#pragma once

#include "revsph/particles.hpp"
#include "revsph/scene.hpp"

#include <array>
#include <cstdint>
#include <functional>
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
  std::vector<std::uint32_t> id;            // with a filter: the particle's place in the order of generation, ascending
  std::size_t generated = 0;                // particles of the whole scene, kept or not
  std::size_t size() const { return mass.size(); }
  // The id of particle i: its place in the order of generation.
  std::uint32_t id_of(std::size_t i) const { return id.empty() ? static_cast<std::uint32_t>(i) : id[i]; }
};

// Which generated particles to keep, by position (m, absolute) and whether
// the particle is a wall conveyed along the terrain; an empty filter keeps
// all. The random draws do not depend on it: a particle has the same
// position, velocity and id whichever particles are kept.
using SiteFilter = std::function<bool(const Vector3& x, bool conveyed)>;

InitialParticles generate_particles(const Scene& scene, const SiteFilter& keep = {});

} // namespace revsph
