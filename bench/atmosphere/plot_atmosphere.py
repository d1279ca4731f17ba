#!/usr/bin/env python3
"""Charts of the atmosphere results from bench/results/:
  atmosphere_rest_timeseries.csv  -> docs/figures/atmosphere_rest_speed.png
      (the time series of `build/revsph run cases/atmosphere_rest.toml`)
  gravity_wave_modes_*.csv        -> docs/figures/gravity_wave_dispersion.png
      (bench/atmosphere/gravity_wave_modes.sh TAG ...)
Usage: /usr/bin/python3 bench/atmosphere/plot_atmosphere.py
"""
import csv
import glob
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
results = os.path.join(root, "bench", "results")
figures = os.path.join(root, "docs", "figures")


def rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def rest_speed():
    path = os.path.join(results, "atmosphere_rest_timeseries.csv")
    if not os.path.exists(path):
        return
    data = rows(path)
    t = np.array([float(r["time_s"]) for r in data]) / 3600.0
    v = np.array([float(r["max_speed_m_per_s"]) for r in data])
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.semilogy(t, v, "k-", lw=1, label="max |v| of the gas (revsph, dr = 500 m, support 5 dr, beta = 0.995, density-matched)")
    ax.axhline(1e-4, color="r", lw=1, ls="--", label="acceptance: 1e-4 m/s")
    ax.set_xlabel("simulated time (h)")
    ax.set_ylabel("max |v - U| (m/s)")
    ax.set_ylim(1e-8, 1e-2)
    ax.set_title("atmosphere_rest: isothermal 250 K column at rest, 4 h")
    ax.legend(loc="upper right", fontsize=8)
    fig.savefig(os.path.join(figures, "atmosphere_rest_speed.png"), dpi=110, bbox_inches="tight")


# Readable names of the bench/atmosphere/gravity_wave_modes.sh tags.
labels = {"wellbalanced1": "support 4 dr, beta 1", "support5": "support 5 dr, beta 1",
          "support5_b995_matched": "support 5 dr, beta 0.995, matched (the scenes')",
          "support5_b998_matched": "support 5 dr, beta 0.998, matched"}


def dispersion():
    paths = sorted(glob.glob(os.path.join(results, "gravity_wave_modes_*.csv")))
    if not paths:
        return
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for path, marker in zip(paths, "os^vD"):
        data = rows(path)
        tag = labels.get(data[0]["tag"], data[0]["tag"])
        ratio = np.array([float(r["k_over_m"]) for r in data])
        measured = np.array([float(r["omega_measured"]) for r in data])
        theory = np.array([float(r["omega_anelastic"]) for r in data])
        left.loglog(theory, measured, marker, label=tag, mfc="none")
        right.semilogx(ratio, 100 * (measured / theory - 1), marker, label=tag, mfc="none")
    span = np.array([5e-4, 3e-2])
    left.loglog(span, span, "k-", lw=0.8, label="omega = theory")
    left.set_xlabel("anelastic omega (1/s)")
    left.set_ylabel("measured omega (1/s)")
    left.legend(fontsize=8)
    right.axhspan(-5, 5, color="0.9", label="+-5%")
    right.axhline(0, color="k", lw=0.8)
    right.set_xlabel("k / m")
    right.set_ylabel("frequency error (%)")
    right.legend(fontsize=8)
    fig.suptitle("gravity_wave_modes: measured frequency against omega^2 = N^2 k^2/(k^2 + m^2 + 1/4H^2)")
    fig.savefig(os.path.join(figures, "gravity_wave_dispersion.png"), dpi=110, bbox_inches="tight")


if __name__ == "__main__":
    os.makedirs(figures, exist_ok=True)
    rest_speed()
    dispersion()
