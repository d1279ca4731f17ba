#!/usr/bin/python3
"""The particle-scale noise of a T-REX run seen particle by particle: w and
u - U of every gas particle in a box of the channel, one dot each, at the
snapshots nearest the given times, one row of panels per time (w left,
u - U right, each on its own symmetric colour scale, the 98th percentile of
|value| in the box); with several run folders, the times of each in turn. Rows of particles moving against their neighbours
show as stripes one particle spacing thick.

    /usr/bin/python3 bench/trex_baseline/trex_rows.py RUN_DIR [RUN_DIR ...] --at 0.25 1.0 \
        --box 40,80,0,12 --plot PNG

--box: x0,x1,z0,z1 in km (x in the channel's own coordinates).
"""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from revsph import read_snapshot  # noqa: E402


def nearest(run, hours):
    paths = sorted(glob.glob(os.path.join(run, "*.h5")))
    if not paths:
        sys.exit(f"trex_rows: no snapshots in {run}")
    times = [read_snapshot(p).time for p in paths]
    return paths[int(np.argmin([abs(t - 3600.0 * hours) for t in times]))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--at", type=float, nargs="+", required=True, help="hours")
    parser.add_argument("--box", required=True, help="x0,x1,z0,z1 in km")
    parser.add_argument("--wind", type=float, default=20.0, help="U, m/s (default 20)")
    parser.add_argument("--plot", required=True)
    parser.add_argument("--dpi", type=int, default=60)
    args = parser.parse_args()
    x0, x1, z0, z1 = (1e3 * float(v) for v in args.box.split(","))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(run, hours) for run in args.runs for hours in args.at]
    figure, axes = plt.subplots(len(panels), 2, figsize=(13, 3.2 * len(panels)), squeeze=False)
    for row, (run, hours) in enumerate(panels):
        snapshot = read_snapshot(nearest(run, hours))
        gas = snapshot.kind == 0
        x, v = snapshot.x[gas, :2], snapshot.v[gas, :2]
        inside = (x[:, 0] > x0) & (x[:, 0] < x1) & (x[:, 1] > z0) & (x[:, 1] < z1)
        for column, (values, label) in enumerate([(v[:, 1], "w"), (v[:, 0] - args.wind, "u - U")]):
            scale = float(np.percentile(np.abs(values[inside]), 98)) or 1.0
            ax = axes[row, column]
            dots = ax.scatter(x[inside, 0] / 1e3, x[inside, 1] / 1e3, c=values[inside], s=6, cmap="RdBu_r",
                              vmin=-scale, vmax=scale)
            figure.colorbar(dots, ax=ax, label=f"{label} (m/s)")
            ax.set_title(f"{os.path.basename(os.path.normpath(run))}: {label} at {snapshot.time / 3600:.2f} h")
            ax.set_xlabel("x (km)")
            ax.set_ylabel("z (km)")
    figure.tight_layout()
    figure.savefig(args.plot, dpi=args.dpi)
    # A palette of 128 colours: the dots' colour scales survive, the file is a third the size.
    from PIL import Image
    Image.open(args.plot).convert("RGB").quantize(128).save(args.plot, optimize=True)
    print(f"trex_rows: {args.plot}")


if __name__ == "__main__":
    main()
