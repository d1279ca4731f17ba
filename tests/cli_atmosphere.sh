#!/usr/bin/env bash
# The atmosphere scenes end to end, short versions:
#  - atmosphere_rest holds its rest state: 1 h of free run below 1e-5 m/s
#    (measured 5.4e-7 over 1 h and 9.0e-7 over 4 h with the density-matched
#    start and beta = 0.995; the acceptance figure is 1e-4 over 4 h);
#  - gravity_wave_modes: the default mode (20 km, n = 3) oscillates within
#    2% of the isothermal compressible dispersion relation (measured -0.05%
#    over 25 min);
#  - flow over conveyed terrain walls without the sponge is bit-reversible;
#  - info names the baseline's sponge reversible (buffered), or irreversible when told.
set -eu
revsph=$1
cases=$2
tools=$(cd "$cases/../tools" && pwd)
python=/usr/bin/python3
json_field() { $python -c "import json,sys; print(json.loads(sys.stdin.read().strip().splitlines()[-1])['$1'])"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

rest=$("$revsph" run "$cases/atmosphere_rest.toml" --until 3600 --threads 1 --json --no-output 2>/dev/null)
speed=$(echo "$rest" | json_field max_speed_run)
echo "atmosphere_rest, 1 h: max_speed_run $speed m/s"
$python -c "import sys; sys.exit(0 if float('$speed') < 1e-5 else 1)"

"$revsph" run "$cases/gravity_wave_modes.toml" --until 1500 --threads 1 --json \
  --set "output.directory=\"$work/modes\"" --set output.every_time=1e9 >/dev/null 2>&1
row=$($python "$tools/wave_frequency.py" "$work/modes/gravity_wave_modes_timeseries.csv" --wavelength 20000 --mode 3)
error=$(echo "$row" | cut -d, -f10)
echo "gravity_wave_modes (20 km, n = 3): frequency error against the compressible relation $error"
$python -c "import sys; sys.exit(0 if abs(float('$error')) < 0.02 else 1)"

# A small mountain channel: 40 km x 26 km at dr = 1 km, 300 steps each way.
small=(--set "domain.size=[40000.0, 26000.0]" --set particles.spacing=1000.0 --set terrain.crest=20000.0
       --set terrain.half_width=4000.0 --set initial.relaxation_steps=200 --set lattice.position_resolution=1e-7)
trip=$("$revsph" roundtrip "$cases/trex_reversible.toml" --steps 300 --threads 2 --json --no-output "${small[@]}" 2>/dev/null)
echo "trex_reversible, small channel, 300 steps each way: exact $(echo "$trip" | json_field exact)"
[ "$(echo "$trip" | json_field exact)" = "True" ]

# The baseline's sponge is buffered (reversible), and info says so; with
# sponge.reversible = false it is listed as irreversible.
"$revsph" info "$cases/trex_baseline.toml" "${small[@]}" > "$work/info.txt" 2>/dev/null
grep -q "reversible (buffered)" "$work/info.txt"
"$revsph" info "$cases/trex_baseline.toml" "${small[@]}" --set sponge.reversible=false > "$work/info.txt" 2>/dev/null
grep -q "irreversible: Rayleigh sponge" "$work/info.txt"
echo "cli_atmosphere: all checks passed"
