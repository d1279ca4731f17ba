#!/usr/bin/python3
"""Two configurations timed side by side: alternating rounds of
`revsph run ... --json --no-output`, the medians of the summaries'
wall_seconds (the step loop, setup excluded), of the whole process's
elapsed time (setup included) and of particle-steps per second, and the
ratios.

    /usr/bin/python3 bench/speed/side_by_side.py --rounds 3 \\
        --a "build/revsph run cases/perturbed_box.toml --steps 50" \\
        --b "/tmp/revsph_old run cases/perturbed_box.toml --steps 50"

The sponge's cost (buffered against discarded bits) on the baseline:
    --a "build/revsph run cases/trex_baseline.toml --steps 400 --set initial.relaxation_steps=0"
    --b "build/revsph run cases/trex_baseline.toml --steps 400 --set initial.relaxation_steps=0 --set sponge.reversible=false"
"""
import argparse
import json
import shlex
import statistics
import subprocess
import time


def run(command):
    start = time.perf_counter()
    out = subprocess.run(shlex.split(command) + ["--json", "--no-output"], capture_output=True, text=True, check=True)
    elapsed = time.perf_counter() - start
    summary = json.loads(out.stdout.strip().splitlines()[-1])
    return summary["wall_seconds"], summary["particle_steps_per_second"], summary["state_hash"], elapsed


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--a", required=True)
    p.add_argument("--b", required=True)
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args()
    results = {"a": [], "b": []}
    hashes = {"a": set(), "b": set()}
    for _ in range(args.rounds):
        for name in ("a", "b"):
            seconds, rate, state_hash, elapsed = run(getattr(args, name))
            results[name].append((seconds, rate, elapsed))
            hashes[name].add(state_hash)
    report = {}
    for name in ("a", "b"):
        report[name] = {"command": getattr(args, name),
                        "wall_seconds": [r[0] for r in results[name]],
                        "median_wall_seconds": statistics.median(r[0] for r in results[name]),
                        "median_particle_steps_per_second": statistics.median(r[1] for r in results[name]),
                        "elapsed_seconds": [r[2] for r in results[name]],
                        "median_elapsed_seconds": statistics.median(r[2] for r in results[name]),
                        "state_hashes": sorted(hashes[name])}
    report["a_over_b_wall_seconds"] = report["a"]["median_wall_seconds"] / report["b"]["median_wall_seconds"]
    report["a_over_b_elapsed_seconds"] = report["a"]["median_elapsed_seconds"] / report["b"]["median_elapsed_seconds"]
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
