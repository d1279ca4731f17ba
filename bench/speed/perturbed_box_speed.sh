#!/usr/bin/env bash
# Speed and memory of the matched comparison scene, lattice against plain
# double measured side by side in one run (alternating, so drifts in machine
# load hit both alike). Writes CSV to stdout-named file and prints medians.
#
#   bash bench/speed/perturbed_box_speed.sh [RUNS=5] [STEPS=100] [THREADS=2] [OUT=bench/results/perturbed_box_speed.csv]
#
# CSV schema: run, width, threads, particles, steps, wall_seconds,
# particle_steps_per_second, peak_rss_bytes, bytes_per_particle, state_hash
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
runs=${1:-5}
steps=${2:-100}
threads=${3:-2}
out=${4:-bench/results/perturbed_box_speed.csv}
mkdir -p "$(dirname "$out")"
echo "run,width,threads,particles,steps,wall_seconds,particle_steps_per_second,peak_rss_bytes,bytes_per_particle,state_hash" > "$out"
for run in $(seq 1 "$runs"); do
  for width in int64 double; do
    build/revsph run cases/perturbed_box.toml --steps "$steps" --threads "$threads" --no-output \
      --set lattice.width="$width" --json 2>/dev/null | tail -1 | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f\"$run,$width,{d['threads']},{d['particles']},{d['steps']},{d['wall_seconds']:.4f},{d['particle_steps_per_second']:.0f},{d['peak_rss_bytes']},{d['peak_rss_bytes'] / d['particles']:.1f},{d['state_hash']}\")" >> "$out"
  done
done
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
median = {}
for width in ("int64", "double"):
    rates = [float(r["particle_steps_per_second"]) for r in rows if r["width"] == width]
    memory = [float(r["bytes_per_particle"]) for r in rows if r["width"] == width]
    median[width] = statistics.median(rates)
    print(f"{width:7s} median {median[width] / 1e6:.3f} M particle-steps/s over {len(rates)} runs "
          f"(min {min(rates) / 1e6:.3f}, max {max(rates) / 1e6:.3f}); peak RSS {statistics.median(memory):.0f} bytes/particle")
print(f"lattice overhead (double rate / int64 rate - 1): {median['double'] / median['int64'] - 1:+.1%}")
PY
