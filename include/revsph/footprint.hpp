// What a scene will cost before anything is allocated: its particle count
// and memory, estimated from the scene alone, and the memory the process
// may use (MemAvailable, and RLIMIT_AS when set). The command line refuses
// a scene whose estimate exceeds what is available.
#pragma once

#include "revsph/scene.hpp"

#include <string>

namespace revsph {

struct Footprint {
  // Counts are doubles: a bad scene can ask for more than 2^64 of anything.
  double sites = 0;           // lattice sites the set-up visits (fluid, wall and empty)
  double fluid_particles = 0; // an upper estimate (overlapping blocks count twice)
  double wall_particles = 0;  // exact
  double cells = 0;           // cells of the neighbour grid
  double bytes = 0;           // resident memory of a run with output, about
  double reserved_bytes = 0;  // address space the set-up reserves on top (sites never touched)
  double particles() const { return fluid_particles + wall_particles; }
};

Footprint estimate_footprint(const Scene& scene);

struct MemoryAvailable {
  double bytes = 0;       // infinity when nothing could be read
  double address_space = 0; // RLIMIT_AS headroom, infinity when unlimited
  std::string source;     // "MemAvailable", "RLIMIT_AS" or "" (unknown)
};

MemoryAvailable memory_available();

// Throws InputError "source: scene needs N particles and about B of memory,
// A available (...)" when the estimate does not fit.
void check_footprint(const Scene& scene);

// Throws InputError naming --threads when the stacks of `threads` OpenMP
// threads (RLIMIT_STACK each) do not fit an address-space limit.
void check_thread_stacks(int threads);

// 1234567890 -> "1.23 GB"; binary prefixes are not used.
std::string byte_text(double bytes);

} // namespace revsph
