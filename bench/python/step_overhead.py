#!/usr/bin/python3
"""Simulation.step(n) from Python against the command line, side by side:
alternating rounds of `revsph run SCENE --steps N --threads K --json
--no-output` (its step-loop wall_seconds) and of the same steps through the
Python module (the time of step(n), setup excluded in both); medians and
their ratio, and the two state hashes (they must be equal).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/step_overhead.py [--scene cases/perturbed_box.toml] [--steps 50] [--threads 2] [--rounds 5]
"""
import argparse
import json
import statistics
import subprocess
import time

import revsph


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default="cases/perturbed_box.toml")
    p.add_argument("--steps", type=int, default=50)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--cli", default="build/revsph")
    args = p.parse_args()
    cli_seconds, python_seconds, hashes = [], [], set()
    for _ in range(args.rounds):
        out = subprocess.run([args.cli, "run", args.scene, "--steps", str(args.steps), "--threads", str(args.threads),
                              "--json", "--no-output"], capture_output=True, text=True, check=True)
        summary = json.loads(out.stdout.strip().splitlines()[-1])
        cli_seconds.append(summary["wall_seconds"])
        hashes.add(("cli", summary["state_hash"]))
        sim = revsph.Simulation(args.scene, threads=args.threads)
        started = time.perf_counter()
        sim.step(args.steps)
        python_seconds.append(time.perf_counter() - started)
        hashes.add(("python", sim.state_hash()))
        particles = sim.particles
        del sim
    cli, python = statistics.median(cli_seconds), statistics.median(python_seconds)
    print(json.dumps({"scene": args.scene, "steps": args.steps, "threads": args.threads, "rounds": args.rounds,
                      "cli_wall_seconds": cli_seconds, "python_wall_seconds": python_seconds,
                      "cli_particle_steps_per_second": particles * args.steps / cli,
                      "python_particle_steps_per_second": particles * args.steps / python,
                      "python_over_cli_wall_seconds": python / cli,
                      "state_hashes": sorted(hashes)}, indent=1))


if __name__ == "__main__":
    main()
