#!/usr/bin/python3
"""Accuracy against cost for the T-REX baseline: the relative rms
error of w over the last hour, against the linear initial-value problem at
the same times and against the steady hydrostatic solution, plotted over
the run's wall time (left) and over the particle spacing (right), one
point per row of the resolution CSV written by bench/trex_resolution/trex_resolution.py.
With the self-convergence CSV of bench/trex_resolution/trex_self_convergence.py beside it,
the right panel also shows each spacing's discretisation part and the
residual left at dr -> 0.

    /usr/bin/python3 bench/trex_resolution/plot_trex_resolution.py [CSV=bench/results/trex_resolution.csv]
        [PNG=docs/figures/trex_resolution.png] [SELF_CONVERGENCE_CSV=bench/results/trex_self_convergence.csv]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "bench/results/trex_resolution.csv"
    png = sys.argv[2] if len(sys.argv) > 2 else "docs/figures/trex_resolution.png"
    with open(path, newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: -float(r["spacing_m"]))
    # A run that does not resolve the ridge has no start-up comparison worth
    # plotting (its correlation is near zero); it stays in the CSV.
    rows = [r for r in rows if float(r["startup_correlation"]) > 0.5]
    spacing = [float(r["spacing_m"]) for r in rows]
    wall = [float(r["wall_s"]) for r in rows]
    startup = [float(r["startup_rms_error"]) for r in rows]
    steady = [float(r["w_rms_error"]) for r in rows]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for axis, x, label in ((ax[0], wall, "wall time of the 4 h run [s]"), (ax[1], spacing, "particle spacing dr [m]")):
        axis.loglog(x, startup, "o-", label="against the linear start-up (same times)")
        axis.loglog(x, steady, "s--", label="against the steady hydrostatic solution")
        axis.set_xlabel(label)
        axis.set_ylabel("relative rms error of w, 3-4 h")
        axis.grid(True, which="both", alpha=0.3)
    for x, y, dr in zip(wall, startup, spacing):
        ax[0].annotate(f"{dr:g} m", (x, y), textcoords="offset points", xytext=(5, 5))
    # Reference slope: first order in dr through the finest point.
    ax[1].loglog(spacing, [startup[-1] * s / spacing[-1] for s in spacing], "k:", label="first order in dr")
    convergence = sys.argv[3] if len(sys.argv) > 3 else "bench/results/trex_self_convergence.csv"
    if os.path.exists(convergence):
        with open(convergence, newline="") as f:
            parts = list(csv.DictReader(f))
        points = [r for r in parts if r["spacing_m"] != "0"]
        ax[1].loglog([float(r["spacing_m"]) for r in points], [float(r["discretisation_part"]) for r in points],
                     "^-", color="C2", label="discretisation part (self-convergence)")
        floor = [float(r["residual"]) for r in parts if r["spacing_m"] == "0"]
        if floor:
            ax[1].axhline(floor[0], color="C2", ls=":", label="left at dr -> 0 (not the spacing)")
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=8)
    betas = ", ".join(sorted({r.get("background_pressure_fraction", "?") for r in rows}))
    fig.suptitle(f"T-REX baseline, support 5 dr, beta = {betas}: error of w against cost "
                 "(wall times on one thread, shared machine)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
