#!/usr/bin/python3
"""The zeroth-order error of the SPH gradient in a T-REX run: for every gas
particle a, E0_a = R |sum_b (m_b / rho_b) grad_a W_ab| over its neighbours b
(gas and walls, R the kernel support). It is 0 on any regular or uniformly
strained lattice of equal volumes. Where the neighbours' densities are
close to a's, the pair force a uniform pressure P exerts on a, which
should vanish, is about 2 P / (rho_a R) times E0 per unit mass: E0 measures
how far the particle arrangement is from one the SPH sums are exact on.

For every n-th snapshot of each run folder: the rms of E0 per 2 km layer
(1-3, 5-7, 9-11, 13-15, 17-19 km) and per band of distance from the crest
(km, negative upstream), as bench/trex_baseline/trex_short_waves.py bins
its band-passed w, and over the channel 1-19 km up. With --split X0 X1 Z0
Z1 (km from the crest, km up) it also splits E0 in that box into a smooth
part (the mean vector over 1 km x 1 km bins: the error a smoothly deformed
lattice has) and the rest (the particles' disorder about it).

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_gradient_error.py RUN_DIR [RUN_DIR ...]
        [--every 4] [--split 0 10 17 19]

The kernel (Wendland C2), its support, the spacing, the channel's length and
the crest come from each run's scene; the density is the snapshot's SPH
density. Run from the repository root.
"""
import argparse

import numpy as np
from scipy.spatial import cKDTree

from revsph_tools import revsph
from revsph_tools.mountain_waves import wrap
from revsph_tools.snapshot_scene import run_snapshots

LAYERS_KM = (1, 5, 9, 13, 17)
BANDS_KM = ((-40, -20), (-20, 0), (0, 10), (10, 20), (20, 40))


def wendland_c2_gradient_over_r(r, support):
    """W'(r)/r of the 2D Wendland C2 kernel with support R, 1/m^4."""
    q = r / support
    return 7.0 / (np.pi * support ** 2) * (-20.0 / support ** 2) * (1.0 - q) ** 3


def gradient_error(path, period, support):
    """Gas positions, the vector R sum_b V_b grad_a W_ab per gas particle, and the snapshot's time."""
    snapshot = revsph.read_snapshot(path)
    x = snapshot.x[:, :2]  # x and z (a 2D snapshot's third column is 0)
    # x periodic; z shifted into a box far taller than the channel (not periodic in effect).
    points = np.column_stack([np.mod(x[:, 0], period), x[:, 1] - x[:, 1].min()])
    pairs = cKDTree(points, boxsize=[period, 100.0 * (points[:, 1].max() + support)]).query_pairs(
        support, output_type="ndarray")
    a, b = pairs[:, 0], pairs[:, 1]
    separation = x[a] - x[b]
    separation[:, 0] = wrap(separation[:, 0], period)
    r = np.sqrt((separation ** 2).sum(axis=1))
    gradient = wendland_c2_gradient_over_r(r, support)[:, None] * separation
    volume = snapshot.mass / snapshot.density
    total = np.zeros_like(x)
    np.add.at(total, a, volume[b][:, None] * gradient)
    np.add.at(total, b, -volume[a][:, None] * gradient)
    gas = snapshot.kind == 0
    return x[gas], support * total[gas], snapshot.time


def split(x, error, crest, period, box):
    """rms of E0 in the box, of its 1 km x 1 km bin means, and of the rest."""
    x0, x1, z0, z1 = (1000.0 * value for value in box)
    offset = wrap(x[:, 0] - crest, period)
    inside = (offset >= x0) & (offset < x1) & (x[:, 1] >= z0) & (x[:, 1] < z1)
    if not inside.any():
        return np.nan, np.nan, np.nan
    values = error[inside]
    keys = np.floor(offset[inside] / 1000.0).astype(np.int64) * 100000 + np.floor(x[inside, 1] / 1000.0).astype(np.int64)
    _, bins = np.unique(keys, return_inverse=True)
    means = np.zeros((bins.max() + 1, 2))
    np.add.at(means, bins, values)
    means /= np.bincount(bins)[:, None]
    smooth = means[bins]
    rms = lambda v: float(np.sqrt(np.mean((v ** 2).sum(axis=1))))
    return rms(values), rms(smooth), rms(values - smooth)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--every", type=int, default=4, help="every n-th snapshot (the last always)")
    p.add_argument("--split", type=float, nargs=4, metavar=("X0", "X1", "Z0", "Z1"),
                   help="box (km from the crest, km up) whose E0 is split into smooth and disorder")
    args = p.parse_args()
    columns = [f"z{layer}_{layer + 2}_x{b0}_{b1}" for layer in LAYERS_KM for b0, b1 in BANDS_KM] + ["channel_1_19"]
    if args.split:
        columns += ["box_rms", "box_smooth", "box_disorder"]
    for run in args.runs:
        paths, scene = run_snapshots(run, "trex_gradient_error")
        if scene["kernel"].get("type", "wendland_c2") != "wendland_c2":
            raise SystemExit(f"trex_gradient_error: {run}: kernel {scene['kernel']['type']} (only wendland_c2)")
        period = float(scene["domain"]["size"][0])
        crest = float(scene["terrain"]["crest"])
        support = float(scene["kernel"]["support"]) * float(scene["particles"]["spacing"])
        print(f"# {run}: rms of E0 = R |sum_b V_b grad W_ab| of the gas; layers (km up) x bands (km from the crest)")
        print("t_h," + ",".join(columns))
        chosen = paths[::args.every]
        if chosen[-1] != paths[-1]:
            chosen.append(paths[-1])
        for path in chosen:
            x, error, time = gradient_error(path, period, support)
            offset = wrap(x[:, 0] - crest, period) / 1000.0
            z = x[:, 1] / 1000.0
            magnitude = np.sqrt((error ** 2).sum(axis=1))
            row = []
            for layer in LAYERS_KM:
                for b0, b1 in BANDS_KM:
                    inside = (z >= layer) & (z < layer + 2) & (offset >= b0) & (offset < b1)
                    row.append(np.sqrt(np.mean(magnitude[inside] ** 2)) if inside.any() else np.nan)
            inside = (z >= 1) & (z < 19)
            row.append(np.sqrt(np.mean(magnitude[inside] ** 2)))
            if args.split:
                row += split(x, error, crest, period, args.split)
            print(f"{time / 3600:.2f}," + ",".join(f"{value:.4f}" for value in row), flush=True)


if __name__ == "__main__":
    main()
