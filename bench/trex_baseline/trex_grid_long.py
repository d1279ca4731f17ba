#!/usr/bin/python3
"""The grid model's nonlinear start-up (tools/nonlinear_transient.py) against
Long's steady flow, without an SPH run: what a model that follows the
start-up exactly scores in each window.

Per window (START END, s) the grid's w at its own points within --window of
the crest, below --top and above the terrain, over the grid's output times
in the window, binned 2 km by 500 m as trex_long_scores.py bins the
particles, against the steady references of tools/mountain_waves.py
(hydrostatic linear, Long's Boussinesq form, Long's density-scaled form):
correlation / relative rms error / peak ratio. Then the grid model's
momentum flux M(z)/M_L over the window and over each Long form's. Whether
the window has overturned isentropes is not checked here: the grid model's
own run prints the least static stability (N^2 + db/dz)/N^2 of each output
time, and a run that blew up is named in the header line.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_grid_long.py GRID.npz \\
        [--windows 10800 14400 14400 18000] [--window 40000] [--top 19000]

The channel, crest and ridge come from the grid model's own settings.
trex_grid_reference.py scores it at a run's particles instead; on the same
windows the two agree to about 0.003 (the particles sample the bins
nearly uniformly). Run from the repository root.
"""
import argparse
import json
import sys

import numpy as np

from revsph_tools.mountain_waves import bin_mean, pattern_metrics, wrap

sys.path.insert(0, "bench/trex_baseline")
from trex_grid_reference import BIN_X, BIN_Z, flux_text, grid_flux, steady_references  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("grid")
    p.add_argument("--windows", nargs="+", type=float, default=[10800.0, 14400.0])
    p.add_argument("--window", type=float, default=40000.0, help="|x - crest|, m")
    p.add_argument("--top", type=float, default=19000.0, help="top of the w bins, m")
    args = p.parse_args()
    if len(args.windows) % 2:
        raise SystemExit("trex_grid_long.py: --windows takes pairs START END (s)")
    data = np.load(args.grid)
    settings = json.loads(str(data["settings"]))
    times, x, z = data["times"], data["x"], data["z"]
    period, crest = settings["period"], settings["crest"]
    flow, height, half_width = settings["flow"], settings["height"], settings["half_width"]
    dx = wrap(x - crest, period)
    terrain = height * half_width ** 2 / (dx ** 2 + half_width ** 2)
    columns = np.abs(dx) <= args.window
    inside = columns[None, :] & (z[:, None] <= args.top) & (z[:, None] >= terrain[None, :])
    grid_x = np.broadcast_to(dx[None, :], inside.shape)[inside]
    grid_z = np.broadcast_to(z[:, None], inside.shape)[inside]
    references = steady_references(flow, height, half_width)
    reference_w = {name: form.vertical_velocity(grid_x, grid_z) for name, form in references.items()}
    ex = np.arange(-args.window, args.window + 1e-9, BIN_X)
    ez = np.arange(0.0, args.top + 1e-9, BIN_Z)
    print(f"# {args.grid}: N h_m/U from h_m = {height} m, U = {flow} m/s, ramp {settings.get('ramp_time', 0.0)} s"
          + (f"; the run ended early: {data['failure']}" if str(data["failure"]) else ""))
    for start, end in zip(args.windows[::2], args.windows[1::2]):
        indices = [i for i, t in enumerate(times) if start - 15.0 <= t <= end + 15.0]
        if not indices:
            print(f"# {start:.0f}-{end:.0f} s: no output time of the grid model")
            continue
        samples = [(times[i], grid_x, grid_z) for i in indices]
        binned_grid = bin_mean(samples, [data["w"][i].astype(float)[inside] for i in indices], ex, ez)
        print(f"# {start / 3600:.2f}-{end / 3600:.2f} h, {len(indices)} output times, below {args.top / 1000:.0f} km, "
              f"|x - crest| <= {args.window / 1000:.0f} km:")
        for name in references:
            binned_reference = bin_mean(samples, [reference_w[name]] * len(indices), ex, ez)
            ok = np.isfinite(binned_grid) & np.isfinite(binned_reference)
            metrics = pattern_metrics(binned_grid[ok], binned_reference[ok])
            print(f"against {name}: grid model {metrics[0]:.3f} / {metrics[1]:.3f} / {metrics[2]:.2f}")
        flux = grid_flux(data, indices, references, top=args.top)
        print(flux_text(flux, args.top))
    return 0


if __name__ == "__main__":
    sys.exit(main())
