// Structure-of-arrays particle set on the lattice. Positions q are lattice
// offsets from the box's lower corner; momenta p are in units of dp.
#pragma once

#include <array>
#include <cstdint>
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
  // through `scratch`, which is resized once and then reused.
  void permute(const std::vector<std::uint32_t>& order, ParticleSet& scratch) {
    scratch.resize(size());
    const std::size_t count = size();
    for (std::size_t slot = 0; slot < count; ++slot) {
      const std::uint32_t old = order[slot];
      for (int axis = 0; axis < Dim; ++axis) {
        scratch.position[axis][slot] = position[axis][old];
        scratch.momentum[axis][slot] = momentum[axis][old];
      }
      scratch.mass[slot] = mass[old];
      scratch.constant[slot] = constant[old];
      scratch.kind[slot] = kind[old];
      scratch.id[slot] = id[old];
    }
    std::swap(position, scratch.position);
    std::swap(momentum, scratch.momentum);
    std::swap(mass, scratch.mass);
    std::swap(constant, scratch.constant);
    std::swap(kind, scratch.kind);
    std::swap(id, scratch.id);
  }
};

} // namespace revsph
