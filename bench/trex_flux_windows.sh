#!/usr/bin/env bash
# The T-REX metrics hour by hour, beside linear theory's own start-up
# (issue 4): for each one-hour window of a run's snapshots,
# tools/mountain_waves.py (w against the hydrostatic solution, M(z)/M_L),
# tools/linear_transient.py (the linear initial-value problem with the
# run's sponge, M/M_L averaged over the same snapshot times) and
# tools/flux_arrival.py (the group-velocity estimate). Writes the window's
# profile to bench/results/trex_profile_<NAME>_from_<start>s.csv.
#
#   bash bench/trex_flux_windows.sh RUN_DIR [START_S=14400] [END_S=28800] [NAME=dr500]
#
# A 4 h run continued to 8 h: build/revsph run --restart
# bench/results/trex_runs/dr500_quiet/trex_baseline_000022822.h5 --until 28800
# --out bench/results/trex_runs/dr500_8h --json
set -euo pipefail
cd "$(dirname "$0")/.."
run=$1
start=${2:-14400}
end=${3:-28800}
name=${4:-dr500}
python=/usr/bin/python3
first=$(ls "$run"/trex_baseline_0*.h5 | head -1)
# The run's sponge rate and spacing, from the scene stored in its snapshots.
read -r rate spacing < <($python - "$first" <<'PY'
import sys
sys.path.insert(0, "tools")
import h5py
from snapshot_scene import scene_of
scene = scene_of(h5py.File(sys.argv[1], "r"))
print(scene.get("sponge", {}).get("rate", 0.005), scene["particles"]["spacing"])
PY
)
echo "run $run: sponge rate $rate 1/s, spacing $spacing m"
for ((from = start; from < end; from += 3600)); do
  to=$((from + 3600))
  files=$($python - "$run" "$from" "$to" <<'PY'
import glob, h5py, sys
run, low, high = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
paths = sorted(glob.glob(run + "/trex_baseline_0*.h5"))
print(" ".join(p for p in paths if low - 10 <= float(h5py.File(p, "r").attrs["time"]) <= high + 10))
PY
)
  times=$($python -c "import h5py, sys; print(' '.join(str(round(float(h5py.File(p, 'r').attrs['time']))) for p in sys.argv[1:]))" $files)
  profile=bench/results/trex_profile_${name}_from_${from}s.csv
  echo "window $from-$to s, snapshots at $times s"
  $python tools/mountain_waves.py $files --spacing "$spacing" --json --profile-csv "$profile" |
    $python -c "import json, sys; m = json.load(sys.stdin); print('  model: mean M/M_L {:.3f} (min {:.3f}, max {:.3f}), w correlation {:.3f}, peak ratio {:.3f}'.format(m['M_over_ML_mean_1km_to_zb'], m['M_over_ML_min_1km_to_zb'], m['M_over_ML_max_1km_to_zb'], m['w_pattern_correlation'], m['w_peak_ratio']))"
  $python tools/mountain_waves.py $files --spacing "$spacing" --json --form transient --sponge-rate "$rate" |
    $python -c "import json, sys; m = json.load(sys.stdin); print('  w against the linear initial-value solution: correlation {:.3f}, relative rms error {:.3f}, peak ratio {:.3f}'.format(m['w_pattern_correlation'], m['w_relative_rms_error'], m['w_peak_ratio']))"
  $python tools/linear_transient.py --times $times --sponge-rate "$rate" --heights 1000 6500 10000 15000 19000 --profile "$profile" |
    sed -n '2p;4,$p' | sed 's/^# /  linear initial-value: /; s/^\([0-9]\)/  z, linear, model: \1/'
  $python tools/flux_arrival.py --times $times --heights 1000 6500 10000 15000 19000 | tail -5 | sed 's/^/  z, arrival estimate: /'
done
