#!/usr/bin/python3
"""Two configurations timed side by side: alternating rounds of
`revsph run ... --json --no-output`, the medians of the summaries'
wall_seconds (the step loop, setup excluded), of the whole process's
elapsed time (setup included) and of particle-steps per second, and the
ratios; with the peak memory of the process (of each rank's largest and
smallest on several ranks).

The order within a round alternates (a then b, then b then a), because on
this machine whichever command runs first in a pair can be favoured by a
third; the report gives the ratio of the rounds where a ran first and of
those where b did, and the median of the rounds' own ratios (robust to a
change of the machine's speed during the script). A ratio counts when
these agree.

    /usr/bin/python3 bench/speed/side_by_side.py --rounds 3 \\
        --a "build/revsph run cases/perturbed_box.toml --steps 50" \\
        --b "/tmp/revsph_old run cases/perturbed_box.toml --steps 50"

--with-output runs each command with its output (snapshots, time series) in
a fresh temporary folder instead of --no-output, for the cost of writing.

The sponge's cost (buffered against discarded bits) on the baseline:
    --a "build/revsph run cases/trex_baseline.toml --steps 400 --set initial.relaxation_steps=0"
    --b "build/revsph run cases/trex_baseline.toml --steps 400 --set initial.relaxation_steps=0 --set sponge.reversible=false"
"""
import argparse
import json
import shlex
import statistics
import subprocess
import tempfile
import time


def run(command, with_output=False):
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="side_by_side_") as folder:
        output = ["--out", folder] if with_output else ["--no-output"]
        out = subprocess.run(shlex.split(command) + ["--json"] + output, capture_output=True, text=True, check=True)
    elapsed = time.perf_counter() - start
    summary = json.loads(out.stdout.strip().splitlines()[-1])
    # bytes: the process's peak; on several ranks the largest and smallest rank's
    memory = (summary.get("peak_rss_bytes_max", summary.get("peak_rss_bytes")),
              summary.get("peak_rss_bytes_min", summary.get("peak_rss_bytes")))
    return summary["wall_seconds"], summary["particle_steps_per_second"], summary["state_hash"], elapsed, memory


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--a", required=True)
    p.add_argument("--b", required=True)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--with-output", action="store_true", help="write each run's output (in a temporary folder)")
    args = p.parse_args()
    results = {"a": [], "b": []}
    hashes = {"a": set(), "b": set()}
    for round_index in range(args.rounds):
        order = ("a", "b") if round_index % 2 == 0 else ("b", "a")
        for name in order:
            seconds, rate, state_hash, elapsed, memory = run(getattr(args, name), args.with_output)
            results[name].append((seconds, rate, elapsed, memory))
            hashes[name].add(state_hash)
    report = {}
    for name in ("a", "b"):
        report[name] = {"command": getattr(args, name),
                        "wall_seconds": [r[0] for r in results[name]],
                        "median_wall_seconds": statistics.median(r[0] for r in results[name]),
                        "median_particle_steps_per_second": statistics.median(r[1] for r in results[name]),
                        "elapsed_seconds": [r[2] for r in results[name]],
                        "median_elapsed_seconds": statistics.median(r[2] for r in results[name]),
                        "peak_rss_bytes_max": max(r[3][0] for r in results[name]),
                        "peak_rss_bytes_min": min(r[3][1] for r in results[name]),
                        "state_hashes": sorted(hashes[name])}
    report["a_over_b_wall_seconds"] = report["a"]["median_wall_seconds"] / report["b"]["median_wall_seconds"]
    report["a_over_b_elapsed_seconds"] = report["a"]["median_elapsed_seconds"] / report["b"]["median_elapsed_seconds"]
    # Each round's own ratio (its two runs minutes apart at most, so a slow
    # drift of the machine's speed cancels), and their median.
    per_round = [results["a"][i][0] / results["b"][i][0] for i in range(args.rounds)]
    report["a_over_b_wall_seconds_per_round"] = per_round
    report["a_over_b_wall_seconds_median_of_rounds"] = statistics.median(per_round)
    # The same ratio from the rounds of each order (round i: a first when i is even).
    for first, parity in (("a_first", 0), ("b_first", 1)):
        rounds = range(parity, args.rounds, 2)
        if len(rounds) == 0:
            continue
        a_median = statistics.median(results["a"][i][0] for i in rounds)
        b_median = statistics.median(results["b"][i][0] for i in rounds)
        report[f"a_over_b_wall_seconds_{first}"] = a_median / b_median
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
