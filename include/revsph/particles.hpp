// Structure-of-arrays particle set on the lattice. Positions q are lattice
// offsets from the box's lower corner; momenta p are in units of dp.
#pragma once

#include <array>
#include <cstdint>
#include <new>
#include <vector>

namespace revsph {

enum class Kind : std::uint8_t { fluid = 0, wall = 1 };

template <int Dim, class Number>
struct ParticleSet {
  std::array<std::vector<Number>, Dim> position; // lattice units
  std::array<std::vector<Number>, Dim> momentum; // lattice units; zero for walls
  std::vector<double> mass;                      // kg (per metre of depth in 2D)
  std::vector<double> constant;                  // rho0_a (liquid) or K_a (gas)
  std::vector<Kind> kind;
  std::vector<std::int64_t> id;                  // stable identity across reordering

  std::size_t size() const { return mass.size(); }

  void resize(std::size_t count) {
    for (int axis = 0; axis < Dim; ++axis) {
      position[axis].resize(count);
      momentum[axis].resize(count);
    }
    mass.resize(count);
    constant.resize(count);
    kind.resize(count);
    id.resize(count);
  }

  // Reorders every per-particle array by `order` (new slot -> old slot),
  // one array at a time through `scratch` (bytes, grown once and reused),
  // so the reorder costs one array's worth of memory, not a second set.
  void permute(const std::vector<std::uint32_t>& order, std::vector<unsigned char>& scratch) {
    for (int axis = 0; axis < Dim; ++axis) {
      reorder(position[axis], order, scratch);
      reorder(momentum[axis], order, scratch);
    }
    reorder(mass, order, scratch);
    reorder(constant, order, scratch);
    reorder(kind, order, scratch);
    reorder(id, order, scratch);
  }

  // One array by `order`, through `scratch`; also for per-particle arrays
  // kept outside the set (the continuity density).
  template <class T>
  static void reorder(std::vector<T>& values, const std::vector<std::uint32_t>& order, std::vector<unsigned char>& scratch) {
    const std::size_t count = values.size();
    if (scratch.size() < count * sizeof(T)) scratch.resize(count * sizeof(T));
    T* buffer = reinterpret_cast<T*>(scratch.data());
    for (std::size_t slot = 0; slot < count; ++slot) new (buffer + slot) T(values[order[slot]]);
    std::copy(buffer, buffer + count, values.begin());
  }
};

} // namespace revsph
