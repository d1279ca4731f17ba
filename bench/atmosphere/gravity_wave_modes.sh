#!/usr/bin/env bash
# Dispersion check of the discrete atmosphere: runs
# cases/gravity_wave_modes.toml for five (horizontal wavelength, vertical
# mode) pairs spanning the hydrostatic regime (k/m 0.05 to 0.87), fits each
# mode's frequency with tools/wave_frequency.py and writes one CSV row per
# mode (schema: the tool's header, plus tag, particles, steps, wall_s).
# Usage: bash bench/atmosphere/gravity_wave_modes.sh [TAG] [extra --set arguments...]
#   TAG names the output (bench/results/gravity_wave_modes_TAG.csv).
#   MODES="WAVELENGTH:N[:CHANNEL] ..." replaces the five modes (m, mode
#   number, channel length in m, a whole number of wavelengths; the
#   wavelength by default). The short waves of the mountain runs, in
#   channels several wavelengths and kernel supports long:
#   MODES="3000:8:12000 4000:8:12000 6000:8:12000 8000:8:16000 12000:8:24000".
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
tag=${1:-baseline}
shift || true
extra=("$@")
python=/usr/bin/python3
out=bench/results/gravity_wave_modes_${tag}.csv
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p bench/results
first=1
# wavelength (m), vertical mode n, channel length (m)
for triple in ${MODES:-200000:5 100000:4 100000:2 40000:2 20000:3}; do
  IFS=: read -r wavelength mode channel <<< "$triple"
  channel=${channel:-$wavelength}
  # About three anelastic periods, at most 4 h of simulated time.
  period=$($python -c "
import math
g,R,cp,T,D=9.81,287.05,1004.675,250.0,26000.0
N=g/math.sqrt(cp*T); H=R*T/g; k=2*math.pi/$wavelength; m=$mode*math.pi/D
print(2*math.pi/(N*k/math.sqrt(k*k+m*m+1/(4*H*H))))")
  # Simulated time, not a step count, so a scene with another dt (a wider
  # kernel support) covers the same periods.
  until=$($python -c "print(min(14400.0, 3*$period))")
  dir="$work/mode_${wavelength}_${mode}_${channel}"
  summary=$(${REVSPH:-build/revsph} run cases/gravity_wave_modes.toml --json --threads "${THREADS:-2}" --until "$until" \
    --set "domain.size=[$channel.0, 26000.0]" --set "wave_mode.horizontal_wavelength=$wavelength.0" \
    --set "wave_mode.vertical_mode=$mode" --set "output.directory=\"$dir\"" --set "output.every_time=1e9" \
    ${extra[@]+"${extra[@]}"} 2>/dev/null | tail -1)
  header=""
  [ $first = 1 ] && header=--header
  row=$($python tools/wave_frequency.py "$dir/gravity_wave_modes_timeseries.csv" --wavelength "$wavelength" --mode "$mode" $header)
  stats=$($python -c "
import json,sys; s=json.loads(sys.argv[1]); print(f\"{s['particles']},{s['steps_done']},{s['wall_seconds']:.1f},{s['max_speed_run']:.4g}\")" "$summary")
  if [ $first = 1 ]; then
    echo "$(echo "$row" | head -1),tag,particles,steps,wall_s,max_speed_run_m_per_s" > "$out"
    row=$(echo "$row" | tail -1)
    first=0
  fi
  echo "$row,$tag,$stats" | tee -a "$out"
done
echo "wrote $out"
