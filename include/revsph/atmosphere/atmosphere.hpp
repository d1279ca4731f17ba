// The atmosphere's part of the step: a module the stepper calls at two
// named sites, whose place in the step is part of the reversibility
// argument.
//   after_drift: the prescribed wall motion. The walls are placed by the
//     step index alone, after every drift at the step's end and after its
//     undo at the step's start, so a reversed run retraces them.
//   after_step: dissipation (the sponge), once the step's last kick is done;
//     it changes momenta only, so the impulses stay valid for the next kick.
#pragma once

#include "revsph/atmosphere/conveyed_walls.hpp"
#include "revsph/atmosphere/sponge.hpp"
#include "revsph/lattice_state.hpp"

namespace revsph {

template <int Dim, class Number>
struct Atmosphere {
  ConveyedWalls<Dim, Number> walls;
  bool walls_moving = false;  // once the flow has started over a terrain
  Sponge sponge;
  double flow_velocity = 0.0; // U, m/s; 0 until the flow starts

  void after_drift(LatticeState<Dim, Number>& state, long long walls_signed_step, double dt) const {
    if (walls_moving) walls.place(state, flow_velocity, walls_signed_step, dt);
  }
  void after_step(LatticeState<Dim, Number>& state, double dt) const {
    if (sponge.enabled) apply_rayleigh_sponge(state, sponge, flow_velocity, dt);
  }
};

} // namespace revsph
