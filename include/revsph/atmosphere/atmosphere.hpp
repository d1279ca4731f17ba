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
#include "revsph/atmosphere/flow_ramp.hpp"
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
  FlowRamp ramp;       // how the flow starts (flow_ramp.hpp)
  double dt = 0;       // s

  // The time index the positions stand at: set by every drift (and its
  // undo) and by the start of a run. The walls, the ramp's force and the
  // damping's reference flow are functions of it.
  long long positions_step = 0;

  // The flow the gas is driven to at the positions' time: U(z) s(t).
  BackgroundFlow current_flow() const {
    return ramp.active() ? flow.at_fraction(ramp.fraction(static_cast<double>(positions_step) * dt)) : flow;
  }
  // s'(t) at the positions' time, 1/s: the ramp's body force is m U(z) times this.
  double driving_rate() const { return ramp.rate(static_cast<double>(positions_step) * dt); }

  // A sponge or lateral zones (the buffers may also serve the pair viscosity alone).
  bool damping() const { return sponge.enabled || lateral_zones.enabled; }
  void after_drift(LatticeState<Dim, Number>& state, long long walls_signed_step) {
    positions_step = walls_signed_step;
    if (walls_moving) walls.place(state, flow.at(0.0), ramp, walls_signed_step, dt);
  }
  void before_step(LatticeState<Dim, Number>& state, int direction, FailureSlot& failure, long long step) {
    if (direction < 0 && damping()) reversible_damping.apply(state, current_flow(), true, false, failure, step);
  }
  // Takes back before_step (the step after it failed).
  void undo_before_step(LatticeState<Dim, Number>& state, int direction, FailureSlot& failure, long long step) {
    if (direction < 0 && damping()) reversible_damping.apply(state, current_flow(), true, true, failure, step);
  }
  void after_step(LatticeState<Dim, Number>& state, int direction, FailureSlot& failure, long long step) {
    if (!damping()) return;
    if (!reversible_damping.enabled()) apply_irreversible_damping(state, sponge, lateral_zones, current_flow(), dt);
    else if (direction > 0) reversible_damping.apply(state, current_flow(), false, false, failure, step);
  }
  // Takes back after_step's reversible damping (a later part of the step failed).
  void undo_after_step(LatticeState<Dim, Number>& state, FailureSlot& failure, long long step) {
    if (damping()) reversible_damping.apply(state, current_flow(), false, true, failure, step);
  }
};

} // namespace revsph
