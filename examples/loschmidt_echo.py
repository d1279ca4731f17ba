#!/usr/bin/python3
"""Loschmidt echo study: how a perturbation at the turn grows on the way
back, on the dam break (liquid, walls, gravity) and on a periodic ideal-gas
box. Every unperturbed echo is exact, so whatever differs at the end was
made by the perturbation alone.

  1. the echo's error at the end (the distance from the start) against the
     perturbation's size, 1 to 2^20 lattice units, turning after N steps;
  2. the error against the turning time, a one-unit perturbation;
  3. the growth rate: the slope of log(max distance) against the steps run
     back, in the stretch where it grows exponentially (the largest
     Lyapunov exponent, per step and per second).

    PYTHONPATH=build/python /usr/bin/python3 examples/loschmidt_echo.py [--csv CSV] [--plot PNG]

Prints a table; the chart and table in docs/python.md come from it.
"""
import argparse
import csv

import numpy as np

import revsph

GAS_BOX = """[scene]
name = "gas_box"
dimension = 2
[domain]
size = [0.4, 0.4]
periodic = [true, true]
[particles]
spacing = 0.01
[kernel]
support = 3.0
[material]
eos = "ideal_gas"
density = 1.0
pressure = 1.0e5
gamma = 1.4
[lattice]
position_resolution = 1e-6
velocity_resolution = 1e-3
max_speed = 500.0
[time]
courant = 0.3
[initial]
velocity = "random"
amplitude = 50.0
jitter = 0.3
seed = 7
[[fluid]]
"""

# scene text (None: the embedded dam break), the turn of the size study, and
# the turn and sampling interval of the growth curve.
SCENES = {"dam_break_coarse": (None, 1000, 2000, 20), "gas_box": (GAS_BOX, 1000, 400, 2)}


def echo(scene, steps, units, every):
    sim = revsph.Simulation(scene)
    # A fluid particle in the middle of the id range.
    particle = int(np.flatnonzero(sim.kinds()[np.argsort(sim.ids())] == 0)[len(sim.ids()) // 4])
    result = revsph.loschmidt_echo(sim, steps=steps, every=every, particles=[particle], lattice_units=units)
    return sim, result


def growth_rate(result, dt):
    """Slope of log(max) over the rows where max is between 10 and 10^4
    lattice units: past the first roundings, short of saturation."""
    chosen = (result["max"] > 10) & (result["max"] < 1e4)
    if chosen.sum() < 3:
        return float("nan"), float("nan")
    slope = np.polyfit(result["steps_from_turn"][chosen], np.log(result["max"][chosen]), 1)[0]
    return slope, slope / dt


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv")
    parser.add_argument("--plot")
    args = parser.parse_args()
    rows, curves = [], {}
    for name, (scene, steps, growth_turn, growth_every) in SCENES.items():
        for k in range(0, 21, 2):
            sim, result = echo(scene, steps, 1 << k, steps)
            rows.append((name, "size", steps, 1 << k, result["max"][-1], result["rms"][-1], result["max_m"][-1]))
        for turn in (125, 250, 500, 1000, 2000):
            sim, result = echo(scene, turn, 1, turn)
            rows.append((name, "turn", turn, 1, result["max"][-1], result["rms"][-1], result["max_m"][-1]))
        sim, result = echo(scene, growth_turn, 1, growth_every)
        curves[name] = result
        per_step, per_second = growth_rate(result, sim.dt)
        rows.append((name, "growth", growth_turn, 1, per_step, per_second, sim.dt))
    print("scene,study,turn_steps,perturbation_units,max_units_or_rate_per_step,rms_units_or_rate_per_second,max_m_or_dt")
    for row in rows:
        print(",".join(str(value) for value in row))
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["scene", "study", "turn_steps", "perturbation_units", "max_units", "rms_units", "max_m"])
            writer.writerows(rows)
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (left, middle, right) = plt.subplots(1, 3, figsize=(15, 4.2))
        for name in SCENES:
            size = [r for r in rows if r[0] == name and r[1] == "size"]
            left.loglog([r[3] for r in size], [max(r[4], 0.5) for r in size], "o-", label=name)
            turn = [r for r in rows if r[0] == name and r[1] == "turn"]
            middle.semilogy([r[2] for r in turn], [max(r[4], 0.5) for r in turn], "o-", label=name)
            curve = curves[name]
            right.semilogy(curve["steps_from_turn"], np.maximum(curve["max"], 0.5), label=name)
        left.set_xlabel("perturbation at the turn (lattice units)")
        left.set_ylabel("largest distance from the start (lattice units)")
        left.set_title("echo error against perturbation (turn after 1000 steps)")
        middle.set_xlabel("steps forward before the turn")
        middle.set_ylabel("largest distance from the start (lattice units)")
        middle.set_title("echo error against turning time (1 unit)")
        right.set_xlabel("steps run back from the turn")
        right.set_xscale("log")
        right.set_ylabel("largest distance from the forward run (lattice units)")
        right.set_title("growth on the way back (1 unit)")
        for axis in (left, middle, right):
            axis.grid(True, which="both", alpha=0.3)
            axis.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=90)


if __name__ == "__main__":
    main()
