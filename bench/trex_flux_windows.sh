#!/usr/bin/env bash
# The T-REX metrics hour by hour, beside the flux linear theory itself can
# have delivered by then (issue 4): for each one-hour window of a run's
# snapshots, tools/mountain_waves.py (w against the hydrostatic solution,
# M(z)/M_L) and tools/flux_arrival.py (the group-velocity arrival fraction
# averaged over the same snapshot times). Writes the window's profile to
# bench/results/trex_profile_dr500_from_<start>s.csv.
#
#   bash bench/trex_flux_windows.sh RUN_DIR [START_S=14400] [END_S=28800]
#
# A 4 h run continued to 8 h: build/revsph run --restart
# bench/results/trex_runs/dr500_quiet/trex_baseline_000022822.h5 --until 28800
# --out bench/results/trex_runs/dr500_8h --json
set -euo pipefail
cd "$(dirname "$0")/.."
run=$1
start=${2:-14400}
end=${3:-28800}
python=/usr/bin/python3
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
  profile=bench/results/trex_profile_dr500_from_${from}s.csv
  echo "window $from-$to s, snapshots at $times s"
  $python tools/mountain_waves.py $files --spacing 500 --json --profile-csv "$profile" |
    $python -c "import json, sys; m = json.load(sys.stdin); print('  mean M/M_L {:.3f} (min {:.3f}, max {:.3f}), w correlation {:.3f}, peak ratio {:.3f}'.format(m['M_over_ML_mean_1km_to_zb'], m['M_over_ML_min_1km_to_zb'], m['M_over_ML_max_1km_to_zb'], m['w_pattern_correlation'], m['w_peak_ratio']))"
  $python tools/flux_arrival.py --times $times --heights 1000 6500 10000 15000 19000 --profile "$profile" | tail -5 | sed 's/^/  z, arrived, measured: /'
done
