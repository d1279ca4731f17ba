#!/usr/bin/env bash
# Frequency of the standing sound wave (cases/acoustic_box.toml) against
# f = c / L and against the discrete SPH dispersion relation, for
#   - 32, 64, 128, 256 particles per wavelength at R = 3.2 dr (the strip
#     kept 16 particles high), both kernels;
#   - supports R = 2.5, 3, 4, 5 dr at 64 per wavelength, both kernels.
# Not jittered: a lattice jittered by 0.05 dr sets this gas moving at up to
# 26 m/s of its own (measured), 260 times the wave's 0.1 m/s.
# Every run covers about 3 periods, 40 snapshots a period, on one thread;
# the whole sweep took 2-3 minutes on the loaded project machine.
#
#   bash bench/acoustic_frequency/acoustic_frequency.sh [OUT=bench/results/acoustic_frequency.csv]
#
# CSV schema: tools/acoustic_frequency.py (label, case, kernel, spacing_m,
# particles, support_spacings, periods, samples, frequency_hz, analytic_hz,
# relative_error, discrete_hz, discrete_difference, amplitude_ratio).
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
out=${1:-bench/results/acoustic_frequency.csv}
mkdir -p "$(dirname "$out")"
rm -f "$out"
runs=$(mktemp -d /tmp/acoustic_frequency.XXXXXX)
trap 'rm -rf "$runs"' EXIT

# run LABEL PER_WAVELENGTH SUPPORT KERNEL: one run and its row.
run() {
  local label=$1 n=$2 support=$3 kernel=$4
  # dt = 0.1 R / c: 200 steps a period at 64 per wavelength and R = 3.2 dr.
  local steps every
  steps=$(python3 -c "print(round(600 * $n / 64 * 3.2 / $support))")
  every=$(python3 -c "print(max(1, round(5 * $n / 64 * 3.2 / $support)))")
  build/revsph run cases/acoustic_box.toml --threads 1 --steps "$steps" \
    --set particles.spacing="$(python3 -c "print(1 / $n)")" --set "domain.size=[1.0, $(python3 -c "print(16 / $n)")]" \
    --set kernel.support="$support" --set kernel.type="$kernel" \
    --set output.every_steps="$every" --out "$runs/$label" >/dev/null 2>&1
  /usr/bin/python3 tools/acoustic_frequency.py "$runs/$label" --csv "$out" --label "$label"
  rm -rf "${runs:?}/$label"
}

for kernel in wendland_c2 cubic_spline; do
  for n in 32 64 128 256; do run "resolution_${n}_$kernel" "$n" 3.2 "$kernel"; done
  for support in 2.5 3.0 4.0 5.0; do run "support_${support}_$kernel" 64 "$support" "$kernel"; done
done
echo "wrote $out"
