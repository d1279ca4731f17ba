#!/usr/bin/python3
"""Time series of a revsph run: energy components, max speed, total
momentum and (for a roundtrip) the reversal error.

    /usr/bin/python3 tools/plot_timeseries.py CASE_timeseries.csv [--out FILE.png]
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    return [float(r[name]) if r[name] not in ("", None) else float("nan") for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("timeseries")
    parser.add_argument("--out", help="PNG to write (default: beside the CSV)")
    args = parser.parse_args()
    try:
        with open(args.timeseries, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as error:
        print(f"plot_timeseries: {error}", file=sys.stderr)
        return 2
    if not rows:
        print(f"plot_timeseries: {args.timeseries}: no rows", file=sys.stderr)
        return 2
    out = args.out or args.timeseries.rsplit(".", 1)[0] + ".png"
    sample = range(len(rows))  # samples in run order: a roundtrip goes out and back
    fig, axes = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    total0 = float(rows[0]["total_J"])
    for name in ("kinetic_J", "internal_J", "wall_J"):
        axes[0].plot(sample, column(rows, name), label=name[:-2])
    axes[0].set_ylabel("energy [J]")
    axes[0].legend()
    axes[1].plot(sample, [(e - total0) / abs(total0) for e in column(rows, "total_J")])
    axes[1].set_ylabel("(E - E0) / |E0|")
    axes[2].plot(sample, column(rows, "max_speed_m_per_s"))
    axes[2].set_ylabel("max speed [m/s]")
    error = column(rows, "reversal_error_lattice")
    if any(e == e for e in error):
        axes[3].plot(sample, error, "o-")
        axes[3].set_ylabel("reversal error [dq]")
    else:
        for axis in ("x", "y"):
            axes[3].plot(sample, column(rows, f"momentum_{axis}_lattice"), label=axis)
        axes[3].set_ylabel("total momentum [dp]")
        axes[3].legend()
    axes[3].set_xlabel("sample (run order; time in the CSV)")
    fig.suptitle(args.timeseries)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
