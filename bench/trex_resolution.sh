#!/usr/bin/env bash
# T-REX baseline at one particle spacing (issue 4): runs 4 h of
# cases/trex_baseline.toml, then tools/mountain_waves.py on the snapshots
# of the last hour (every 900 s: 3 h to 4 h), and appends a row to
# bench/results/trex_resolution.csv. With a second argument it reuses an
# existing run folder instead of running.
# Schema: spacing_m, particles, dt_s, steps, wall_s (run, relaxation
# included), particle_steps_per_s, max_speed_run_m_per_s, then the tool's
# M_over_ML_{min,max,mean}_1km_to_zb, w_pattern_correlation,
# w_relative_rms_error, w_peak_ratio (w against the steady hydrostatic
# solution), the same three against the linear initial-value problem at the
# snapshots' times (startup_*), the run's sponge rate (1/s), kernel support
# (spacings) and background pressure fraction, all three from the scene
# stored in its snapshots, and where the linear w was taken (w_sample:
# "particles", at the particles the model's w comes from, since
# 2026-12-14; the rows before were taken at the bin centres and are in
# trex_resolution_support5_b998_centres.csv).
# Usage: bash bench/trex_resolution.sh SPACING_M [EXISTING_RUN_DIR]
#   RESOLUTION_CSV overrides the output (default bench/results/trex_resolution.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
spacing=$1
python=/usr/bin/python3
dir=${2:-bench/results/trex_runs/dr$spacing}
mkdir -p bench/results "$dir"
if [ -z "${2:-}" ]; then
  "${REVSPH:-build/revsph}" run cases/trex_baseline.toml --threads "${THREADS:-2}" --until 14400 \
    --set "particles.spacing=$spacing" --set "output.directory=\"$dir\"" --json > "$dir/summary.json" 2>/dev/null
fi
summary=$(tail -1 "$dir/summary.json")
# Snapshots of the hour from 3 h to 4 h (a longer run's later ones are left out).
last_hour=$($python - "$dir" <<'PY'
import glob, h5py, sys
paths = sorted(glob.glob(sys.argv[1] + "/trex_baseline_*.h5"))
print(" ".join(p for p in paths if 10790.0 <= float(h5py.File(p, "r").attrs["time"]) <= 14410.0))
PY
)
metrics=$($python tools/mountain_waves.py $last_hour --spacing "$spacing" --json \
  --profile-csv "bench/results/trex_profile_dr$spacing.csv" --plot "docs/figures/trex_w_dr$spacing.png")
# The run's sponge rate, kernel support and beta, from the scene stored in its snapshots.
read -r rate support beta < <($python - $last_hour <<'PY'
import h5py, sys
sys.path.insert(0, "tools")
from snapshot_scene import scene_of
scene = scene_of(h5py.File(sys.argv[1], "r"))
print(scene.get("sponge", {}).get("rate", 0.005), scene.get("kernel", {}).get("support", 3.0),
      scene.get("material", {}).get("background_pressure_fraction", 0.0))
PY
)
startup=$($python tools/mountain_waves.py $last_hour --spacing "$spacing" --json --form transient --sponge-rate "$rate")
out=${RESOLUTION_CSV:-bench/results/trex_resolution.csv}
header="spacing_m,particles,dt_s,steps,wall_s,particle_steps_per_s,max_speed_run_m_per_s,M_over_ML_min,M_over_ML_max,M_over_ML_mean,w_correlation,w_rms_error,w_peak_ratio,startup_correlation,startup_rms_error,startup_peak_ratio,sponge_rate_per_s,support_spacings,background_pressure_fraction,w_sample"
[ -f "$out" ] || echo "$header" > "$out"
if [ "$(head -1 "$out")" != "$header" ]; then
  echo "trex_resolution.sh: $out has another header (an older schema); set RESOLUTION_CSV to a new file" >&2
  exit 2
fi
$python - "$summary" "$metrics" "$startup" "$spacing" "$rate" "$support" "$beta" >> "$out" <<'PY'
import json, sys
s, m, t, spacing = json.loads(sys.argv[1]), json.loads(sys.argv[2]), json.loads(sys.argv[3]), sys.argv[4]
rate, support, beta = (float(v) for v in sys.argv[5:8])
print(f"{spacing},{s['particles']},{s['dt']:.6g},{s['steps_done']},{s['wall_seconds']:.1f},{s['particle_steps_per_second']:.4g},"
      f"{s['max_speed_run']:.4g},{m['M_over_ML_min_1km_to_zb']:.4f},{m['M_over_ML_max_1km_to_zb']:.4f},"
      f"{m['M_over_ML_mean_1km_to_zb']:.4f},{m['w_pattern_correlation']:.4f},{m['w_relative_rms_error']:.4f},{m['w_peak_ratio']:.4f},"
      f"{t['w_pattern_correlation']:.4f},{t['w_relative_rms_error']:.4f},{t['w_peak_ratio']:.4f},{rate:g},{support:g},{beta:g},"
      f"{m['sample']}")
PY
tail -1 "$out"
