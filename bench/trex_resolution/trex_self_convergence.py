#!/usr/bin/python3
"""Self-convergence of the T-REX w field: runs at three particle
spacings compared with each other, so that the discretisation error can be
told apart from what no spacing removes.

In each run, w is binned as in tools/mountain_waves.py (within 40 km of
the crest, below the sponge, averaged over the snapshots of one window),
and so is linear theory's start-up taken at the same particles. Their
difference, the residual r(dr), is free of where each lattice happens to
sample the wave. With r(dr) = r* + C dr^p, the residuals of neighbouring
spacings give the order p, and r* (Richardson's extrapolation) is what
would be left at dr -> 0. All figures are relative to the rms of the
linear w.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_resolution/trex_self_convergence.py START_S END_S \\
        COARSE_DIR:DR FINE_DIR:DR FINEST_DIR:DR [--bin-z 1000] [--height 100] [--csv F]

--csv writes spacing_m, residual, discretisation_part per run and the
extrapolated residual as spacing 0 (read by bench/trex_resolution/plot_trex_resolution.py).

The bins are 1 km deep by default so that the 1000 m run has particles in
each of them.
"""
import argparse
import math
import os
import sys

import numpy as np

from revsph_tools.mountain_waves import bin_mean, snapshots_between, transient_w_at, window_samples

CREST, PERIOD, SPONGE_BOTTOM, WINDOW = 200000.0, 400000.0, 19000.0, 40000.0


def binned_residual(run, start, end, ex, ez, settings):
    """The binned residual (model w minus the linear start-up's at the same
    particles), the linear w binned alike, the residual's particle-scale
    noise and the snapshot count. The noise: half the rms difference of the
    residuals of the even- and odd-numbered particles, each bin's mean over
    half its particles (the signal cancels in the residual, so what is left
    is what the particles' scatter puts into a full bin's mean)."""
    paths = snapshots_between(run, start, end)
    if not paths:
        sys.exit(f"trex_self_convergence.py: {run}: no snapshots in {start}-{end} s")
    samples, w_values = window_samples(paths, CREST, PERIOD, WINDOW, SPONGE_BOTTOM)
    linear_values = transient_w_at(settings, samples)[0]
    differences = [w - linear for w, linear in zip(w_values, linear_values)]
    residual = bin_mean(samples, differences, ex, ez)
    halves = []
    for parity in (0, 1):
        pick = [slice(parity, None, 2)] * len(samples)
        halves.append(bin_mean([(t, dx[p], z[p]) for (t, dx, z), p in zip(samples, pick)],
                               [d[p] for d, p in zip(differences, pick)], ex, ez))
    good = np.isfinite(halves[0]) & np.isfinite(halves[1])
    noise = 0.5 * rms(halves[0][good] - halves[1][good])
    return residual, bin_mean(samples, linear_values, ex, ez), noise, len(samples)


def rms(field):
    return math.sqrt(float(np.mean(field ** 2)))


def order_from(ratio, coarse, fine, finest):
    """p with (coarse^p - fine^p) / (fine^p - finest^p) = ratio, by bisection on [0.05, 8]."""
    def f(p):
        return (coarse ** p - fine ** p) / (fine ** p - finest ** p) - ratio
    low, high = 0.05, 8.0
    if f(low) * f(high) > 0:
        return float("nan")
    for _ in range(100):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if f(low) * f(middle) > 0 else (low, middle)
    return 0.5 * (low + high)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("start", type=float)
    p.add_argument("end", type=float)
    p.add_argument("runs", nargs=3, metavar="DIR:DR", help="three runs, coarse to fine, each with its spacing in m")
    p.add_argument("--bin-x", type=float, default=2000.0)
    p.add_argument("--bin-z", type=float, default=1000.0)
    p.add_argument("--height", type=float, default=100.0, help="h_m of the runs, m (for the linear start-up)")
    p.add_argument("--csv", help="write the residuals and discretisation parts here")
    args = p.parse_args()
    ex = np.arange(-WINDOW, WINDOW + 1e-9, args.bin_x)
    ez = np.arange(0.0, SPONGE_BOTTOM + 1e-9, args.bin_z)
    settings = argparse.Namespace(flow=20.0, height=args.height, half_width=10000.0, crest=CREST, period=PERIOD,
                                  sponge_bottom=SPONGE_BOTTOM, sponge_rate=0.005, window=WINDOW, bin_x=args.bin_x)
    residuals, linears, spacings, noises = [], [], [], []
    for item in args.runs:
        run, _, spacing = item.rpartition(":")
        if not run:
            sys.exit(f"trex_self_convergence.py: '{item}': give DIR:DR, the run folder and its spacing in m")
        residual, linear, noise, snapshots = binned_residual(run, args.start, args.end, ex, ez, settings)
        residuals.append(residual)
        linears.append(linear)
        noises.append(noise)
        spacings.append(float(spacing))
        print(f"# {run}: dr {float(spacing):g} m, {snapshots} snapshots")
    good = np.all([np.isfinite(r) for r in residuals], axis=0)
    coarse, fine, finest = (r[good] for r in residuals)
    scale = rms(linears[2][good])
    print(f"bins {args.bin_x:g} m x {args.bin_z:g} m, {good.sum()} of {good.size} with particles in every run; "
          f"rms linear w {scale:.4g} m/s")
    for residual, spacing, noise in zip((coarse, fine, finest), spacings, noises):
        print(f"dr {spacing:g} m: |r| = |w - w_linear| / |w_linear| {rms(residual) / scale:.4f}, "
              f"of it particle-scale noise {noise / scale:.4f}")
    upper, lower = rms(coarse - fine), rms(fine - finest)
    print(f"|r({spacings[0]:g}) - r({spacings[1]:g})|: {upper / scale:.4f} "
          f"(noise alone: {math.hypot(noises[0], noises[1]) / scale:.4f})")
    print(f"|r({spacings[1]:g}) - r({spacings[2]:g})|: {lower / scale:.4f} "
          f"(noise alone: {math.hypot(noises[1], noises[2]) / scale:.4f})")
    order = order_from(upper / lower, *spacings)
    print(f"order p from the three: {order:.2f}")
    if math.isfinite(order):
        constant = (fine - finest) / (spacings[1] ** order - spacings[2] ** order)
        extrapolated = finest - constant * spacings[2] ** order
        parts = [rms(constant) * spacing ** order / scale for spacing in spacings]
        for spacing, part in zip(spacings, parts):
            print(f"dr {spacing:g} m: discretisation part |C dr^p| {part:.4f}")
        print(f"extrapolated residual |r*| (dr -> 0): {rms(extrapolated) / scale:.4f}")
        if args.csv:
            with open(args.csv, "w") as out:
                out.write("spacing_m,residual,discretisation_part\n")
                for residual, spacing, part in zip((coarse, fine, finest), spacings, parts):
                    out.write(f"{spacing:g},{rms(residual) / scale:.4f},{part:.4f}\n")
                out.write(f"0,{rms(extrapolated) / scale:.4f},0\n")


if __name__ == "__main__":
    main()
