#!/usr/bin/env bash
# Dam-break surge front against Martin & Moyce (1952): runs each case on one
# thread to t = 0.76 s (T = t sqrt(2 g / a) = 3.37, past the front's arrival
# at the far wall, T = 3.1) with a snapshot every 0.02 s, then extracts and
# compares the front with tools/dam_break_front.py.
#
#   bash bench/dam_break_front/dam_break_front.sh [CASES="dam_break_coarse dam_break"] [VISCOSITIES="0"]
#
# Each case runs once per viscosity alpha (sph.viscosity; 0: inviscid); a
# viscous run is named <case>_viscosity_<alpha> in the tables.
# dam_break_coarse takes about 20 s, dam_break (24 236 particles, 12 667
# steps) 5-10 minutes on one thread of the project machine.
# Writes bench/results/dam_break_front.csv (the front of every snapshot),
# bench/results/dam_break_front_errors.csv (the error against each Martin &
# Moyce series; schemas in tools/dam_break_front.py) and
# docs/figures/dam_break_front.png. The runs' snapshots stay in a temporary
# folder, named at the end.
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
cases=${1:-dam_break_coarse dam_break}
viscosities=${2:-0}
runs=$(mktemp -d /tmp/dam_break_front.XXXXXX)
folders=()
for case in $cases; do
  for alpha in $viscosities; do
    name=$case
    extra=()
    if [ "$alpha" != 0 ]; then
      name=${case}_viscosity_$alpha
      extra=(--set "sph.viscosity=$alpha" --set "scene.name=\"$name\"")
    fi
    build/revsph run "cases/$case.toml" --until 0.76 --threads 1 --set output.every_time=0.02 "${extra[@]}" \
      --out "$runs/$name" --json 2>/dev/null | tail -1 | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f\"$name: {d['particles']} particles, {d['steps']} steps to t = {d['time']:.4f} s, {d['wall_seconds']:.0f} s wall\")"
    folders+=("$runs/$name")
  done
done
/usr/bin/python3 tools/dam_break_front.py "${folders[@]}" --csv bench/results/dam_break_front.csv \
  --errors bench/results/dam_break_front_errors.csv --plot docs/figures/dam_break_front.png
echo "snapshots: $runs"
