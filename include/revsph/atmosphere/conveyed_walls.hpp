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
  // Records, by id, the conveyed walls' x at t = 0 and depth below h(x),
  // for the `total` particles of the scene: those of `initial`, and with
  // `over_ranks` those the other ranks generated (the walls may move to
  // any rank's slab).
  ConveyedWalls(const Scene& scene, const InitialParticles& initial, std::size_t total, bool over_ranks)
      : terrain_(scene.terrain), period_(scene.size[0]) {
    conveyed_.assign(total, false);
    x_.assign(total, 0.0);
    depth_.assign(total, 0.0);
    struct Entry {
      std::uint64_t id;
      double x, depth;
    };
    std::vector<Entry> mine;
    for (std::size_t i = 0; i < initial.conveyed.size(); ++i) {
      if (!initial.conveyed[i]) continue;
      const double x = initial.position[0][i];
      mine.push_back({initial.id_of(i), x, initial.position[Dim - 1][i] - terrain_.elevation(x)});
    }
    std::vector<std::byte> all;
    if (over_ranks) ranks::gather_all_bytes(mine.data(), mine.size() * sizeof(Entry), all);
    else all.assign(reinterpret_cast<const std::byte*>(mine.data()), reinterpret_cast<const std::byte*>(mine.data() + mine.size()));
    for (std::size_t at = 0; at + sizeof(Entry) <= all.size(); at += sizeof(Entry)) {
      Entry entry;
      std::memcpy(&entry, all.data() + at, sizeof entry);
      conveyed_[entry.id] = true;
      x_[entry.id] = entry.x;
      depth_[entry.id] = entry.depth;
    }
  }

  bool conveyed(std::size_t id) const { return !conveyed_.empty() && conveyed_[id]; }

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
      const std::size_t id = particles.id[slot];
      if (particles.kind[slot] != Kind::wall || !conveyed_[id]) continue;
      sites.push_back({id, x_[id], depth_[id], particles.mass[slot], particles.eos_constant[slot]});
    }
    if (over_ranks) {
      static_assert(std::is_trivially_copyable_v<WallConveyor::Site>);
      std::vector<std::byte> all;
      ranks::gather_all_bytes(sites.data(), sites.size() * sizeof(WallConveyor::Site), all);
      sites.resize(all.size() / sizeof(WallConveyor::Site));
      if (!all.empty()) std::memcpy(sites.data(), all.data(), all.size());
    }
    conveyor_ = WallConveyor(sites, conveyed_.size(), spacing, period_);
  }

  // The calibration as data (empty before calibrate), and the one a
  // snapshot stored, used instead of calibrate's; throws InputError when it
  // cannot serve this scene.
  const ConveyorTable& calibration() const { return conveyor_.table(); }
  void use_calibration(const ConveyorTable& table) {
    const std::string defect = table.defect(conveyed_.size());
    if (!defect.empty()) throw InputError("restart: the state's conveyor calibration does not fit the scene: " + defect);
    conveyor_ = WallConveyor(table);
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
      const auto id = static_cast<std::size_t>(particles.id[a]);
      if (particles.kind[a] != Kind::wall || !conveyed_[id]) continue;
      const auto [x, z] = placed(terrain_, period_, x_[id], depth_[id], shift);
      Number qx{}, qz{};
      Traits::from_real((x - state.box_lower[0]) / state.position_quantum, qx);
      Traits::from_real((z - state.box_lower[Dim - 1]) / state.position_quantum, qz);
      if (qx >= state.geometry.extent[0]) qx -= state.geometry.extent[0];
      particles.position[0][a] = qx;
      particles.position[Dim - 1][a] = qz;
      if (conveyor_.empty()) continue;
      const auto values = conveyor_.at(id, calibration_shift);
      if (!particles.mass.uniform()) particles.mass.values[a] = values.mass;
      if (!particles.eos_constant.uniform()) particles.eos_constant.values[a] = values.constant;
    }
  }

private:
  Terrain terrain_;
  double period_ = 0; // m, the channel length
  std::vector<bool> conveyed_;     // by id
  std::vector<double> x_, depth_;  // by id, m
  WallConveyor conveyor_;
};

} // namespace revsph
