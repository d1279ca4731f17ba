#!/usr/bin/python3
"""Short waves in the grid model's runs (tools/nonlinear_transient.py): per
output time, the rms of w over the near lee (0-20 km behind the crest) in
bands of horizontal wavelength, over 1-19 km and over 15-19 km up (where the
SPH runs' short waves first grow), and per band and height the
least-squares growth rate of that rms between --fit-from and --fit-to hours.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_grid_bands.py GRID.npz [GRID.npz ...]
        [--bands 1000 3000 3000 16000] [--from 2] [--fit-from 3.25] [--fit-to 5]

The channel and the crest come from each file's settings. Run from the
repository root.
"""
import argparse
import json

import numpy as np

from revsph_tools.mountain_waves import band_pass, wrap

HEIGHTS_M = ((1000.0, 19000.0), (15000.0, 19000.0))


def band_rms(w, x, z, period, crest, shortest, longest):
    """rms over the near lee of w (rows z, columns x) filtered along x to [shortest, longest], per height range."""
    band = band_pass(w, x[1] - x[0], shortest, longest, axis=1)
    offset = wrap(x - crest, period)
    lee = (offset >= 0.0) & (offset <= 20000.0)
    return [float(np.sqrt(np.mean(band[(z >= z0) & (z < z1)][:, lee] ** 2))) for z0, z1 in HEIGHTS_M]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("grids", nargs="+")
    p.add_argument("--bands", nargs="+", type=float, default=[1000.0, 3000.0, 3000.0, 16000.0],
                   help="pairs SHORTEST LONGEST, m")
    p.add_argument("--from", dest="first", type=float, default=2.0, help="first time printed, h")
    p.add_argument("--fit-from", type=float, default=3.25, help="h")
    p.add_argument("--fit-to", type=float, default=5.0, help="h")
    args = p.parse_args()
    if len(args.bands) % 2:
        raise SystemExit("trex_grid_bands.py: --bands takes pairs SHORTEST LONGEST")
    bands = list(zip(args.bands[::2], args.bands[1::2]))
    names = [f"{lo / 1000:g}_{hi / 1000:g}km_z{z0 / 1000:g}_{z1 / 1000:g}" for lo, hi in bands for z0, z1 in HEIGHTS_M]
    for path in args.grids:
        grid = np.load(path)
        settings = json.loads(str(grid["settings"]))
        x, z, times = grid["x"], grid["z"], grid["times"]
        rows = np.array([[value for lo, hi in bands
                          for value in band_rms(grid["w"][i].astype(float), x, z, settings["period"], settings["crest"],
                                                lo, hi)] for i in range(len(times))])
        seed = (f", seed {settings['seed_amplitude']} m/s at {settings['seed_time'] / 3600:g} h, "
                f"{settings.get('seed_shortest', 3000.0) / 1000:g}-{settings.get('seed_longest', 16000.0) / 1000:g} km"
                if settings.get("seed_amplitude", 0.0) > 0.0 else "")
        print(f"# {path}: dx {settings['dx']:g} m, hyperdiffusion time {settings.get('hyper_time', 600.0):g} s{seed}; "
              f"rms w (m/s) over the near lee, by band of wavelength and height (km)")
        print("t_h," + ",".join(names))
        hours = times / 3600.0
        for hour, row in zip(hours, rows):
            if hour >= args.first - 1e-9:
                print(f"{hour:.2f}," + ",".join(f"{value:.4f}" for value in row))
        fit = (hours >= args.fit_from - 1e-9) & (hours <= args.fit_to + 1e-9)
        rates = []
        for column in range(rows.shape[1]):
            values = rows[fit, column]
            rates.append(np.polyfit(hours[fit], np.log(values), 1)[0] if fit.sum() >= 2 and np.all(values > 0) else np.nan)
        print(f"# growth {args.fit_from:g}-{args.fit_to:g} h (1/h): "
              + ", ".join(f"{name} {rate:+.3f}" for name, rate in zip(names, rates)))


if __name__ == "__main__":
    main()
