#!/usr/bin/python3
"""One CSV row of bench/method_accuracy/method_accuracy.sh: the median wall
time of the repeats, and the rms and largest position error of the run's
last snapshot against the reference (tools/trajectory_error.py).

    accuracy_row.py SUMMARY_JSON WALLS LABEL NAME STEPS DT HORIZON REFERENCE LAST REFERENCE_ERROR

Run from the repository root (the runner does).
"""
import json
import statistics
import subprocess
import sys


def main():
    summary, walls, label, name, steps, dt, horizon, reference, last, reference_error = sys.argv[1:]
    d = json.loads(summary)
    wall = statistics.median(float(w) for w in walls.split())
    failed = d.get("failed", False) or not last
    if failed:
        rms = peak = "nan"
    else:
        errors = json.loads(subprocess.check_output([sys.executable, "tools/trajectory_error.py", last, reference,
                                                     "--json"]))
        rms, peak = f"{errors['rms']:.4e}", f"{errors['max']:.4e}"
    rate = int(d["particles"]) * int(steps) / wall if wall > 0 else float("nan")
    print(f"{label},{name.replace(',', ';')},{d['lattice']},{d['integrator']},{d['kernel']},{d['support_factor']},"
          f"{d['density_method']},{steps},{float(dt):.6e},{horizon},{wall:.4f},{rate:.4g},"
          f"{d.get('energy_change_max', float('nan')):.3e},{rms},{peak},{reference_error},{d['reversible']},"
          f"{d['particles']}")


if __name__ == "__main__":
    main()
