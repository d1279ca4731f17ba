#!/usr/bin/python3
"""Error against wall time per method, with the Pareto front marked, from
bench/results/method_accuracy.csv (bench/method_accuracy/method_accuracy.sh).

    /usr/bin/python3 bench/method_accuracy/plot_method_accuracy.py [CSV] [FIGURE.png]

One panel per scene: every run a point (rms position error against the
reference at the fixed time, against wall time), the runs of one method
joined in order of their step count. The Pareto front (no other run is both
faster and more accurate) is drawn as a step line and its runs ringed; the
reference's own error (against its twice finer twin) is the dotted floor.
A run whose error is below its reference's own error is not resolved by
the reference: it is drawn at that floor with a downward triangle and
counts at the floor for the Pareto front.
A dashed red step line is the front of the reversible (lattice) runs alone.
Also prints, per scene, the Pareto runs as a markdown table.
"""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

source = sys.argv[1] if len(sys.argv) > 1 else "bench/results/method_accuracy.csv"
figure_path = sys.argv[2] if len(sys.argv) > 2 else "docs/figures/method_accuracy.png"
rows = [r for r in csv.DictReader(open(source))]
scenes = list(dict.fromkeys(r["scene"] for r in rows))


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def pareto(points):
    """Runs no other run beats in both wall time and error."""
    ordered = sorted(points, key=lambda p: (p[0], p[1]))
    front, best = [], math.inf
    for point in ordered:
        if point[1] < best:
            front.append(point)
            best = point[1]
    return front


fig, axes = plt.subplots(1, len(scenes), figsize=(7.5 * len(scenes), 6.2), squeeze=False)
markers = "osD^v<>pPX*h"
for panel, scene in zip(axes[0], scenes):
    mine = [r for r in rows if r["scene"] == scene]
    methods = list(dict.fromkeys(r["method"] for r in mine))
    points = []
    for index, method in enumerate(methods):
        runs = sorted((r for r in mine if r["method"] == method), key=lambda r: int(r["steps"]))
        xs = [number(r["wall_seconds"]) for r in runs]
        ys = [max(number(r["position_error_rms_m"]), number(r["reference_error_rms_m"])) for r in runs]
        floored = [(x, y) for x, y, r in zip(xs, ys, runs) if number(r["position_error_rms_m"]) < number(r["reference_error_rms_m"])]
        if floored:
            panel.scatter([f[0] for f in floored], [f[1] for f in floored], marker="v", s=70, color="grey", zorder=5)
        good = [(x, y, r) for x, y, r in zip(xs, ys, runs) if math.isfinite(y) and y > 0]
        if not good:
            continue
        panel.plot([g[0] for g in good], [g[1] for g in good], marker=markers[index % len(markers)],
                   color=plt.cm.tab20(index % 20),
                   linestyle="-" if "double" not in method else "--", label=method.replace(";", ","))
        points += [(x, y, method, r) for x, y, r in good]
    front = pareto([(p[0], p[1], p[2], p[3]) for p in points])
    panel.step([p[0] for p in front], [p[1] for p in front], where="post", color="black", linewidth=1.0, alpha=0.6)
    panel.scatter([p[0] for p in front], [p[1] for p in front], s=160, facecolors="none", edgecolors="black",
                  label="Pareto front")
    reversible_front = pareto([p for p in points if p[3]["reversible"] == "True"])
    panel.step([p[0] for p in reversible_front], [p[1] for p in reversible_front], where="post", color="tab:red",
               linewidth=1.0, linestyle="--", alpha=0.7, label="Pareto front of the reversible runs")
    # The floor of the scene's own model (the "int64 leapfrog" rows); kernel
    # and density variants have references of their own (table below).
    floor = [number(r["reference_error_rms_m"]) for r in mine if r["method"] == "int64 leapfrog"]
    if floor and floor[0] > 0:
        panel.axhline(floor[0], color="grey", linestyle=":", label="its reference's own error (scene's default model)")
    panel.set_xscale("log")
    panel.set_yscale("log")
    panel.set_xlabel("wall time, s (1 thread, median)")
    panel.set_ylabel("rms position error of the fluid at T against the double_double reference, m")
    horizon = mine[0]["time_s"]
    particles = f", {mine[0]['particles']} particles" if mine[0].get("particles") else ""
    panel.set_title(f"{scene}{particles}: positions at T = {horizon} s, n = {min(int(r['steps']) for r in mine)} to "
                    f"{max(int(r['steps']) for r in mine)} steps", fontsize=10)
    panel.grid(True, which="both", alpha=0.3)
    panel.legend(fontsize=7, loc="best")
    print(f"\n{scene}: Pareto front of the reversible (lattice) runs: "
          + ", ".join(f"{p[2].replace(';', ',')} n = {p[3]['steps']}" for p in reversible_front))
    print(f"\n{scene}: Pareto front (fastest first)\n")
    print("| method | steps | wall s | rms error m | energy change |")
    print("|---|---|---|---|---|")
    for x, y, method, r in front:
        shown = f"< {y:.1e}" if number(r["position_error_rms_m"]) < number(r["reference_error_rms_m"]) else f"{y:.3e}"
        print(f"| {method.replace(';', ',')} | {r['steps']} | {x:.3f} | {shown} | {number(r['energy_change_max']):.2e} |")
for scene in scenes:
    mine = [r for r in rows if r["scene"] == scene]
    counts = sorted({int(r["steps"]) for r in mine})
    print(f"\n{scene}: rms position error at T (m) / wall time (s), by step count\n")
    print("| method | " + " | ".join(f"n = {n}" for n in counts) + " | largest energy change |")
    print("|---|" + "---|" * (len(counts) + 1))
    for method in dict.fromkeys(r["method"] for r in mine):
        cells = []
        energy = 0.0
        for n in counts:
            found = [r for r in mine if r["method"] == method and int(r["steps"]) == n]
            if not found:
                cells.append("")
                continue
            r = found[0]
            energy = max(energy, number(r["energy_change_max"]))
            error = number(r['position_error_rms_m'])
            floor = number(r['reference_error_rms_m'])
            shown = f"< {floor:.1e}" if error < floor else f"{error:.2e}"
            cells.append(f"{shown} / {number(r['wall_seconds']):.2f}")
        print(f"| {method.replace(';', ',')} | " + " | ".join(cells) + f" | {energy:.1e} |")
    print(f"\nreference's own error (rms against its twice finer twin): "
          + ", ".join(sorted({r['reference_error_rms_m'] for r in mine})) + " m")
fig.tight_layout()
fig.savefig(figure_path, dpi=110)
print(f"\nwrote {figure_path}")
