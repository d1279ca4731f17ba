#!/usr/bin/python3
"""A T-REX run beside the grid model's nonlinear start-up
(tools/nonlinear_transient.py) of the same channel and ridge.

Per snapshot time the two share: the rms of w at horizontal wavelengths of
3-16 km over the near lee (0-20 km behind the crest) per 2 km layer (as
trex_short_waves.py bins the particles: 250 m by 1 km cells), for the run
and for the grid model. Then per window (START END, s): the run's w
against the grid model's at the particles within --window of the crest
and below the sponge, binned 2 km by 500 m over the window's snapshots
(correlation / relative rms error / peak ratio, as trex_long_scores.py),
and both against the steady references of tools/mountain_waves.py
(hydrostatic linear, Long's Boussinesq form with the growth exp(z/2H),
Long's density-scaled form) at the same particles: the grid model's score
is what a model that follows the nonlinear start-up exactly scores there.
Last, the grid model's momentum flux M(z)/M_L over the window, and over
each Long form's.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_grid_reference.py RUN_DIR GRID.npz \\
        [--windows 7200 10800 10800 14400] [--every 2] [--seeded GRID_SEEDED.npz]

--seeded adds the band of a second grid model run (--seed-amplitude at
--seed-time) beside the first's: whether the wave field amplifies short
waves of the size the run carries.

The crest, channel length and ridge height come from the run's scene; the
grid model must have been run for the same ones (checked). Run from the
repository root.
"""
import argparse
import json
import sys

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from revsph_tools.mountain_waves import RHO0, Linear, band_pass, LongForm, bin_mean, pattern_metrics, read_gas, window_samples, wrap
from revsph_tools.snapshot_scene import run_snapshots

sys.path.insert(0, "bench/trex_baseline")
from trex_short_waves import CELL_X, CELL_Z, short_wave_field  # noqa: E402

LAYERS_KM = (1, 5, 9, 13, 15, 17)
SHORTEST, LONGEST = 3000.0, 16000.0
BIN_X, BIN_Z = 2000.0, 500.0


def grid_band(w, x, z, period, crest):
    """The grid's w filtered to the band, on 250 m columns from crest - period/2 and 1 km rows."""
    band = band_pass(w, x[1] - x[0], SHORTEST, LONGEST, axis=1)
    # onto the particles' cells: columns of 250 m from crest - period/2, rows of 1 km
    offset = wrap(x - crest, period) + 0.5 * period
    columns, rows = int(round(period / CELL_X)), int(np.ceil(z.max() / CELL_Z))
    ix = np.clip((offset / CELL_X).astype(int), 0, columns - 1)
    iz = np.clip((z / CELL_Z).astype(int), 0, rows - 1)
    total, count = np.zeros((columns, rows)), np.zeros((columns, rows))
    cells = (ix[None, :], iz[:, None])  # every grid point's cell, broadcast over the grid
    np.add.at(total, cells, band)
    np.add.at(count, cells, 1.0)
    return np.where(count > 0, total / np.maximum(count, 1.0), 0.0)


def near_lee_layers(field, period):
    """rms per 2 km layer starting at LAYERS_KM, over 0-20 km behind the crest."""
    centre = int(round(0.5 * period / CELL_X))
    lee = field[centre:centre + int(round(20000.0 / CELL_X))]
    return [float(np.sqrt(np.mean(lee[:, bottom:bottom + 2] ** 2))) for bottom in LAYERS_KM]


def interpolator(w, x, z, period):
    """w at (x, z) points, x periodic."""
    xs = np.concatenate([x, [x[0] + period]])
    ws = np.concatenate([w, w[:, :1]], axis=1)
    grid = RegularGridInterpolator((z, xs), ws, bounds_error=False, fill_value=None)
    return lambda px, pz: grid(np.column_stack([pz, px % period]))


def grid_flux(data, indices, references, top=19000.0):
    """The grid model's M(z) = integral of rho_bar u' w dx over M_L = -(pi/4) rho0 N U h_m^2, averaged over
    the snapshots at `indices`, on 500 m levels from 1 km to top; and over each Long form's M(z)/M_L."""
    x, z = data["x"], data["z"]
    settings = json.loads(str(data["settings"]))
    reference = references["Long, density-scaled"]
    rho = RHO0 * np.exp(-z / reference.H)
    drag = -np.pi / 4.0 * RHO0 * reference.N * settings["flow"] * settings["height"] ** 2
    flux = np.mean([(rho[:, None] * data["u"][i].astype(float) * data["w"][i].astype(float)).sum(axis=1) * (x[1] - x[0])
                    for i in sorted(set(indices))], axis=0)
    heights = np.arange(1000.0, top + 1e-9, 500.0)
    ratio = np.interp(heights, z, flux) / drag
    result = {"mean": float(ratio.mean()), "min": float(ratio.min()), "references": {}}
    for name, form in references.items():
        if not hasattr(form, "flux_ratio") or name.startswith("hydrostatic"):
            continue
        over = ratio / form.flux_ratio(heights)
        result["references"][name] = (float(over.mean()), float(over.min()), float(np.mean(np.abs(over - 1.0) <= 0.1) * 100))
    return result


def steady_references(flow, height, half_width):
    """The steady flows both scripts score against, by name."""
    return {"hydrostatic linear": Linear(flow, height, half_width, form="hydrostatic"),
            "Long, Boussinesq (long)": LongForm(flow, height, half_width, form="long"),
            "Long, density-scaled": LongForm(flow, height, half_width, form="long_density")}


def flux_text(flux, top):
    """grid_flux's result as one line."""
    return (f"grid model's M(z)/M_L over 1 km to {top / 1000:.0f} km: mean {flux['mean']:.3f} (min {flux['min']:.3f})"
            + "".join(f"; over {name}'s: mean {ratio:.3f} (min {least:.3f}), {within:.0f}% of the 500 m bands within 10%"
                      for name, (ratio, least, within) in flux["references"].items()))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run")
    p.add_argument("grid")
    p.add_argument("--windows", nargs="+", type=float, default=[7200.0, 10800.0, 10800.0, 14400.0])
    p.add_argument("--window", type=float, default=40000.0, help="|x - crest|, m")
    p.add_argument("--top", type=float, default=19000.0, help="top of the w bins, m")
    p.add_argument("--every", type=int, default=1, help="every n-th snapshot in the band table")
    p.add_argument("--seeded", help="a second grid model .npz (the same channel, run with --seed-amplitude): its band "
                                    "beside the first's in the table")
    args = p.parse_args()
    paths, scene = run_snapshots(args.run, "trex_grid_reference.py")
    period, crest = scene["domain"]["size"][0], scene["terrain"]["crest"]
    height = scene["terrain"]["height"]
    data = np.load(args.grid)
    settings = json.loads(str(data["settings"]))
    for key, value in (("period", period), ("crest", crest), ("height", height)):
        if abs(settings[key] - value) > 1e-6 * max(1.0, abs(value)):
            raise SystemExit(f"trex_grid_reference.py: the grid model's {key} {settings[key]} is not the run's {value}")
    times, x, z, w_grid = data["times"], data["x"], data["z"], data["w"].astype(float)

    def grid_index(time):
        i = int(np.argmin(np.abs(times - time)))
        return i if abs(times[i] - time) <= 15.0 else None

    seeded = np.load(args.seeded) if args.seeded else None
    if seeded is not None and not (np.array_equal(seeded["x"], x) and np.array_equal(seeded["z"], z)):
        raise SystemExit(f"trex_grid_reference.py: {args.seeded} is not on the grid of {args.grid}")
    print(f"# {args.run} beside {args.grid}" + (f" and {args.seeded}" if args.seeded else "")
          + ": rms w (m/s) at 3-16 km wavelengths, 0-20 km behind the crest")
    print("t_h," + ",".join(f"run_z{b}_{b + 2},grid_z{b}_{b + 2}" + (f",seeded_z{b}_{b + 2}" if args.seeded else "")
                            for b in LAYERS_KM))
    for path in paths[::args.every]:
        field, time = short_wave_field(path, period, crest, SHORTEST, LONGEST)
        i = grid_index(time)
        if i is None:
            continue
        columns = [near_lee_layers(field, period), near_lee_layers(grid_band(w_grid[i], x, z, period, crest), period)]
        if seeded is not None and i < len(seeded["times"]):
            columns.append(near_lee_layers(grid_band(seeded["w"][i].astype(float), x, z, period, crest), period))
        elif seeded is not None:
            columns.append([float("nan")] * len(LAYERS_KM))
        print(f"{time / 3600.0:.2f}," + ",".join(",".join(f"{c[k]:.3f}" for c in columns) for k in range(len(LAYERS_KM))))

    flow, half_width = scene["flow"]["velocity"], scene["terrain"]["half_width"]
    references = steady_references(flow, height, half_width)
    ex = np.arange(-args.window, args.window + 1e-9, BIN_X)
    ez = np.arange(0.0, args.top + 1e-9, BIN_Z)
    for start, end in zip(args.windows[::2], args.windows[1::2]):
        chosen = []
        for path in paths:
            time = read_gas(path)[3]
            if start - 15.0 <= time <= end + 15.0 and grid_index(time) is not None:
                chosen.append(path)
        if not chosen:
            print(f"# {start:.0f}-{end:.0f} s: no snapshot at a grid time")
            continue
        samples, w_run = window_samples(chosen, crest, period, args.window, args.top)
        w_ref = [interpolator(w_grid[grid_index(t)], x, z, period)(dx + crest, zz) for t, dx, zz in samples]
        binned_run, binned_grid = bin_mean(samples, w_run, ex, ez), bin_mean(samples, w_ref, ex, ez)
        valid = np.isfinite(binned_run) & np.isfinite(binned_grid)
        metrics = pattern_metrics(binned_run[valid], binned_grid[valid])
        print(f"# {start / 3600:.2f}-{end / 3600:.2f} h, {len(chosen)} snapshots, below {args.top / 1000:.0f} km, "
              f"|x - crest| <= {args.window / 1000:.0f} km:")
        print(f"run against the grid model: correlation {metrics[0]:.3f}, relative rms error {metrics[1]:.3f}, "
              f"peak ratio {metrics[2]:.2f}")
        for name, reference in references.items():
            w_reference = [reference.vertical_velocity(dx, zz) for _, dx, zz in samples]
            binned_reference = bin_mean(samples, w_reference, ex, ez)
            ok = valid & np.isfinite(binned_reference)
            grid_metrics = pattern_metrics(binned_grid[ok], binned_reference[ok])
            run_metrics = pattern_metrics(binned_run[ok], binned_reference[ok])
            print(f"against {name}: grid model {grid_metrics[0]:.3f} / {grid_metrics[1]:.3f} / "
                  f"{grid_metrics[2]:.2f}, run {run_metrics[0]:.3f} / {run_metrics[1]:.3f} / {run_metrics[2]:.2f}")
        flux = grid_flux(data, [grid_index(t) for t, _, _ in samples], references)
        print(flux_text(flux, args.top))
    return 0


if __name__ == "__main__":
    sys.exit(main())
