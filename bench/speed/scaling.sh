#!/usr/bin/env bash
# Cost against particle count: perturbed_box at spacings giving N from about
# 10^3 to 10^6 particles, int64, 2 threads. CSV schema: particles, steps,
# wall_seconds, particle_steps_per_second, peak_rss_bytes, bytes_per_particle.
#
#   bash bench/speed/scaling.sh [OUT=bench/results/scaling.csv]
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
out=${1:-bench/results/scaling.csv}
mkdir -p "$(dirname "$out")"
echo "particles,steps,wall_seconds,particle_steps_per_second,peak_rss_bytes,bytes_per_particle" > "$out"
# side 32 .. 1024 particles per axis; steps so that each run does ~5e7 particle-steps (at least 20).
for side in 32 64 128 256 512 1024; do
  steps=$(( 50000000 / (side * side) ))
  [ "$steps" -lt 20 ] && steps=20
  build/revsph run cases/perturbed_box.toml --threads 2 --no-output --steps "$steps" \
    --set particles.spacing="$(python3 -c "print(1.0 / $side)")" --json 2>/dev/null | tail -1 | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f\"{d['particles']},{d['steps']},{d['wall_seconds']:.4f},{d['particle_steps_per_second']:.0f},{d['peak_rss_bytes']},{d['peak_rss_bytes'] / d['particles']:.1f}\")" >> "$out"
done
cat "$out"
