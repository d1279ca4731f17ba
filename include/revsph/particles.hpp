// Structure-of-arrays particle set on the lattice. Positions q are lattice
// offsets from the box's lower corner; momenta p are in units of dp.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <vector>

namespace revsph {

enum class Kind : std::uint8_t { fluid = 0, wall = 1 };

// A per-particle double that is often one value for all particles (the
// mass of a uniform lattice, the entropy constant of a uniform gas): then it
// is stored once and read through an index mask of 0, so the common case
// costs no memory and its reads no branch.
struct ParticleValues {
  std::vector<double> values; // one value (uniform) or one per particle
  std::size_t mask = 0;       // 0 when uniform, all ones when per particle

  // What the pair terms read: values[i & mask].
  struct View {
    const double* values;
    std::size_t mask;
    double operator[](std::size_t i) const { return values[i & mask]; }
    bool uniform() const { return mask == 0; }
  };

  double operator[](std::size_t i) const { return values[i & mask]; }
  View view() const { return {values.data(), mask}; }
  bool uniform() const { return mask == 0; }

  void assign_uniform(double value) {
    values.assign(1, value);
    values.shrink_to_fit();
    mask = 0;
  }
  // Per-particle values, kept as one when they are all the same bits.
  void assign(std::vector<double> per_particle) {
    if (all_same(per_particle)) {
      assign_uniform(per_particle.front());
      return;
    }
    assign_each(std::move(per_particle));
  }
  // Per-particle values stored as such, even when equal (a rank's share of
  // values that are not all equal over the ranks).
  void assign_each(std::vector<double> per_particle) {
    values = std::move(per_particle);
    mask = ~std::size_t(0);
  }
  static bool all_same(const std::vector<double>& per_particle) {
    const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
    return !per_particle.empty() && std::all_of(per_particle.begin(), per_particle.end(),
                                                [&](double x) { return bits(x) == bits(per_particle.front()); });
  }
};

template <int Dim, class Number>
struct ParticleSet {
  std::array<std::vector<Number>, Dim> position; // lattice units
  std::array<std::vector<Number>, Dim> momentum; // lattice units; zero for walls
  ParticleValues mass;                           // kg (per metre of depth in 2D)
  // The equation of state's per-particle constant: a liquid's reference
  // density rho0_a (kg/m^3), a gas's entropy constant K_a = P / rho^gamma.
  ParticleValues eos_constant;
  std::vector<Kind> kind;
  std::vector<std::uint32_t> id;                 // stable identity across reordering (slots are 32-bit too)

  std::size_t size() const { return kind.size(); }

  // The per-particle arrays except mass and eos_constant, which are assigned whole.
  void resize(std::size_t count) {
    for (int axis = 0; axis < Dim; ++axis) {
      position[axis].resize(count);
      momentum[axis].resize(count);
    }
    kind.resize(count);
    id.resize(count);
  }

  // Reorders every per-particle array by `order` (new slot -> old slot),
  // one array at a time through `scratch` (room for one array of any of
  // them), so the reorder costs one array's worth of memory, not a second set.
  void permute(const std::uint32_t* order, std::byte* scratch) {
    for (int axis = 0; axis < Dim; ++axis) {
      reorder(position[axis], order, scratch);
      reorder(momentum[axis], order, scratch);
    }
    if (!mass.uniform()) reorder(mass.values, order, scratch);
    if (!eos_constant.uniform()) reorder(eos_constant.values, order, scratch);
    reorder(kind, order, scratch);
    reorder(id, order, scratch);
  }

  // One array by `order`, through `scratch`; also for per-particle arrays
  // kept outside the set (the continuity density).
  template <class T>
  static void reorder(std::vector<T>& values, const std::uint32_t* order, std::byte* scratch) {
    const std::size_t count = values.size();
    T* buffer = reinterpret_cast<T*>(scratch);
#pragma omp parallel for schedule(static)
    for (std::size_t slot = 0; slot < count; ++slot) new (buffer + slot) T(values[order[slot]]);
    buffer = std::launder(buffer);
#pragma omp parallel for schedule(static)
    for (std::size_t slot = 0; slot < count; ++slot) values[slot] = buffer[slot];
  }
};

// Starts the lifetimes of `count` objects of type T at `storage` (suitably
// aligned, trivially destructible occupants), for buffers that phases which
// never overlap use as different types; no code for trivial types.
template <class T>
T* begin_lifetimes(std::byte* storage, std::size_t count) {
  static_assert(std::is_trivially_destructible_v<T>);
  T* first = reinterpret_cast<T*>(storage);
  for (std::size_t i = 0; i < count; ++i) new (first + i) T;
  return std::launder(first);
}

} // namespace revsph
