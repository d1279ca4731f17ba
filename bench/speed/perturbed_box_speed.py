#!/usr/bin/python3
"""Speed and memory of the matched comparison scene (cases/perturbed_box.toml),
the int64 lattice against plain double measured side by side in one run
(alternating, so drifts in machine load hit both alike). Writes a CSV and
prints the medians and the lattice's overhead.

    /usr/bin/python3 bench/speed/perturbed_box_speed.py [RUNS=5] [STEPS=100] [THREADS=2] [OUT=bench/results/perturbed_box_speed.csv]

Environment: REVSPH (default build/revsph). CSV schema: run, width, threads,
particles, steps, wall_seconds, particle_steps_per_second, peak_rss_bytes,
bytes_per_particle, state_hash.
"""
import csv
import json
import os
import statistics
import subprocess
import sys

WIDTHS = ("int64", "double")


def main():
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    args = sys.argv[1:]
    runs = int(args[0]) if len(args) > 0 else 5
    steps = int(args[1]) if len(args) > 1 else 100
    threads = int(args[2]) if len(args) > 2 else 2
    out = args[3] if len(args) > 3 else "bench/results/perturbed_box_speed.csv"
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    rows = []
    for run in range(1, runs + 1):
        for width in WIDTHS:
            text = subprocess.run([os.environ.get("REVSPH", "build/revsph"), "run", "cases/perturbed_box.toml",
                                   "--steps", str(steps), "--threads", str(threads), "--no-output",
                                   "--set", f"lattice.width={width}", "--json"],
                                  capture_output=True, text=True, check=True).stdout
            d = json.loads(text.strip().splitlines()[-1])
            rows.append({"run": run, "width": width, "threads": d["threads"], "particles": d["particles"],
                         "steps": d["steps"], "wall_seconds": f"{d['wall_seconds']:.4f}",
                         "particle_steps_per_second": f"{d['particle_steps_per_second']:.0f}",
                         "peak_rss_bytes": d["peak_rss_bytes"],
                         "bytes_per_particle": f"{d['peak_rss_bytes'] / d['particles']:.1f}",
                         "state_hash": d["state_hash"]})
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    median = {}
    for width in WIDTHS:
        rates = [float(r["particle_steps_per_second"]) for r in rows if r["width"] == width]
        memory = [float(r["bytes_per_particle"]) for r in rows if r["width"] == width]
        median[width] = statistics.median(rates)
        print(f"{width:7s} median {median[width] / 1e6:.3f} M particle-steps/s over {len(rates)} runs "
              f"(min {min(rates) / 1e6:.3f}, max {max(rates) / 1e6:.3f}); peak RSS {statistics.median(memory):.0f} bytes/particle")
    print(f"lattice overhead (double rate / int64 rate - 1): {median['double'] / median['int64'] - 1:+.1%}")


if __name__ == "__main__":
    main()
