#!/usr/bin/python3
"""A roofline of the pair loop: its floating-point operations and memory
bytes per second against this machine's measured roofs.

The roofs: bench/speed/roofline/peak.cpp, built here with the program's
own floating-point flags (-O3 -mavx2 -ffp-contract=off), on every thread:
the peak rate of separate 4-wide double multiplies and adds, and the triad
bandwidth of memory.

The loop (for each scene): `revsph run ... --json` reports the candidate
pairs it tests (pair_candidates) and the step loop's time; the pairs inside
the support are counted from the run's t = 0 snapshot (scipy's cKDTree,
periodic axes wrapped); `perf` (bench/speed/profile.py) gives the two pair
loops' share of the run's samples. The operations are counted from the
source, per IEEE operation (add, subtract, multiply, divide, square root;
comparisons, bit operations and integer sums not counted), the int64 batched
path in 2D:
  per candidate, each pass:  x_a - x_b to double and times dq (2 a axis), r^2 (3):  7
  per pair, density:  sqrt, the Wendland C2 value (8), m W / quantum (2), odd rounding (6): 17
                       (per-particle masses: the second share, 2 + 6 more: 25)
  per pair, pressure: sqrt, W'(r)/r (5), the scalar factor (4; per-particle masses 5),
                       two shares (2) and their odd rounding (12): 24 (25)
Bytes: the per-particle arrays each step's two pair passes must bring from
memory at least once (positions 16, density count 8, pressure factor 8,
kind 1, impulses read and written 32, masses 8 when per particle): the
lowest traffic, so the intensity is an upper bound.

    /usr/bin/python3 bench/speed/roofline.py [--threads 2] [--plot docs/figures/roofline.png] > RESULTS.jsonl
    /usr/bin/python3 bench/speed/roofline.py --from-json RESULTS.jsonl --plot PNG   (the picture again, no measuring)

Prints one JSON line for the roofs, then one per scene.
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import tomllib

import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "python"))
from profile import phase_shares, samples_by_symbol  # noqa: E402

import revsph  # noqa: E402

SCENES = [  # label, scene arguments, steps, per-particle masses
    ("perturbed_box, 17 neighbours", "cases/perturbed_box.toml --set kernel.support=2.3262", 30, False),
    ("perturbed_box, 32 neighbours", "cases/perturbed_box.toml", 30, False),
    ("perturbed_box, 64 neighbours", "cases/perturbed_box.toml --set kernel.support=4.5135", 30, False),
    ("trex_baseline, 78 neighbours", "cases/trex_baseline.toml --set initial.relaxation_steps=0 "
                                     "--set initial.density_matching_sweeps=0", 300, True),
]
CANDIDATE_OPERATIONS = 7


def roofs(threads):
    with tempfile.TemporaryDirectory() as folder:
        binary = os.path.join(folder, "peak")
        subprocess.run(["g++", "-O3", "-mavx2", "-ffp-contract=off", "-fopenmp", os.path.join(HERE, "roofline", "peak.cpp"),
                        "-o", binary], check=True)
        out = subprocess.run([binary], capture_output=True, text=True, check=True,
                             env=dict(os.environ, OMP_NUM_THREADS=str(threads))).stdout
    return json.loads(out.strip().splitlines()[-1])


def particle_layout(snapshot_path):
    """Positions (m) at the snapshot, the box's lower corner, the domain size, its periodic axes and the spacing."""
    snapshot = revsph.read_snapshot(snapshot_path)
    scene = tomllib.loads(snapshot.metadata["scene_toml"])
    dimension = snapshot.metadata["dimension"]
    size = np.array(scene["domain"]["size"][:dimension], dtype=float)
    periodic = np.array(scene["domain"].get("periodic", [False] * dimension)[:dimension])
    return (snapshot.x[:, :dimension], np.array(snapshot.metadata["box_lower"][:dimension]), size, periodic,
            scene["particles"]["spacing"])


def count_pairs(x, lower, size, periodic, support):
    box = np.array([s if p else 1e15 for s, p in zip(size, periodic)])
    shifted = np.where(periodic, np.mod(x, size), x - lower)
    return len(cKDTree(shifted, boxsize=box).query_pairs(support * (1 - 1e-12), output_type="ndarray"))


def measure(label, arguments, steps, per_particle_mass, threads):
    command = f"{ROOT}/build/revsph run {arguments} --steps {steps} --threads {threads}"
    with tempfile.TemporaryDirectory() as folder:
        out = subprocess.run(shlex.split(command) + ["--json", "--no-output"], capture_output=True, text=True,
                             check=True).stdout
        summary = json.loads(out.strip().splitlines()[-1])
        data = os.path.join(folder, "perf.data")
        subprocess.run(["perf", "record", "-e", "cpu-clock", "-F", "999", "-o", data, "--"] + shlex.split(command) +
                       ["--no-output"], capture_output=True, check=True)
        shares = phase_shares(samples_by_symbol(data))
        subprocess.run(shlex.split(f"{ROOT}/build/revsph run {arguments}") +
                       ["--steps", "0", "--set", "output.enabled=true", "--set", f'output.directory="{folder}/out"'],
                       capture_output=True, check=True)
        snapshot = next(os.path.join(dp, f) for dp, _, fs in os.walk(f"{folder}/out") for f in fs if f.endswith("_000000000.h5"))
        x, lower, size, periodic, spacing = particle_layout(snapshot)
        support = summary["support_factor"] * spacing
        pairs = count_pairs(x, lower, size, periodic, support)
    particles, steps = summary["particles"], summary["steps"]
    pair_share = (shares["density: pair loop (summation density)"] + shares["impulses: pair loop (pressure force)"]) / 100.0
    pair_seconds = summary["wall_seconds"] * pair_share
    per_pair = (25 + 25) if per_particle_mass else (17 + 24)
    operations = steps * (2 * CANDIDATE_OPERATIONS * summary["pair_candidates"] + per_pair * pairs)
    bytes_per_particle = 65 + (8 if per_particle_mass else 0)
    traffic = steps * particles * bytes_per_particle
    return {"scene": label, "particles": particles, "steps": steps, "candidates_per_particle": summary["pair_candidates"] / particles,
            "pairs_per_particle": pairs / particles, "pair_loop_share": pair_share, "pair_loop_seconds": pair_seconds,
            "operations_per_particle_step": operations / (steps * particles),
            "gflops": operations / pair_seconds / 1e9, "gbytes_per_second": traffic / pair_seconds / 1e9,
            "intensity_flops_per_byte": operations / traffic, "particle_steps_per_second": summary["particle_steps_per_second"]}


def plot(roof, points, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    intensity = np.logspace(-1, 3, 200)
    fig, axis = plt.subplots(figsize=(8, 5.5))
    axis.loglog(intensity, np.minimum(roof["peak_gflops"], roof["triad_gbytes_per_second"] * intensity), "k-",
                label=f"roof: {roof['peak_gflops']:.0f} GFLOP/s (separate mul and add, AVX2), "
                      f"{roof['triad_gbytes_per_second']:.1f} GB/s (triad), {roof['threads']} threads")
    for point in points:
        axis.loglog(point["intensity_flops_per_byte"], point["gflops"], "o", label=f"{point['scene']}: {point['gflops']:.1f} GFLOP/s")
    axis.set_xlabel("operations per byte of memory traffic (lowest traffic: an upper bound)")
    axis.set_ylabel("GFLOP/s of the two pair loops")
    axis.set_title("revsph pair loop against this machine's roofs")
    axis.set_ylim(1, 150)
    axis.legend(fontsize=8, loc="lower right")
    axis.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--plot")
    parser.add_argument("--from-json", help="draw --plot from the JSON lines of an earlier run instead of measuring")
    args = parser.parse_args()
    if args.from_json:
        lines = [json.loads(line) for line in open(args.from_json) if line.strip()]
        plot(lines[0], lines[1:], args.plot)
        return
    roof = roofs(args.threads)
    print(json.dumps(roof))
    points = []
    for label, arguments, steps, per_particle_mass in SCENES:
        point = measure(label, arguments, steps, per_particle_mass, args.threads)
        point["share_of_peak"] = point["gflops"] / roof["peak_gflops"]
        print(json.dumps(point))
        points.append(point)
    if args.plot:
        plot(roof, points, args.plot)


if __name__ == "__main__":
    main()
