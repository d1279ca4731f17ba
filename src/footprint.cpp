#include "revsph/footprint.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

namespace revsph {

namespace {

// Bytes of one lattice number of the width the scene will run at.
double number_bytes(const Scene& scene) {
  Width width = scene.lattice.width;
  if (scene.lattice.width_automatic) {
    const Vector3 lower = scene.box_lower();
    const Vector3 upper = scene.box_upper();
    double extent = 0;
    for (int axis = 0; axis < scene.dimension; ++axis) extent = std::max(extent, upper[axis] - lower[axis]);
    try {
      width = choose_lattice(scene.lattice, extent, scene.min_particle_mass(), scene.max_particle_mass()).width;
    } catch (const std::exception&) {
      width = Width::int128; // make_engine reports why; the estimate takes the widest
    }
  }
  switch (width) {
  case Width::int32: return sizeof(std::int32_t);
  case Width::int64: return sizeof(std::int64_t);
  case Width::int128: return sizeof(int128);
  case Width::checked128: return sizeof(checked_int128);
  case Width::float64: return sizeof(double);
  case Width::double_double: return sizeof(DoubleDouble);
  }
  return 16;
}

// Sites at the centres of n equal intervals of [0, size] whose centre lies
// in [lower, upper): the rule of the set-up (setup.cpp).
double sites_in(double lower, double upper, double step, double n) {
  const double first = std::ceil(lower / step - 0.5);
  const double end = std::ceil(upper / step - 0.5);
  return std::clamp(std::min(end, n) - std::max(first, 0.0), 0.0, n);
}

double read_meminfo_available() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream fields(line.substr(13));
      double kilobytes = 0;
      if (fields >> kilobytes) return kilobytes * 1024.0;
    }
  }
  return std::numeric_limits<double>::infinity();
}

double address_space_in_use() {
  std::ifstream in("/proc/self/statm");
  double pages = 0;
  if (!(in >> pages)) return 0;
  return pages * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::string count_text(double count) {
  char text[64];
  if (count < 1e15) std::snprintf(text, sizeof text, "%.0f", count);
  else std::snprintf(text, sizeof text, "%.3g", count);
  return text;
}

} // namespace

std::string byte_text(double bytes) {
  static const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 6) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[64];
  if (bytes >= 1000.0) std::snprintf(text, sizeof text, "%.3g %s", bytes, units[unit]);
  else std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
  return text;
}

Footprint estimate_footprint(const Scene& scene) {
  const int dim = scene.dimension;
  Footprint footprint;
  double sites = 1, interior = 1;
  std::array<double, 3> count{1, 1, 1}, step{1, 1, 1};
  for (int axis = 0; axis < dim; ++axis) {
    count[axis] = std::max(1.0, std::round(scene.size[axis] / scene.spacing));
    step[axis] = scene.size[axis] / count[axis];
    interior *= count[axis];
    sites *= count[axis] + (scene.periodic[axis] ? 0.0 : 2.0 * scene.wall_layers);
  }
  double fluid = 0;
  for (const FluidBlock& block : scene.fluid) {
    double in_block = 1;
    for (int axis = 0; axis < dim; ++axis) in_block *= sites_in(block.lower[axis], block.upper[axis], step[axis], count[axis]);
    fluid += in_block;
  }
  footprint.sites = sites;
  footprint.fluid_particles = std::min(fluid, interior);
  footprint.wall_particles = sites - interior;

  const Vector3 lower = scene.box_lower();
  const Vector3 upper = scene.box_upper();
  double cells = 1;
  // As the grid counts them: cells a little wider than the support.
  for (int axis = 0; axis < dim; ++axis) {
    cells *= std::max(1.0, std::floor((upper[axis] - lower[axis]) / (scene.support_radius() * (1.0 + 1e-9))));
  }
  footprint.cells = cells;

  // Per particle: the engine's state and step buffers (3 Dim numbers and
  // 37 bytes), the reference a roundtrip keeps (2 Dim numbers), and one
  // exported record with the write buffer of a snapshot (57 + 48 Dim and 32
  // bytes: a roundtrip's reversal check and the double_double reference
  // write from a whole record; a run writes in pieces). Per cell: its
  // start, run count and forward runs.
  const double number = number_bytes(scene);
  const double per_particle = 5.0 * dim * number + 37.0 + (57.0 + 48.0 * dim) + 32.0;
  const double forward_runs = dim == 2 ? 4.0 : 13.0;
  const double per_cell = 4.0 + 1.0 + 8.0 * forward_runs;
  const double program = 32.0e6; // the binary, its libraries and the HDF5 caches
  footprint.bytes = program + footprint.particles() * per_particle + cells * per_cell;
  // The set-up reserves room for every site at once (pages of empty sites
  // are never touched, but they count against an address-space limit).
  footprint.reserved_bytes = sites * (16.0 * dim + 25.0);
  return footprint;
}

MemoryAvailable memory_available() {
  MemoryAvailable available;
  available.bytes = read_meminfo_available();
  available.address_space = std::numeric_limits<double>::infinity();
  available.source = std::isfinite(available.bytes) ? "MemAvailable" : "";
  struct rlimit limit {};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    available.address_space = std::max(0.0, static_cast<double>(limit.rlim_cur) - address_space_in_use());
    if (available.address_space < available.bytes) {
      available.bytes = available.address_space;
      available.source = "RLIMIT_AS";
    }
  }
  return available;
}

void check_footprint(const Scene& scene) {
  const Footprint footprint = estimate_footprint(scene);
  const double most_particles = 4294967295.0; // slots and ids are 32-bit
  const MemoryAvailable available = memory_available();
  const bool too_many = !(footprint.particles() <= most_particles);
  const bool too_big = !(footprint.bytes <= available.bytes) || !(footprint.bytes + footprint.reserved_bytes <= available.address_space);
  if (!too_many && !too_big) return;
  std::string message = scene.source_path + ": the scene needs " + count_text(footprint.particles()) + " particles (" +
                        count_text(footprint.fluid_particles) + " fluid + " + count_text(footprint.wall_particles) +
                        " wall) and about " + byte_text(footprint.bytes) + " of memory";
  if (!(footprint.bytes <= available.bytes) || !too_big) {
    message += "; " + (std::isfinite(available.bytes) ? byte_text(available.bytes) : std::string("unknown")) + " available" +
               (available.source.empty() ? "" : " (" + available.source + ")");
  } else {
    message += " and " + byte_text(footprint.reserved_bytes) + " of address space reserved; " +
               byte_text(available.address_space) + " of address space available (RLIMIT_AS)";
  }
  if (too_many) message += "; at most 2^32 - 1 particles are supported";
  message += " (particles.spacing, domain.size)";
  throw InputError(message);
}

void check_thread_stacks(int threads) {
  if (threads <= 1) return;
  struct rlimit stack {};
  double stack_bytes = 8.0 * 1024 * 1024;
  if (getrlimit(RLIMIT_STACK, &stack) == 0 && stack.rlim_cur != RLIM_INFINITY) stack_bytes = static_cast<double>(stack.rlim_cur);
  const MemoryAvailable available = memory_available();
  const double needed = (threads - 1) * stack_bytes;
  if (needed + 64.0e6 > available.address_space) {
    throw InputError("--threads " + std::to_string(threads) + ": the threads' stacks take about " + byte_text(needed) +
                     " of address space; " + byte_text(available.address_space) + " available (RLIMIT_AS)");
  }
}

} // namespace revsph
