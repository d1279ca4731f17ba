// Wall particles under the terrain, conveyed at the flow speed U along
// h(x): each is placed by a formula of the step index alone, so a reversed
// run retraces the walls exactly, and takes the mass and K the t = 0 wall
// had at the place it has reached (conveyor.hpp).
#pragma once

#include "revsph/atmosphere/conveyor.hpp"
#include "revsph/atmosphere/flow_ramp.hpp"
#include "revsph/lattice_state.hpp"
#include "revsph/ranks.hpp"
#include "revsph/scene.hpp"
#include "revsph/setup.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <string>
#include <vector>

namespace revsph {

template <int Dim, class Number>
class ConveyedWalls {
  using Traits = NumberTraits<Number>;
  using State = LatticeState<Dim, Number>;

public:
  ConveyedWalls() = default;
  // Records the conveyed walls' ids, x at t = 0 and depth below h(x), of
  // the `total` particles of the scene: those of `initial`, and with
  // `over_ranks` those the other ranks generated (the walls may move to
  // any rank's slab). Every rank holds every conveyed wall's entry: a
  // table that grows with the walls under the terrain, not with the particles.
  ConveyedWalls(const Scene& scene, const InitialParticles& initial, std::size_t total, bool over_ranks)
      : terrain_(scene.terrain), period_(scene.size[0]), total_(total) {
    std::vector<Wall> mine;
    for (std::size_t i = 0; i < initial.conveyed.size(); ++i) {
      if (!initial.conveyed[i]) continue;
      const double x = initial.position[0][i];
      mine.push_back({static_cast<std::uint32_t>(initial.id_of(i)), x, initial.position[Dim - 1][i] - terrain_.elevation(x)});
    }
    static_assert(std::is_trivially_copyable_v<Wall>);
    std::vector<std::byte> all;
    if (over_ranks) ranks::gather_all_bytes(mine.data(), mine.size() * sizeof(Wall), all);
    else all.assign(reinterpret_cast<const std::byte*>(mine.data()), reinterpret_cast<const std::byte*>(mine.data() + mine.size()));
    walls_.resize(all.size() / sizeof(Wall));
    if (!walls_.empty()) std::memcpy(walls_.data(), all.data(), walls_.size() * sizeof(Wall));
    std::sort(walls_.begin(), walls_.end(), [](const Wall& a, const Wall& b) { return a.id < b.id; });
    contiguous_ = ids_in_one_run(walls_);
  }

  bool conveyed(std::size_t id) const { return find(static_cast<std::uint32_t>(id)) != nullptr; }

  // Where a conveyed wall that started at x0 (m), `depth` below h(x0),
  // stands after a shift of `shift` m along the channel: (x, z).
  static std::array<double, 2> placed(const Terrain& terrain, double period, double x0, double depth, double shift) {
    double x = std::fmod(x0 + shift, period);
    if (x < 0) x += period;
    return {x, terrain.elevation(x) + depth};
  }

  // The t = 0 mass and K of every conveyed wall, by place, from the state
  // (after the equation-of-state constants are set); with `over_ranks`,
  // from every rank's walls, in rank order (each rank's in slot order).
  void calibrate(const State& state, double spacing, bool over_ranks) {
    std::vector<WallConveyor::Site> sites;
    const auto& particles = state.particles;
    for (std::size_t slot = 0; slot < state.size(); ++slot) {
      if (particles.kind[slot] != Kind::wall) continue;
      const Wall* wall = find(particles.id[slot]);
      if (!wall) continue;
      sites.push_back({wall->id, wall->x, wall->depth, particles.mass[slot], particles.eos_constant[slot]});
    }
    if (over_ranks) {
      static_assert(std::is_trivially_copyable_v<WallConveyor::Site>);
      std::vector<std::byte> all;
      ranks::gather_all_bytes(sites.data(), sites.size() * sizeof(WallConveyor::Site), all);
      sites.resize(all.size() / sizeof(WallConveyor::Site));
      if (!all.empty()) std::memcpy(sites.data(), all.data(), all.size());
    }
    conveyor_ = WallConveyor(sites, total_, spacing, period_);
  }

  // The calibration as data (empty before calibrate), and the one a
  // snapshot stored, used instead of calibrate's; throws InputError when it
  // cannot serve this scene.
  ConveyorTable calibration() const { return conveyor_.table(); }
  void use_calibration(const ConveyorTable& table) {
    const std::string defect = table.defect(total_);
    if (!defect.empty()) throw InputError("restart: the state's conveyor calibration does not fit the scene: " + defect);
    std::vector<std::uint32_t> ids;
    ids.reserve(walls_.size());
    for (const Wall& wall : walls_) ids.push_back(wall.id);
    conveyor_ = WallConveyor(table, ids);
  }

  // The walls where they stand after `signed_step` steps at U (m/s),
  // started as `ramp` says.
  void place(State& state, double flow_velocity, const FlowRamp& ramp, long long signed_step, double dt) const {
    const double shift = ramp.active() ? flow_velocity * ramp.distance_time(static_cast<double>(signed_step) * dt)
                                       : flow_velocity * static_cast<double>(signed_step) * dt;
    auto& particles = state.particles;
    const std::size_t count = state.size();
    const auto calibration_shift = conveyor_.empty() ? WallConveyor::Shift{} : conveyor_.shift_of(shift);
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < count; ++a) {
      if (particles.kind[a] != Kind::wall) continue;
      const Wall* wall = find(particles.id[a]);
      if (!wall) continue;
      const auto [x, z] = placed(terrain_, period_, wall->x, wall->depth, shift);
      Number qx{}, qz{};
      Traits::from_real((x - state.box_lower[0]) / state.position_quantum, qx);
      Traits::from_real((z - state.box_lower[Dim - 1]) / state.position_quantum, qz);
      if (qx >= state.geometry.extent[0]) qx -= state.geometry.extent[0];
      particles.position[0][a] = qx;
      particles.position[Dim - 1][a] = qz;
      if (conveyor_.empty()) continue;
      const auto values = conveyor_.at(wall->id, calibration_shift);
      if (!particles.mass.uniform()) particles.mass.values[a] = values.mass;
      if (!particles.eos_constant.uniform()) particles.eos_constant.values[a] = values.constant;
    }
  }

private:
  // A conveyed wall: its id, x at t = 0 and depth below h(x), m.
  struct Wall {
    std::uint32_t id;
    double x, depth;
  };
  // The entry of particle `id`, or null when it is not a conveyed wall.
  const Wall* find(std::uint32_t id) const { return entry_of(walls_, contiguous_, id); }
  Terrain terrain_;
  double period_ = 0;     // m, the channel length
  std::size_t total_ = 0; // the scene's particles, the ids' range
  std::vector<Wall> walls_; // ascending id
  bool contiguous_ = true;  // the ids are walls_.front().id, ..., + size - 1
  WallConveyor conveyor_;
};

} // namespace revsph
