#!/usr/bin/env bash
# Forward-back divergence of the plain-double reference against the number
# of steps, beside the lattice (always 0): dam_break_coarse roundtrips of N
# steps each way. CSV schema: width, steps, exact, particles_differing,
# max_position_diff_m.
#
#   bash bench/speed/double_divergence.sh [OUT=bench/results/double_divergence.csv]
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
out=${1:-bench/results/double_divergence.csv}
mkdir -p "$(dirname "$out")"
echo "width,steps,exact,particles_differing,max_position_diff_m" > "$out"
for width in int64 double; do
  for steps in 25 50 100 200 400 800 1600 3000; do
    set +e
    line=$(build/revsph roundtrip --steps "$steps" --no-output --set lattice.width="$width" --json 2>/dev/null | tail -1)
    set -e
    echo "$line" | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f\"$width,$steps,{d['exact']},{d['particles_differing']},{d['max_position_diff']:.6g}\")" >> "$out"
  done
done
cat "$out"
