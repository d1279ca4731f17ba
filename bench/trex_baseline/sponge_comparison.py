#!/usr/bin/python3
"""The wave field of two T-REX runs that differ only in the sponge: w binned
the way tools/mountain_waves.py bins it (2 km x 500 m bins, |x - crest| <= 40
km, below the sponge), and the rms of the difference of the two binned
fields as a fraction of the largest |w| of the first.

    PYTHONPATH=tools /usr/bin/python3 bench/trex_baseline/sponge_comparison.py A.h5 B.h5 [--crest 200000]

A and B are snapshots at the same time of the same scene (say the
reversible sponge's `_turn` snapshot of a 4 h roundtrip and the 4 h
snapshot of a run with sponge.reversible = false). Prints one line of JSON.
"""
import argparse
import json

import numpy as np

from revsph_tools.mountain_waves import bin_mean, window_samples


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("first")
    p.add_argument("second")
    p.add_argument("--crest", type=float, default=200000.0)
    p.add_argument("--period", type=float, default=400000.0)
    p.add_argument("--window", type=float, default=40000.0)
    p.add_argument("--sponge-bottom", type=float, default=19000.0)
    p.add_argument("--bin-x", type=float, default=2000.0)
    p.add_argument("--bin-z", type=float, default=500.0)
    args = p.parse_args()
    ex = np.arange(-args.window, args.window + 1e-9, args.bin_x)
    ez = np.arange(0.0, args.sponge_bottom + 1e-9, args.bin_z)
    fields, times = [], []
    for path in (args.first, args.second):
        samples, w = window_samples([path], args.crest, args.period, args.window, args.sponge_bottom)
        fields.append(bin_mean(samples, w, ex, ez))
        times.append(samples[0][0])
    both = np.isfinite(fields[0]) & np.isfinite(fields[1])
    difference = fields[0][both] - fields[1][both]
    peak = float(np.max(np.abs(fields[0][both])))
    rms = float(np.sqrt(np.mean(difference ** 2)))
    print(json.dumps({"time_first_s": times[0], "time_second_s": times[1], "bins": int(both.sum()),
                      "peak_abs_w_m_per_s": peak, "rms_difference_m_per_s": rms,
                      "rms_difference_over_peak": rms / peak,
                      "largest_difference_m_per_s": float(np.max(np.abs(difference)))}))


if __name__ == "__main__":
    main()
