#!/usr/bin/python3
"""Where a well-balanced atmosphere run's pair force pulls: the share of gas
particles whose pair pressure P - beta B(z) is negative (SPH's tensile
regime), by height layer, for every n-th snapshot; beside each share the
least pair pressure in units of the margin (1 - beta) B(z) (1 at rest,
0 where a wave's low pressure has used the margin up).

B(z) = p0 exp(-z/H), p0 = rho0 R T and H = R T/g of the scene's isothermal
atmosphere (a sounding's B(z) is not modelled here: such runs are refused).

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_tension.py RUN_DIR [--every 4]

Run from the repository root.
"""
import argparse

import numpy as np

from revsph_tools import revsph
from revsph_tools.snapshot_scene import run_snapshots

LAYERS_KM = ((0, 4), (4, 8), (8, 12), (12, 16), (16, 19))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--every", type=int, default=4)
    args = parser.parse_args()
    paths, scene = run_snapshots(args.run, "trex_tension.py")
    initial, material = scene.get("initial", {}), scene.get("material", {})
    if initial.get("stratification") != "isothermal":
        raise SystemExit(f"trex_tension.py: {args.run} is not an isothermal atmosphere run")
    beta = float(material.get("background_pressure_fraction", 0.0))
    if not 0.0 < beta < 1.0:
        raise SystemExit(f"trex_tension.py: {args.run} has beta = {beta}: no margin to measure")
    gas_constant, temperature = float(material["gas_constant"]), float(initial["temperature"])
    gravity = -float(scene["gravity"]["acceleration"][-1])
    ground = float(material["density"]) * gas_constant * temperature
    scale_height = gas_constant * temperature / gravity
    print(f"# {args.run}: beta {beta}; per layer (km): share of the gas with P < beta B(z), and the least "
          f"(P - beta B) / ((1 - beta) B)")
    print("t_h," + ",".join(f"share_{lo}_{hi}_km,least_{lo}_{hi}_km" for lo, hi in LAYERS_KM))
    for path in paths[:: args.every]:
        snapshot = revsph.read_snapshot(path)
        gas = snapshot.kind == 0
        height, pressure = snapshot.x[gas][:, 1], snapshot.pressure[gas]
        background = ground * np.exp(-height / scale_height)
        margin = (pressure - beta * background) / ((1.0 - beta) * background)
        cells = []
        for lo, hi in LAYERS_KM:
            layer = (height >= lo * 1e3) & (height < hi * 1e3)
            cells.append(f"{np.mean(margin[layer] < 0.0):.4f},{margin[layer].min():+.2f}")
        print(f"{snapshot.time / 3600:.2f}," + ",".join(cells))


if __name__ == "__main__":
    main()
