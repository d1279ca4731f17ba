#!/usr/bin/python3
"""Disturbance far from the ridge over a T-REX run, against linear theory
rms w and rms (u - U) of the gas more than 120 km from the crest
(where the linear start-up stays near 0.005 m/s), and rms w within 40 km,
1-19 km up, for every fourth snapshot of a run folder; beside them the
linear initial-value solution's rms w at the same times
(tools/linear_transient.py). Crest, channel, U and sponge rate come from
the scene stored in the run's snapshots. With lateral relaxation zones
the far field ends at the zones' inner edges, for the model and the
linear solution alike (the linear solution is the periodic channel's,
without zones: the zones only remove disturbance that would re-enter).

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_far_field.py RUN_DIR [--every 4]
"""
import argparse
import sys

import numpy as np

from revsph_tools.linear_transient import Transient
from revsph_tools.mountain_waves import read_gas, wrap
from revsph_tools.snapshot_scene import run_snapshots


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run")
    p.add_argument("--every", type=int, default=4)
    args = p.parse_args()
    paths, scene = run_snapshots(args.run, "trex_far_field.py")
    crest, period, flow = scene["terrain"]["crest"], scene["domain"]["size"][0], scene["flow"]["velocity"]
    linear = Transient(flow=flow, sponge_rate=scene.get("sponge", {}).get("rate", 0.005), crest=crest, period=period)
    levels = (linear.z > 1000.0) & (linear.z < 19000.0)
    zones = scene.get("lateral_zones")
    # The far field's outer edge: half the channel, or the zones' inner edges.
    outer = 0.5 * period - (zones.get("width", 0.1 * period) if zones is not None else 0.0)
    if outer <= 120000.0:
        sys.exit(f"the lateral zones leave no far field beyond 120 km (outer edge {outer / 1000:.0f} km)")
    samples = int(round((outer - 120000.0) / 1000.0)) + 1
    far_x = crest + np.concatenate([np.linspace(-outer, -120000.0, samples), np.linspace(120000.0, outer, samples)])
    near_x = crest + np.linspace(-40000.0, 40000.0, 161)
    print(f"# far field: 120-{outer / 1000:.0f} km from the crest, 1-19 km up")
    print("t_h,rms_w_far,rms_u_far,rms_w_near,linear_rms_w_far,linear_rms_w_near (m/s)")
    for path in paths[::args.every]:
        x, v, _, time = read_gas(path)
        dx, z = wrap(x[:, 0] - crest, period), x[:, 1]
        height = (z > 1000.0) & (z < 19000.0)
        far = height & (np.abs(dx) > 120000.0) & (np.abs(dx) < outer)
        near = height & (np.abs(dx) < 40000.0)
        rms = lambda a: float(np.sqrt(np.mean(a ** 2)))
        linear.advance(time, 5.0)
        print(f"{time / 3600:.2f},{rms(v[far, 1]):.4f},{rms(v[far, 0] - flow):.4f},{rms(v[near, 1]):.4f},"
              f"{rms(linear.w_field(far_x)[levels]):.4f},{rms(linear.w_field(near_x)[levels]):.4f}")


if __name__ == "__main__":
    main()
