// The atmosphere's part of the step: a module the stepper calls at named
// sites, whose place in the step is part of the reversibility argument.
//   after_drift: the prescribed wall motion. The walls are placed by the
//     step index alone, after every drift at the step's end and after its
//     undo at the step's start, so a reversed run retraces them.
//   after_step / before_step: dissipation (the sponge and the lateral
//     zones, one damping). Forward, the damping
//     S follows the step L. The reversible sponge runs a reversed step
//     (direction -1, momenta flipped) as L after R S^-1 R (R the flip), the
//     inverse damping before the step at the positions the forward damping
//     saw, so that flip, N steps, flip undoes N steps bit for bit, buffers
//     included. Damping changes momenta only, so the impulses stay valid
//     for the next kick. The irreversible damping acts after every step in
//     either direction.
#pragma once

#include "revsph/atmosphere/conveyed_walls.hpp"
#include "revsph/atmosphere/reversible_damping.hpp"
#include "revsph/atmosphere/sponge.hpp"
#include "revsph/failure.hpp"
#include "revsph/lattice_state.hpp"

namespace revsph {

template <int Dim, class Number>
struct Atmosphere {
  ConveyedWalls<Dim, Number> walls;
  bool walls_moving = false;  // once the flow has started over a terrain
  Sponge sponge;
  LateralZones lateral_zones;
  ReversibleDamping<Dim, Number> reversible_damping; // enabled when the damping is reversible
  BackgroundFlow flow; // U or U(z); none until the flow starts

  // A sponge or lateral zones (the buffers may also serve the pair viscosity alone).
  bool damping() const { return sponge.enabled || lateral_zones.enabled; }
  void after_drift(LatticeState<Dim, Number>& state, long long walls_signed_step, double dt) const {
    if (walls_moving) walls.place(state, flow.at(0.0), walls_signed_step, dt);
  }
  void before_step(LatticeState<Dim, Number>& state, int direction, FailureSlot& failure, long long step) {
    if (direction < 0 && damping()) reversible_damping.apply(state, flow, true, false, failure, step);
  }
  // Takes back before_step (the step after it failed).
  void undo_before_step(LatticeState<Dim, Number>& state, int direction, FailureSlot& failure, long long step) {
    if (direction < 0 && damping()) reversible_damping.apply(state, flow, true, true, failure, step);
  }
  void after_step(LatticeState<Dim, Number>& state, double dt, int direction, FailureSlot& failure, long long step) {
    if (!damping()) return;
    if (!reversible_damping.enabled()) apply_irreversible_damping(state, sponge, lateral_zones, flow, dt);
    else if (direction > 0) reversible_damping.apply(state, flow, false, false, failure, step);
  }
};

} // namespace revsph
