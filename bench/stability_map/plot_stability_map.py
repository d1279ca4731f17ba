#!/usr/bin/python3
"""The stability map from bench/results/stability_map.csv: per scene, a grid
of methods x resolutions (rows) against the Courant number dt c / R
(columns), each cell stable or coloured by the engine's failure cause and
labelled with the failure step and, below it, what the same run did with
the energy check off (w N: a particle entered the wall at step N; d N: left
the box; xF: finished silently with its energy multiplied by F); in the
lower panels, the largest relative energy change each run reached, against
the tolerance that stops a run.

    /usr/bin/python3 bench/stability_map/plot_stability_map.py [CSV=bench/results/stability_map.csv] [PNG=docs/figures/stability_map.png]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

TOLERANCE = 0.01  # time.energy_tolerance default, the line in the lower panels

# Outcome classes: index into the colour map.
OUTCOMES = [
    ("stable", "#4caf50"),
    ("energy blow-up", "#e53935"),
    ("particle entered the wall", "#fb8c00"),
    ("particle left the domain", "#8d6e63"),
    ("other failure", "#7e57c2"),
]


def outcome(row):
    if row["status"] == "stable":
        return 0
    cause = row["failure_cause"]
    for index, (name, _) in enumerate(OUTCOMES[1:-1], start=1):
        if cause.startswith(name):
            return index
    return len(OUTCOMES) - 1


def method_name(row):
    kernel = "Wendland C2" if row["kernel"] == "wendland_c2" else "cubic spline"
    return f"{row['integrator']}, {kernel}, R={float(row['support']):g}dr"


def unchecked_note(row):
    if not row.get("unchecked_status"):
        return ""
    if row["unchecked_status"] == "finished":
        ratio = float(row["unchecked_energy_ratio"])
        return f"x{ratio:.0f}" if ratio >= 10 else f"x{ratio:.1f}"
    cause = row["unchecked_cause"]
    letter = "w" if "wall" in cause else "d" if "domain" in cause else "?"
    return f"{letter}{row['unchecked_step']}"


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "bench/results/stability_map.csv"
    figure_path = sys.argv[2] if len(sys.argv) > 2 else "docs/figures/stability_map.png"
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    courants = sorted({float(r["courant"]) for r in rows})
    methods = list(dict.fromkeys(method_name(r) for r in rows))

    fig, axes = plt.subplots(2, len(scenes), figsize=(8.5 * len(scenes), 13), squeeze=False,
                             gridspec_kw={"height_ratios": [1.5, 1]})
    colours = ListedColormap([c for _, c in OUTCOMES])
    for column, scene in enumerate(scenes):
        selected = [r for r in rows if r["scene"] == scene]
        spacings = sorted({float(r["spacing_m"]) for r in selected}, reverse=True)
        labels, grid, text = [], [], []
        for method in methods:
            for spacing in spacings:
                cells, notes = [], []
                for courant in courants:
                    match = [r for r in selected if method_name(r) == method and float(r["spacing_m"]) == spacing
                             and float(r["courant"]) == courant]
                    if not match:
                        cells.append(float("nan"))
                        notes.append("")
                        continue
                    r = match[0]
                    cells.append(outcome(r))
                    notes.append("" if r["status"] == "stable" else r["failure_step"] + "\n" + unchecked_note(r))
                particles = next(r["particles"] for r in selected if float(r["spacing_m"]) == spacing)
                labels.append(f"{method}; dr {spacing:g} m ({particles})")
                grid.append(cells)
                text.append(notes)
        ax = axes[0][column]
        ax.imshow(grid, cmap=colours, vmin=-0.5, vmax=len(OUTCOMES) - 0.5, aspect="auto")
        for i, notes in enumerate(text):
            for j, note in enumerate(notes):
                if note:
                    ax.text(j, i, note, ha="center", va="center", fontsize=6, color="white", linespacing=0.9)
        ax.set_xticks(range(len(courants)))
        ax.set_xticklabels([f"{c:g}" for c in courants])
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels(labels, fontsize=7)
        # A line between methods.
        for k in range(1, len(methods)):
            ax.axhline(k * len(spacings) - 0.5, color="white", linewidth=2)
        until = selected[0]["until_s"]
        ax.set_title(f"{scene}, {until} s simulated: outcome (top: failure step; below: with the check off,\n"
                     "w/d N: into the wall / out of the box at step N, xF: ends silently with energy x F)", fontsize=9)
        ax.set_xlabel("courant = dt c / R")

        ax = axes[1][column]
        finest = spacings[-1]
        for method in methods:
            points = sorted((float(r["courant"]), float(r["energy_change_max"]), r["status"]) for r in selected
                            if method_name(r) == method and float(r["spacing_m"]) == finest)
            line, = ax.semilogy([p[0] for p in points], [max(p[1], 1e-12) for p in points], "-", label=method)
            failed = [p for p in points if p[2] == "failed"]
            ax.semilogy([p[0] for p in failed], [max(p[1], 1e-12) for p in failed], "x", color=line.get_color(), markersize=8)
        ax.axhline(TOLERANCE, color="k", linestyle="--", linewidth=1, label="tolerance (time.energy_tolerance)")
        ax.set_xlabel("courant = dt c / R")
        ax.set_ylabel("largest relative energy change")
        ax.set_title(f"{scene}, dr = {finest:g} m (x: the run failed there)", fontsize=10)
        ax.legend(fontsize=7)
    fig.legend(handles=[Patch(color=c, label=name) for name, c in OUTCOMES], loc="upper center",
               ncol=len(OUTCOMES), fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    os.makedirs(os.path.dirname(figure_path) or ".", exist_ok=True)
    fig.savefig(figure_path, dpi=100)
    print(figure_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
