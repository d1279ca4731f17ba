#!/usr/bin/python3
"""The regime chart of the T-REX runs: for each run folder, N h_m/U at the
ground (the isothermal N = g/sqrt(cp T), or a sounding's N and U at z = 0),
and for every snapshot the particle-scale noise of w and the rms of w over
the gas 1-19 km up (the measure of trex_grid_noise.py), m/s; a run that
failed (a *_failed.h5 snapshot) ends at the failure's time. Prints the
table as CSV; with --plot, a three-panel PNG: the noise over rms w against
time, one line per run; against N h_m/U the time each run reached, and
its noise over rms w at 1, 2 and 4 h.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_regime.py RUN_DIR... [--plot PNG]

Run from the repository root.
"""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from trex_grid_noise import grid_noise  # noqa: E402

from revsph_tools import revsph  # noqa: E402
from revsph_tools.mountain_waves import read_gas  # noqa: E402
from revsph_tools.snapshot_scene import scene_of  # noqa: E402


def ground_ratio(scene):
    """N h_m / U at the ground, and a label for the atmosphere."""
    g = abs(scene["gravity"]["acceleration"][-1])
    material = scene["material"]
    gamma, gas_constant = material.get("gamma", 1.4), material.get("gas_constant", 287.05)
    cp = gamma * gas_constant / (gamma - 1.0)
    height = scene["terrain"].get("height", 100.0)
    sounding = scene.get("sounding")
    if sounding is None:
        temperature = scene["initial"].get("temperature", 250.0)
        return height * g / np.sqrt(cp * temperature) / scene["flow"]["velocity"], "isothermal"
    (z0, t0, *u0), (z1, t1, *_) = sounding["levels"][:2]
    if sounding.get("variable", "temperature") == "potential_temperature":
        sys.exit("a theta sounding's N at the ground is not implemented here")
    n2 = g / t0 * ((t1 - t0) / (z1 - z0) + g / cp)
    return height * np.sqrt(n2) / (u0[0] if u0 else scene["flow"]["velocity"]), "sounding"


def run_table(folder):
    paths = sorted(glob.glob(os.path.join(folder, "*_0*.h5")))
    if not paths:
        sys.exit(f"no snapshots in {folder}")
    scene = scene_of(revsph.read_snapshot(paths[0]))
    ratio, atmosphere = ground_ratio(scene)
    spacing, period = scene["particles"]["spacing"], scene["domain"]["size"][0]
    rows = []
    for path in paths:
        x, v, _, time = read_gas(path)
        if time == 0.0:
            continue  # the start, before the flow has made any w
        noise = grid_noise(x, v[:, 1], spacing, period)
        inside = (x[:, 1] > 1000.0) & (x[:, 1] < 19000.0)
        rows.append((time / 3600.0, float(np.sqrt(np.mean(noise[inside] ** 2))), float(np.sqrt(np.mean(v[inside, 1] ** 2))),
                     path.endswith("_failed.h5")))
    return {"folder": folder, "ratio": ratio, "height": scene["terrain"].get("height", 100.0), "atmosphere": atmosphere,
            "rows": rows, "failed": any(row[3] for row in rows)}


def value_at(run, hours):
    """noise / rms w at the snapshot nearest `hours`, or None past the run's end."""
    times = np.array([row[0] for row in run["rows"]])
    if hours > times.max() + 0.05:
        return None
    row = run["rows"][int(np.argmin(np.abs(times - hours)))]
    return row[1] / row[2] if row[2] > 0 else None


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(16, 4.8))
    for run in sorted(runs, key=lambda r: r["ratio"]):
        rows = [row for row in run["rows"] if row[2] > 0]
        label = f"N h/U = {run['ratio']:.2f} ({run['height']:.0f} m, {run['atmosphere']})"
        line, = left.semilogy([r[0] for r in rows], [r[1] / r[2] for r in rows], marker=".", label=label)
        if run["failed"]:
            left.plot(rows[-1][0], rows[-1][1] / rows[-1][2], "x", color=line.get_color(), markersize=12, mew=2)
    left.set_xlabel("t (h)")
    left.set_ylabel("particle-scale noise of w / rms w, 1-19 km")
    left.set_title("noise against time (x: the run failed)")
    left.legend(fontsize=8)
    for run in runs:
        reached = max(row[0] for row in run["rows"])
        marker = "x" if run["failed"] else "s"
        middle.semilogx(run["ratio"], reached, marker, color="red" if run["failed"] else "black", markersize=9, mew=2)
        middle.annotate(f"{reached:.2f} h" + (" (failed)" if run["failed"] else ""), (run["ratio"], reached),
                        textcoords="offset points", xytext=(6, 4), fontsize=8)
    middle.axvline(0.85, color="grey", linestyle=":")
    middle.set_xlabel("N h_m / U at the ground")
    middle.set_ylabel("simulated time reached (h), of 4 h")
    middle.set_ylim(0, 4.6)
    middle.set_title("how long the run holds (dotted: overturning, about 0.85)")
    for hours, marker in ((1, "o"), (2, "^"), (4, "v")):
        points = [(run["ratio"], value_at(run, hours)) for run in runs]
        points = [p for p in points if p[1] is not None]
        right.loglog([p[0] for p in points], [p[1] for p in points], marker, label=f"at {hours} h")
    right.axvline(0.85, color="grey", linestyle=":")
    right.set_xlabel("N h_m / U at the ground")
    right.set_ylabel("particle-scale noise of w / rms w")
    right.set_title("noise against N h_m/U (runs that reached the time)")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=85)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--plot")
    args = parser.parse_args()
    runs = [run_table(folder) for folder in args.runs]
    print("run,atmosphere,h_m,N_h_over_U,t_h,noise_w,rms_w,noise_over_rms_w,failed")
    for run in runs:
        for time, noise, rms, failed in run["rows"]:
            print(f"{os.path.basename(os.path.normpath(run['folder']))},{run['atmosphere']},{run['height']:.1f},{run['ratio']:.3f},"
                  f"{time:.2f},{noise:.4f},{rms:.4f},{noise / rms if rms > 0 else 0:.4f},{int(failed)}")
    if args.plot:
        plot(runs, args.plot)


if __name__ == "__main__":
    main()
