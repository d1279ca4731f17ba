#!/usr/bin/python3
"""The short stationary waves of a T-REX run: the rms of w at horizontal
wavelengths between --shortest and --longest (3-16 km by default), where the
Witch of Agnesi ridge (a = 10 km) forces almost nothing (its spectrum falls
as exp(-k a): at 16 km wavelength 2% of its peak, at 8 km 4e-4), above
particle scale.

For every n-th snapshot of each run folder: w of the gas is averaged on a
grid of 250 m in x by 1 km in z over the whole periodic channel, filtered to
the wavelength band along x by FFT, and its rms printed per 2 km layer
(1-3, 5-7, 9-11, 13-15, 17-19 km) and per band of distance from the crest
(km, negative upstream); beside them, over the lee from 10 km before
to 30 km behind the crest, 2-18 km up: the share of the band's power whose
phase lines tilt downstream with height (energy going down, for waves
that stand still over the ground), and the phase speed over the ground
from this snapshot to the next (the x shift, in 250 m steps up to 30 km,
that best matches the two fields). Then, per run, the least-squares growth rate of
the band's rms over the near lee (0-20 km behind the crest, 1-19 km up)
between --fit-from and --fit-to hours, 1/h (e-folding time beside it).

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_short_waves.py RUN_DIR [RUN_DIR ...]
        [--every 4] [--fit-from 3] [--fit-to 5]

The channel's length and the crest come from each run's scene. Run from the
repository root.
"""
import argparse

import numpy as np

from revsph_tools.mountain_waves import band_pass, read_gas, wrap
from revsph_tools.snapshot_scene import run_snapshots

CELL_X, CELL_Z = 250.0, 1000.0
LAYERS_KM = (1, 5, 9, 13, 17)
BANDS_KM = ((-40, -20), (-20, 0), (0, 10), (10, 20), (20, 40))


def short_wave_field(path, period, crest, shortest, longest):
    """w on the grid (x from the crest - period/2, z from 0), filtered to the band; and the snapshot's time."""
    x, v, _, time = read_gas(path)
    columns, rows = int(round(period / CELL_X)), int(np.ceil(x[:, 1].max() / CELL_Z))
    offset = wrap(x[:, 0] - crest, period) + 0.5 * period
    ix = np.clip((offset / CELL_X).astype(int), 0, columns - 1)
    iz = np.clip((x[:, 1] / CELL_Z).astype(int), 0, rows - 1)
    total, count = np.zeros((columns, rows)), np.zeros((columns, rows))
    np.add.at(total, (ix, iz), v[:, 1])
    np.add.at(count, (ix, iz), 1.0)
    grid = np.where(count > 0, total / np.maximum(count, 1.0), 0.0)
    return band_pass(grid, CELL_X, shortest, longest, axis=0), time


def lee_window(field, period):
    centre = int(round(0.5 * period / CELL_X))
    return field[centre - 40:centre + 120, 2:18]


def downward_share(field, period):
    """Share of the lee window's power with kx kz < 0 (phase lines tilting downstream with height)."""
    window = lee_window(field, period)
    window = window * np.hanning(window.shape[0])[:, None] * np.hanning(window.shape[1])[None, :]
    power = np.abs(np.fft.fft2(window, s=(4 * window.shape[0], 4 * window.shape[1]))) ** 2
    kx = np.fft.fftfreq(power.shape[0])[:, None]
    kz = np.fft.fftfreq(power.shape[1])[None, :]
    tilted = np.where(kx * kz < 0, power, 0.0).sum()
    return float(tilted / np.where(kx * kz != 0, power, 0.0).sum())


def phase_speed(field, following, period, seconds):
    """Ground-relative phase speed, m/s, of the lee window between two snapshots (best x shift)."""
    centre = int(round(0.5 * period / CELL_X))
    now = field[centre - 40:centre + 120, 2:18]
    shifts = np.arange(-120, 121)
    scores = []
    for shift in shifts:
        later = np.roll(following, -shift, axis=0)[centre - 40:centre + 120, 2:18]
        scores.append(np.sum(now * later) / np.sqrt(np.sum(now ** 2) * np.sum(later ** 2)))
    best = int(np.argmax(scores))
    return shifts[best] * CELL_X / seconds, float(scores[best])


def rms(field, period, lo_km, hi_km, bottom_km, top_km):
    first, last = (int(round((0.5 * period + b * 1e3) / CELL_X)) for b in (lo_km, hi_km))
    return float(np.sqrt(np.mean(field[first:last, bottom_km:top_km] ** 2)))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--every", type=int, default=4)
    parser.add_argument("--shortest", type=float, default=3000.0, help="m")
    parser.add_argument("--longest", type=float, default=16000.0, help="m")
    parser.add_argument("--fit-from", type=float, default=3.0, help="h")
    parser.add_argument("--fit-to", type=float, default=5.0, help="h")
    args = parser.parse_args()
    for run in args.runs:
        paths, scene = run_snapshots(run, "trex_short_waves.py")
        period, crest = scene["domain"]["size"][0], scene["terrain"]["crest"]
        print(f"# {run}: rms w (m/s) at {args.shortest / 1e3:g}-{args.longest / 1e3:g} km wavelengths; "
              f"layers (km up) x bands (km from the crest)")
        print("t_h," + ",".join(f"z{z}_{z + 2}_x{lo}_{hi}" for z in LAYERS_KM for lo, hi in BANDS_KM)
              + ",near_lee,downward_share,phase_speed_m_per_s,phase_match")
        times, near = [], []
        fields = [short_wave_field(path, period, crest, args.shortest, args.longest) for path in paths]
        for index, (field, time) in enumerate(fields):
            lee = rms(field, period, 0, 20, 1, 19)
            times.append(time / 3600.0)
            near.append(lee)
            if index % args.every == 0 or index == len(paths) - 1:
                cells = [rms(field, period, lo, hi, z, z + 2) for z in LAYERS_KM for lo, hi in BANDS_KM]
                following = next((f for f in fields[index + 1:] if f[1] > time + 1.0), None)
                speed, match = phase_speed(field, following[0], period, following[1] - time) if following and lee > 1e-6 \
                    else (float("nan"), float("nan"))
                share = downward_share(field, period) if lee > 1e-6 else float("nan")
                print(f"{time / 3600:.2f}," + ",".join(f"{c:.3f}" for c in cells)
                      + f",{lee:.3f},{share:.2f},{speed:+.2f},{match:.3f}")
        t, value = np.array(times), np.array(near)
        window = (t >= args.fit_from - 1e-6) & (t <= args.fit_to + 1e-6)
        if window.sum() >= 3:
            rate = float(np.polyfit(t[window], np.log(value[window]), 1)[0])
            print(f"# near-lee growth {args.fit_from:g}-{args.fit_to:g} h: {rate:.3f} 1/h "
                  f"(e-folding {60.0 / rate if rate > 0 else float('inf'):.0f} min); "
                  f"near-lee rms at {t[window][0]:.2f} h {value[window][0]:.3f}, at {t[window][-1]:.2f} h {value[window][-1]:.3f}")


if __name__ == "__main__":
    main()
