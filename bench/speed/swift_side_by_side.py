#!/usr/bin/python3
"""revsph beside SWIFT (the public SPH code) on cases/perturbed_box.toml, in
one script: alternating rounds, medians of particle-steps per second and of
peak memory.

    /usr/bin/python3 bench/speed/swift_side_by_side.py \\
        --swift-vec /work/hswift/swift-vec/swift \\
        --swift-scalar /work/hswift/swift-scalar/swift \\
        [--swift-source DIR] [--rounds 5] [--steps 64] [--threads 2] \\
        [--neighbours 17,32,64] [--work /tmp/revsph-swift] [--lock FILE]

Needs build/revsph (bash tools/build.sh), /usr/bin/time, h5py, numpy and
scipy. A SWIFT binary that does not exist is built when --swift-source names
a SWIFT source tree (a checkout or `git archive` of its repository): the tree
is copied to the binary's folder, then `./autogen.sh`, `./configure
--with-hydro-dimension=2 --with-hydro=gadget2 --with-kernel=wendland-C2
--disable-mpi --enable-compiler-warnings=yes` (plus `--disable-hand-vec` for
the scalar build) and `make -j2` (about 4 minutes each on 2 cores). The
warnings option drops -Werror only: SWIFT's hand-vectorised Gadget-2 path
passes const pointers to non-const parameters, which its default -Werror
refuses with GCC 12. With --lock FILE the script waits until
FILE does not exist, creates it for each round (and for the builds and the
preparation) and removes it after, so that no other timing runs beside it.

What one round runs, for each neighbour count N (17, 32, 64), in this order:
revsph int64 lattice, revsph `lattice.width="double"` (the float
reference), SWIFT with its hand-vectorised kernels (configure's default,
what its users run), SWIFT with --disable-hand-vec. Each is one process
under `/usr/bin/time -v` (peak memory: its maximum resident set size).

Held fixed between the codes:
- the particles: SWIFT's initial conditions are written from revsph's own
  step-0 snapshot of the scene (`revsph run ... --steps 0 --set
  output.enabled=true`): the same 262 144 positions (512 x 512 jittered by
  0.05 dr), masses rho dr^2, velocity 0, u = P / ((gamma - 1) rho) = 1.5,
  the periodic unit box, 2D, gamma = 5/3 (SWIFT's default adiabatic index);
- the kernel, Wendland C2, and its support: revsph `kernel.support = X` with
  pi X^2 = N, i.e. X = sqrt(N / pi) spacings; SWIFT's support is
  H = kernel_gamma h (kernel_gamma = 1.897367 for Wendland C2 in 2D) with
  h = resolution_eta times the mean spacing at its converged density, so
  eta = X / kernel_gamma, SWIFT's own "target neighbours" pi (gamma eta)^2
  = N. A short check run per N reads SWIFT's smoothing lengths back and
  counts the particles inside each particle's support (self included) on
  the same positions, beside the count inside revsph's R; if SWIFT's mean
  H misses X dr by more than 0.2%, eta is scaled by X dr / mean H once and
  checked again. The table gives both counts;
- the time step: revsph's dt (its snapshot's `dt`, courant 0.1: dt = 0.1 R
  / c); SWIFT runs from t = 0 to STEPS dt with dt_min = 0.99999 dt and
  dt_max = 1.00001 dt (its integer time line then puts every particle in
  the bin of exactly dt) and CFL_condition 0.2, so that its CFL estimate
  (0.2 H / c at rest) never binds below dt_max. Every run's timesteps file
  is checked: every step updates all particles and has time-step dt; a run
  that does not is reported as such;
- every particle active every step, STEPS steps (a power of 2, default 64),
  THREADS threads (SWIFT --threads, revsph --threads), no snapshots
  (revsph --no-output, SWIFT --no-io, statistics only at t = 0), no
  pinning.

What is measured: revsph's `particle_steps_per_second` from its --json
summary (its step loop, `wall_seconds`, setup excluded); for SWIFT the sum
of the wall-clock column of steps 1..STEPS of its timesteps file (step 0
there is its set-up: reading, tree, first density and force), and
particles * steps / that sum. Each step's time includes SWIFT's tree
rebuilds and drifts, as revsph's includes its sort by cell.

Not held fixed (they are the two programs as they are):
- SWIFT adapts each particle's smoothing length every step (the density
  loop iterates h to tolerance 1e-4 in its ghost); revsph's support is one
  constant length;
- SWIFT's Gadget-2 scheme computes the Monaghan artificial viscosity
  (alpha 0.8) and the h-gradient terms in its force loop, and its time
  step estimate; revsph's perturbed_box has no viscosity;
- SWIFT works in single precision (positions double), revsph in int64
  lattice integers with double arithmetic, or double;
- the compilers' flags: SWIFT's configure picks its own (-flto -O3
  -ffast-math -funroll-loops, -march= its guess of the CPU, plus the highest
  SIMD flag the CPU has: on the project's AMD EPYC, whose family it does not
  know, -march=amdfam10 -mavx512vbmi, i.e. AVX-512 without FMA; the scalar
  build gets the same flags and is auto-vectorised with them). The script
  prints the CFLAGS each SWIFT build reports in its timesteps header.
  revsph is built -O3 -ffp-contract=off without fast-math, its batched
  pair loop in a baseline and an AVX2 form;
- SWIFT's task-based threading and cell tree against revsph's OpenMP loops
  over a cell list.

Other processes: the machine has 2 cores and 2 threads run, so any other
job slows a run. Before each timed run the script waits until the cores are
less than 5% busy (over 2 s); after it, it compares the machine's busy time
(/proc/stat) with the run's own CPU time, and a run during which other
processes took more than 5% of the cores is thrown away and run again (the
count is in the JSON lines as `retries`, the load as `foreign_load`).

Output: progress on stderr, then markdown tables of the medians (rates with
their min-max, the ratio of the medians revsph int64 / SWIFT hand-vectorised
and the spread of that ratio within the rounds, peak memory, the matched
supports and neighbour counts), and the SWIFT builds' flags. Every run is appended as one
JSON line to WORK/runs.jsonl; the tables are also written to WORK/table.md.
"""
import argparse
import glob
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENE = os.path.join(ROOT, "cases", "perturbed_box.toml")
KERNEL_GAMMA = 1.897367  # SWIFT's Wendland C2 support / h in 2D (src/kernel_hydro.h)
GAMMA = 5.0 / 3.0
PRESSURE = 1.0
RHO = 1.0
CONFIGS = ("revsph-int64", "revsph-double", "swift-vec", "swift-scalar")


def log(*args):
    print(*args, file=sys.stderr, flush=True)


class Lock:
    """Waits until `path` is absent, then holds it (content 'hswift') until release."""

    def __init__(self, path):
        self.path = path
        self.held = False

    def acquire(self):
        if not self.path:
            return
        while True:
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
                os.write(fd, b"hswift\n")
                os.close(fd)
                self.held = True
                return
            except FileExistsError:
                time.sleep(10)

    def release(self):
        if self.held:
            os.unlink(self.path)
            self.held = False

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()


def busy_seconds():
    """CPU seconds the whole machine has spent busy (all cores), from /proc/stat."""
    with open("/proc/stat") as f:
        fields = [int(v) for v in f.readline().split()[1:]]
    idle = fields[3] + fields[4]  # idle, iowait
    return (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def wait_idle(threshold=0.05, interval=2.0):
    """Waits until the machine's cores are busy less than `threshold` of the time over `interval`."""
    cores = os.cpu_count()
    waited = 0.0
    while True:
        before = busy_seconds()
        time.sleep(interval)
        load = (busy_seconds() - before) / (interval * cores)
        if load < threshold:
            if waited > 0:
                log(f"  (waited {waited:.0f} s for other processes to finish)")
            return
        waited += interval


class Contended(Exception):
    pass


def timed(command, cwd=None, env=None, max_foreign=0.05):
    """Runs `command` under /usr/bin/time -v on an idle machine; returns (stdout, stderr, max RSS bytes,
    foreign load). Raises Contended when other processes took more than `max_foreign` of the cores
    while it ran (the machine's busy time minus the command's own CPU time)."""
    if max_foreign < 1.0:
        wait_idle()
    before, started = busy_seconds(), time.time()
    out = subprocess.run(["/usr/bin/time", "-v"] + command, cwd=cwd, env=env, capture_output=True, text=True)
    busy, elapsed = busy_seconds() - before, time.time() - started
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({out.returncode}):\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}")
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", out.stderr)
    own = sum(float(re.search(rf"{name} time \(seconds\): ([0-9.]+)", out.stderr).group(1)) for name in ("User", "System"))
    foreign = max(0.0, busy - own) / (elapsed * os.cpu_count())
    if foreign > max_foreign:
        raise Contended(f"other processes took {foreign:.0%} of the cores during {' '.join(command[:2])}")
    return out.stdout, out.stderr, int(rss.group(1)) * 1024, foreign


def uncontended(run, tries=5):
    """Calls run() until a call is not contended (at most `tries` times); the result gets `retries`."""
    for attempt in range(tries):
        try:
            result = run()
            result["retries"] = attempt
            return result
        except Contended as why:
            log(f"  {why}: run again")
    raise RuntimeError(f"still contended after {tries} tries")


def build_swift(binary, source, hand_vec):
    folder = os.path.dirname(os.path.abspath(binary))
    if os.path.basename(binary) != "swift":
        raise SystemExit(f"{binary}: a SWIFT binary to build must be named swift (FOLDER/swift)")
    if not source:
        raise SystemExit(f"{binary} does not exist and no --swift-source to build it from")
    log(f"building {binary} from {source} ({'hand-vectorised' if hand_vec else '--disable-hand-vec'})")
    if os.path.exists(folder):
        shutil.rmtree(folder)
    shutil.copytree(source, folder, symlinks=True)
    # --enable-compiler-warnings=yes: warnings without -Werror; SWIFT's hand-vectorised Gadget-2 calls pass
    # const pointers to non-const parameters, which -Werror (its default) refuses. Both builds alike.
    flags = ["--with-hydro-dimension=2", "--with-hydro=gadget2", "--with-kernel=wendland-C2", "--disable-mpi",
             "--enable-compiler-warnings=yes"]
    if not hand_vec:
        flags.append("--disable-hand-vec")
    with open(os.path.join(folder, "build.log"), "w") as build_log:
        for step in (["./autogen.sh"], ["./configure"] + flags, ["make", "-j2"]):
            log("  " + " ".join(step))
            subprocess.run(step, cwd=folder, stdout=build_log, stderr=subprocess.STDOUT, check=True)
    if not os.path.exists(binary):
        raise SystemExit(f"{binary}: not built (see {folder}/build.log)")


def revsph_snapshot(revsph, support, folder):
    """revsph's step-0 snapshot of the scene at this support: positions, masses, dt."""
    os.makedirs(folder, exist_ok=True)
    for old in glob.glob(os.path.join(folder, "*")):
        if os.path.isfile(old):
            os.unlink(old)
    subprocess.run([revsph, "run", SCENE, "--steps", "0", "--threads", "2", "--set", "output.enabled=true",
                    "--set", f"kernel.support={support!r}", "--out", folder], check=True, capture_output=True)
    paths = sorted(glob.glob(os.path.join(folder, "**", "*.h5"), recursive=True))
    if not paths:
        raise RuntimeError(f"revsph wrote no snapshot in {folder}")
    sys.path.insert(0, os.path.join(ROOT, "python"))
    import revsph as revsph_python
    snapshot = revsph_python.read_snapshot(paths[0])
    x = np.asarray(snapshot.x, dtype=np.float64)
    return {"x": x, "mass": np.asarray(snapshot.mass, dtype=np.float64), "dt": float(snapshot.metadata["dt"]),
            "id": np.asarray(snapshot.id), "path": paths[0]}


def write_swift_ics(path, state, h):
    n = len(state["mass"])
    coords = np.zeros((n, 3))
    coords[:, :2] = np.mod(state["x"][:, :2], 1.0)
    with h5py.File(path, "w") as f:
        header = f.create_group("Header")
        header.attrs["BoxSize"] = [1.0, 1.0, 1.0]
        header.attrs["NumPart_Total"] = [n, 0, 0, 0, 0, 0]
        header.attrs["NumPart_Total_HighWord"] = [0, 0, 0, 0, 0, 0]
        header.attrs["NumPart_ThisFile"] = [n, 0, 0, 0, 0, 0]
        header.attrs["Time"] = 0.0
        header.attrs["NumFilesPerSnapshot"] = 1
        header.attrs["MassTable"] = [0.0] * 6
        header.attrs["Flag_Entropy_ICs"] = [0] * 6
        header.attrs["Dimension"] = 2
        units = f.create_group("Units")
        for name in ("Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)",
                     "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"):
            units.attrs[name] = 1.0
        gas = f.create_group("PartType0")
        gas.create_dataset("Coordinates", data=coords)
        gas.create_dataset("Velocities", data=np.zeros((n, 3), dtype=np.float32))
        gas.create_dataset("Masses", data=state["mass"].astype(np.float32))
        gas.create_dataset("SmoothingLength", data=np.full(n, h, dtype=np.float32))
        gas.create_dataset("InternalEnergy", data=np.full(n, PRESSURE / ((GAMMA - 1.0) * RHO), dtype=np.float32))
        gas.create_dataset("ParticleIDs", data=np.asarray(state["id"], dtype=np.uint64) + 1)


def write_swift_params(path, ics, dt, steps, eta):
    text = f"""# perturbed_box for SWIFT, written by bench/speed/swift_side_by_side.py
InternalUnitSystem:
  UnitMass_in_cgs:     1
  UnitLength_in_cgs:   1
  UnitVelocity_in_cgs: 1
  UnitCurrent_in_cgs:  1
  UnitTemp_in_cgs:     1
TimeIntegration:
  time_begin: 0.
  time_end:   {dt * steps!r}
  dt_min:     {dt * 0.99999!r}
  dt_max:     {dt * 1.00001!r}
Snapshots:
  basename:   box
  time_first: 0.
  delta_time: 1e10
Statistics:
  delta_time: 1e10
Restarts:
  enable: 0
SPH:
  resolution_eta: {eta!r}
  CFL_condition:  0.2
InitialConditions:
  file_name: {ics}
  periodic:  1
"""
    with open(path, "w") as f:
        f.write(text)


def parse_timesteps(path):
    header = {}
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                m = re.match(r"# (CFLAGS|Config|Compiler|No\. of neighbours|Eta|Hydrodynamic kernel): ?(.*)", line)
                if m:
                    header[m.group(1)] = m.group(2).strip()
                continue
            fields = line.split()
            if len(fields) < 15:
                continue
            rows.append({"step": int(fields[0]), "time": float(fields[1]), "dt": float(fields[4]),
                         "updates": int(fields[7]), "wall_ms": float(fields[12]), "props": int(fields[13])})
    return header, rows


def run_swift(binary, params, folder, threads, particles, steps, dt, keep_io=False, max_foreign=0.05):
    if os.path.exists(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    command = [binary, "--hydro", f"--threads={threads}", params]
    if not keep_io:
        command.insert(1, "--no-io")
    stdout, _, rss, foreign = timed(command, cwd=folder, max_foreign=max_foreign)
    with open(os.path.join(folder, "swift.log"), "w") as f:
        f.write(stdout)
    header, rows = parse_timesteps(os.path.join(folder, "timesteps.txt"))
    loop = [r for r in rows if r["step"] >= 1]
    seconds = sum(r["wall_ms"] for r in loop) / 1000.0
    all_active = len(loop) == steps and all(r["updates"] == particles for r in loop)
    fixed_dt = len(loop) == steps and all(abs(r["dt"] / dt - 1.0) < 1e-5 for r in loop)
    setup = [r["wall_ms"] / 1000.0 for r in rows if r["step"] == 0]
    return {"wall_seconds": seconds, "particle_steps_per_second": particles * steps / seconds,
            "peak_rss_bytes": rss, "foreign_load": foreign, "steps_done": len(loop), "all_active": all_active, "fixed_dt": fixed_dt,
            "updates_min": min((r["updates"] for r in loop), default=0),
            "dt_seen": sorted({r["dt"] for r in loop}), "setup_seconds": setup[0] if setup else None,
            "step_props": sorted({r["props"] for r in loop}), "header": header}


def run_revsph(revsph, support, width, steps, threads):
    command = [revsph, "run", SCENE, "--steps", str(steps), "--threads", str(threads), "--no-output", "--json",
               "--set", f"kernel.support={support!r}"]
    if width != "int64":
        command += ["--set", f'lattice.width="{width}"']
    stdout, _, rss, foreign = timed(command)
    d = json.loads(stdout.strip().splitlines()[-1])
    if d["lattice"] != width:
        raise RuntimeError(f"asked for the {width} lattice, ran {d['lattice']}")
    return {"wall_seconds": d["wall_seconds"], "particle_steps_per_second": d["particle_steps_per_second"],
            "peak_rss_bytes": rss, "foreign_load": foreign, "revsph_peak_rss_bytes": d.get("peak_rss_bytes"), "state_hash": d.get("state_hash"),
            "lattice": d["lattice"], "support_factor": d["support_factor"], "particles": d["particles"], "steps_done": d["steps"],
            "dt": d["dt"]}


def neighbour_counts(x, radius):
    from scipy.spatial import cKDTree
    points = np.mod(x[:, :2], 1.0)
    tree = cKDTree(points, boxsize=1.0)
    counts = tree.query_ball_point(points, r=radius, return_length=True)
    return float(np.mean(counts))


def check_swift_support(binary, params_writer, folder, threads, particles, dt, spacing, support):
    """A 2-step run that writes its final snapshot: SWIFT's mean support H over revsph's R = X dr."""
    params = params_writer(2)
    run = run_swift(binary, params, folder, threads, particles, 2, dt, keep_io=True, max_foreign=1.0)
    snapshots = sorted(glob.glob(os.path.join(folder, "box_*.hdf5")))
    with h5py.File(snapshots[-1], "r") as f:
        h = f["PartType0/SmoothingLengths"][:].astype(np.float64)
        x = f["PartType0/Coordinates"][:]
    H = KERNEL_GAMMA * h
    return {"mean_H_over_R": float(np.mean(H) / (support * spacing)), "min_H_over_R": float(np.min(H) / (support * spacing)),
            "max_H_over_R": float(np.max(H) / (support * spacing)), "neighbours": neighbour_counts(x, H),
            "all_active": run["all_active"], "fixed_dt": run["fixed_dt"]}


def median(values):
    return statistics.median(values) if values else float("nan")


def prepare_case(args, n, folder):
    """revsph's step-0 snapshot at N neighbours, SWIFT's ICs and parameters, its support matched and checked."""
    support = math.sqrt(n / math.pi)
    state = revsph_snapshot(args.revsph, support, os.path.join(folder, "revsph-ic"))
    particles = len(state["mass"])
    spacing = 1.0 / math.sqrt(particles)
    ics = os.path.join(folder, "ics.hdf5")
    eta_nominal = support / KERNEL_GAMMA
    write_swift_ics(ics, state, eta_nominal * spacing)
    eta = [eta_nominal]

    def writer(steps):
        path = os.path.join(folder, f"swift_{steps}.yml")
        write_swift_params(path, ics, state["dt"], steps, eta[0])
        return path

    def check():
        return check_swift_support(args.swift_vec, writer, os.path.join(folder, "check"), args.threads,
                                   particles, state["dt"], spacing, support)

    result = check()
    log(f"N={n}: X={support:.4f} dr, eta={eta[0]:.5f}: SWIFT mean H/R {result['mean_H_over_R']:.4f}, "
        f"{result['neighbours']:.2f} inside H")
    calibrated = abs(result["mean_H_over_R"] - 1.0) > 0.002
    if calibrated:
        eta[0] = eta_nominal / result["mean_H_over_R"]
        result = check()
        log(f"  eta -> {eta[0]:.5f}: SWIFT mean H/R {result['mean_H_over_R']:.4f}, "
            f"{result['neighbours']:.2f} inside H")
    return {"support": support, "eta": eta[0], "eta_nominal": eta_nominal, "calibrated": calibrated,
            "dt": state["dt"], "particles": particles, "params": writer(args.steps), "check": result,
            "revsph_neighbours": neighbour_counts(state["x"], support * spacing)}


def run_round(args, r, cases, results, work, runs_path):
    """One round: every neighbour count, every configuration, in the order of CONFIGS."""
    for n, case in cases.items():
        for config in CONFIGS:
            if config.startswith("revsph"):
                res = uncontended(lambda: run_revsph(args.revsph, case["support"], config.split("-")[1],
                                                     args.steps, args.threads))
            else:
                binary = args.swift_vec if config == "swift-vec" else args.swift_scalar
                res = uncontended(lambda: run_swift(binary, case["params"], os.path.join(work, f"n{n}", config),
                                                    args.threads, case["particles"], args.steps, case["dt"]))
            results[(n, config)].append(res)
            with open(runs_path, "a") as f:
                f.write(json.dumps({"kind": "run", "round": r, "neighbours": n, "config": config,
                                    **{k: v for k, v in res.items() if k != "header"}}) + "\n")
            log(f"round {r} N={n} {config}: {res['particle_steps_per_second'] / 1e6:.3f} M particle-steps/s, "
                f"{res['peak_rss_bytes'] / 2**20:.0f} MiB"
                + ("" if config.startswith("revsph") else
                   f", all active {res['all_active']}, dt fixed {res['fixed_dt']}"))


def report(args, cases, results, minutes):
    """The markdown tables of medians, memory and the matching checks."""
    neighbours = list(cases)
    lines = [f"{args.rounds} rounds, {args.steps} steps, {args.threads} threads, "
             f"{cases[neighbours[0]]['particles']} particles; medians (min-max) in M particle-steps/s", "",
             "| neighbours (support X dr) | revsph int64 | revsph double | SWIFT hand-vec | SWIFT scalar | "
             "revsph int64 / SWIFT hand-vec | revsph int64 / SWIFT scalar |",
             "|---|---|---|---|---|---|---|"]
    for n in neighbours:
        cells = []
        med = {}
        for config in CONFIGS:
            rates = [x["particle_steps_per_second"] / 1e6 for x in results[(n, config)]]
            med[config] = median(rates)
            cells.append(f"{med[config]:.2f} ({min(rates):.2f}-{max(rates):.2f})")
        lines.append(f"| {n} ({cases[n]['support']:.3f}) | " + " | ".join(cells) +
                     f" | **{med['revsph-int64'] / med['swift-vec']:.2f}** | {med['revsph-int64'] / med['swift-scalar']:.2f} |")
    lines += ["", "Ratio revsph int64 / SWIFT hand-vec within each round (min-max): " +
              ", ".join(f"N={n} " + "{:.2f}-{:.2f}".format(*minmax(
                  [a["particle_steps_per_second"] / b["particle_steps_per_second"]
                   for a, b in zip(results[(n, "revsph-int64")], results[(n, "swift-vec")])])) for n in neighbours)]
    lines += ["", "Peak memory (maximum resident set size, median, MiB):", "",
              "| neighbours | revsph int64 | revsph double | SWIFT hand-vec | SWIFT scalar |", "|---|---|---|---|---|"]
    for n in neighbours:
        cells = [f"{median([x['peak_rss_bytes'] for x in results[(n, c)]]) / 2**20:.0f}" for c in CONFIGS]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    lines += ["", "Matched supports and checks:", "",
              "| neighbours | dt | revsph R/dr | particles inside R (revsph) | SWIFT eta | SWIFT mean H/R (min-max) | "
              "particles inside H (SWIFT) | SWIFT runs all active, dt fixed |", "|---|---|---|---|---|---|---|---|"]
    for n in neighbours:
        case = cases[n]
        swift_runs = results[(n, "swift-vec")] + results[(n, "swift-scalar")]
        ok = sum(1 for x in swift_runs if x["all_active"] and x["fixed_dt"])
        c = case["check"]
        lines.append(f"| {n} | {case['dt']:.4e} | {case['support']:.4f} | {case['revsph_neighbours']:.2f} | "
                     f"{case['eta']:.5f}{' (calibrated)' if case['calibrated'] else ''} | "
                     f"{c['mean_H_over_R']:.4f} ({c['min_H_over_R']:.3f}-{c['max_H_over_R']:.3f}) | "
                     f"{c['neighbours']:.2f} | {ok} of {len(swift_runs)} |")
    lines.append("")
    for config in ("swift-vec", "swift-scalar"):
        header = results[(neighbours[0], config)][0]["header"]
        lines.append(f"- {config}: CFLAGS `{header.get('CFLAGS', '?')}`; configure `{header.get('Config', '?')}`")
    lines.append("- setup excluded; SWIFT set-up (step 0) median "
                 + ", ".join(f"N={n} {median([x['setup_seconds'] for x in results[(n, 'swift-vec')]]):.2f} s"
                             for n in neighbours))
    all_runs = [x for runs in results.values() for x in runs]
    lines.append(f"- runs run again for other processes' load: {sum(x['retries'] for x in all_runs)}; "
                 f"largest load of others during a kept run: {max(x['foreign_load'] for x in all_runs):.1%} of the cores")
    lines.append(f"- wall time of the script: {minutes:.1f} min")
    return "\n".join(lines)


def minmax(values):
    return min(values), max(values)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--swift-vec", required=True, help="SWIFT binary with hand-vectorised kernels (FOLDER/swift)")
    p.add_argument("--swift-scalar", required=True, help="SWIFT binary built with --disable-hand-vec")
    p.add_argument("--swift-source", help="SWIFT source tree to build a missing binary from")
    p.add_argument("--revsph", default=os.path.join(ROOT, "build", "revsph"))
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--steps", type=int, default=64)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--neighbours", default="17,32,64")
    p.add_argument("--work", default="/tmp/revsph-swift")
    p.add_argument("--lock", help="lock file held during builds, preparation and each round")
    args = p.parse_args()
    if args.steps < 2 or args.steps & (args.steps - 1):
        raise SystemExit("--steps must be a power of 2 (SWIFT's time line then holds dt exactly)")
    if args.rounds < 1:
        raise SystemExit("--rounds must be at least 1")
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    runs_path = os.path.join(work, "runs.jsonl")
    lock = Lock(args.lock)
    started = time.time()

    for binary, hand_vec in ((args.swift_vec, True), (args.swift_scalar, False)):
        if not os.path.exists(binary):
            with lock:
                build_swift(binary, args.swift_source, hand_vec)

    cases = {}
    with lock:
        for n in (int(n) for n in args.neighbours.split(",")):
            cases[n] = prepare_case(args, n, os.path.join(work, f"n{n}"))
            with open(runs_path, "a") as f:
                f.write(json.dumps({"kind": "case", "neighbours": n, **cases[n]}) + "\n")

    results = {(n, c): [] for n in cases for c in CONFIGS}
    for r in range(1, args.rounds + 1):
        with lock:
            run_round(args, r, cases, results, work, runs_path)

    text = report(args, cases, results, (time.time() - started) / 60)
    with open(os.path.join(work, "table.md"), "w") as f:
        f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
