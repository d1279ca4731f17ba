#!/usr/bin/python3
"""Charts from the bench CSVs: the scaling curve (time per step against N,
log-log, with the O(N) line), the forward-back divergence of plain
double against the lattice, and the sound-wave frequency error against
resolution and support.

    /usr/bin/python3 bench/speed/plot_bench.py [RESULTS=bench/results] [FIGURES=docs/figures]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "bench/results"
    figures = sys.argv[2] if len(sys.argv) > 2 else "docs/figures"
    os.makedirs(figures, exist_ok=True)

    scaling = os.path.join(results, "scaling.csv")
    if os.path.exists(scaling):
        data = rows(scaling)
        n = [int(r["particles"]) for r in data]
        per_step = [float(r["wall_seconds"]) / int(r["steps"]) for r in data]
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        ax[0].loglog(n, per_step, "o-", label="revsph int64, 2 threads")
        ax[0].loglog(n, [per_step[-2] * x / n[-2] for x in n], "k--", label="O(N)")
        ax[0].set_xlabel("particles N")
        ax[0].set_ylabel("wall time per step [s]")
        ax[0].legend()
        ax[1].semilogx(n, [float(r["particle_steps_per_second"]) / 1e6 for r in data], "o-")
        ax[1].set_xlabel("particles N")
        ax[1].set_ylabel("M particle-steps / s")
        ax[1].set_ylim(bottom=0)
        fig.suptitle("perturbed_box, ~32 neighbours, 2D periodic gas")
        fig.tight_layout()
        fig.savefig(os.path.join(figures, "scaling.png"), dpi=100)
        print(os.path.join(figures, "scaling.png"))

    divergence = os.path.join(results, "double_divergence.csv")
    if os.path.exists(divergence):
        data = rows(divergence)
        fig, ax = plt.subplots(figsize=(7, 4.2))
        for width, style in (("double", "o-"), ("int64", "s-")):
            sel = [r for r in data if r["width"] == width]
            steps = [int(r["steps"]) for r in sel]
            # Plot zeros at the floor so the exact lattice shows.
            err = [max(float(r["max_position_diff_m"]), 1e-18) for r in sel]
            ax.semilogy(steps, err, style, label=f"{width}" + (" (exact: 0, drawn at 1e-18)" if width == "int64" else ""))
        ax.set_xlabel("steps each way")
        ax.set_ylabel("largest position error after the roundtrip [m]")
        ax.set_title("dam_break_coarse: forward N, flip, N back")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(figures, "double_divergence.png"), dpi=100)
        print(os.path.join(figures, "double_divergence.png"))

    acoustic = os.path.join(results, "acoustic_frequency.csv")
    if os.path.exists(acoustic):
        data = rows(acoustic)
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        for kernel, style in (("wendland_c2", "o"), ("cubic_spline", "s")):
            for panel, prefix, key in ((0, "resolution_", "particles"), (1, "support_", "support_spacings")):
                sel = [r for r in data if r["kernel"] == kernel and r["label"].startswith(prefix)]
                x = [float(r[key]) / (16 if key == "particles" else 1) for r in sel]
                ax[panel].plot(x, [100 * float(r["relative_error"]) for r in sel], style + "-", mfc="none",
                               label=f"{kernel} measured")
                ax[panel].plot(x, [100 * (float(r["discrete_hz"]) / float(r["analytic_hz"]) - 1) for r in sel], "k+",
                               ms=10, label="discrete SPH dispersion" if panel == 0 and kernel == "wendland_c2" else None)
        ax[0].set_xscale("log", base=2)
        ax[0].set_xlabel("particles per wavelength (R = 3.2 dr)")
        ax[1].set_xlabel("support R / dr (64 per wavelength)")
        for a in ax:
            a.axhline(0, color="0.5", lw=0.8)
            a.set_ylabel("frequency error against c / L [%]")
        ax[0].legend(fontsize=8)
        ax[1].set_ylim(-12, 12)
        ax[1].set_title("cubic spline at R = 5 dr: unstable, off scale", fontsize=9)
        fig.suptitle("acoustic_box: standing sound wave in air, f = c / L = 341.6 Hz")
        fig.tight_layout()
        fig.savefig(os.path.join(figures, "acoustic_frequency.png"), dpi=100)
        print(os.path.join(figures, "acoustic_frequency.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
