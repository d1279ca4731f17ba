#!/usr/bin/python3
"""How far a T-REX run's w pattern stands from linear theory's start-up
w binned as in tools/mountain_waves.py (2 km x 500 m, within
40 km of the crest, below 19 km) over the snapshots of one window, against
the linear initial-value solution at the same times and the same
particles (binned alike), evaluated DZ lower, for a list of DZ. The same
figures as `tools/mountain_waves.py SNAPSHOTS --form transient
--linear-offset 0 -DZ`, one linear solve for all offsets.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/trex_linear_offset.py RUN_DIR START_S END_S [--height H_M]
        [--offsets 0 25 50 ...]

--height is the run's h_m (the linear solution scales with it).
"""
import argparse
import os
import sys

import numpy as np

from revsph_tools.mountain_waves import bin_mean, pattern_metrics, snapshots_between, transient_fields, window_samples

CREST, PERIOD, SPONGE_BOTTOM, WINDOW, BIN_X, BIN_Z = 200000.0, 400000.0, 19000.0, 40000.0, 2000.0, 500.0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("start", type=float)
    p.add_argument("end", type=float)
    p.add_argument("--height", type=float, default=100.0, help="h_m of the run, m")
    p.add_argument("--offsets", nargs="+", type=float, default=[0, 25, 50, 75, 100, 125, 150, 200, 250],
                   help="how much lower the linear field is evaluated, m")
    args = p.parse_args()
    ex, ez = np.arange(-WINDOW, WINDOW + 1e-9, BIN_X), np.arange(0.0, SPONGE_BOTTOM + 1e-9, BIN_Z)
    paths = snapshots_between(args.run, args.start, args.end, slack=10.0)
    if not paths:
        sys.exit(f"trex_linear_offset.py: no snapshots of {args.run} between {args.start} and {args.end} s")
    samples, w_values = window_samples(paths, CREST, PERIOD, WINDOW, SPONGE_BOTTOM)
    binned = bin_mean(samples, w_values, ex, ez)
    good = np.isfinite(binned)
    w_model = binned[good]
    # The linear start-up at each particle (as tools/mountain_waves.py takes it), DZ lower.
    settings = argparse.Namespace(flow=20.0, height=args.height, half_width=10000.0, crest=CREST, period=PERIOD,
                                  sponge_bottom=SPONGE_BOTTOM, sponge_rate=0.005, window=WINDOW, bin_x=BIN_X)
    samples.sort(key=lambda sample: sample[0])
    times = [time for time, _, _ in samples]
    w_linear = {dz: [] for dz in args.offsets}
    for (_, dx, z), (_, interpolate, _, _) in zip(samples, transient_fields(settings, times)):
        for dz in args.offsets:
            w_linear[dz].append(interpolate(dx, z - dz))
    print(f"# {args.run}, {len(times)} snapshots {min(times):.0f}-{max(times):.0f} s, h_m {args.height:g} m")
    print("offset_m,correlation,relative_rms_error,peak_ratio")
    for dz in args.offsets:
        correlation, error, peak = pattern_metrics(w_model, bin_mean(samples, w_linear[dz], ex, ez)[good])
        print(f"{dz:g},{correlation:.4f},{error:.4f},{peak:.3f}")


if __name__ == "__main__":
    main()
