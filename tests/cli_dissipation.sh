#!/usr/bin/env bash
# The reversible sponge from the command line, on a 60 km T-REX channel:
# the roundtrip comes back with every integer and buffer (and reports the
# buffers' bits at the turn), a restart from a mid-run snapshot gives the
# straight run's state (the buffers are in the snapshot), and the
# irreversible sponge, as a control, does not come back. Also: the time
# series' energy columns add up to its total.
. "$(dirname "$0")/cli_helpers.sh" "$@"
scene=(--set 'domain.size=[60000.0,26000.0]' --set terrain.crest=30000.0 --set particles.spacing=1000.0
       --set initial.relaxation_steps=20 --set initial.density_matching_sweeps=10 --set sponge.rate=0.05)

"$revsph" roundtrip "$cases/trex_baseline.toml" "${scene[@]}" --steps 150 --no-output --json > rt.txt 2>/dev/null
check "buffered roundtrip exits 0" test $? -eq 0
check "exact" test "$(field rt.txt exact)" = True
check "buffers hold bits at the turn" test "$(field rt.txt buffer_bits_total_turn)" -gt 1000
check "and none at the end" test "$(field rt.txt buffer_bits_total)" -eq 0
check "info: reversible (buffered)" grep -q "reversible (buffered)" <("$revsph" info "$cases/trex_baseline.toml" "${scene[@]}")

"$revsph" run "$cases/trex_baseline.toml" "${scene[@]}" --set output.every_steps=40 --steps 80 --out straight > /dev/null 2>&1
"$revsph" run --restart straight/trex_baseline_000000040.h5 --steps 40 --out restarted > /dev/null 2>&1
"$revsph" diff straight/trex_baseline_000000080.h5 restarted/trex_baseline_000000080.h5 > diff.txt
check "restart from a damped snapshot: identical" test $? -eq 0
"$revsph" diff straight/trex_baseline_000000040.h5 straight/trex_baseline_000000080.h5 > /dev/null
check "control: diff sees two different states" test $? -eq 1

# The time series' energy parts add up to its total, the well-balancing
# background included (in this scene it is the largest part after the
# internal energy, so leaving it out misses by far more than the tolerance).
sum_check() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import csv, sys
parts = ["kinetic_J", "internal_J", "gravitational_J", "wall_J"] + (["background_J"] if sys.argv[2] == "all" else [])
rows = list(csv.DictReader(open(sys.argv[1])))
worst = max(abs(sum(float(r[p]) for p in parts) - float(r["total_J"])) / abs(float(r["total_J"])) for r in rows)
sys.exit(0 if rows and worst < 1e-14 else 1)
PY
}
check "time series: the energy parts add up to total_J" sum_check straight/trex_baseline_timeseries.csv all
! sum_check straight/trex_baseline_timeseries.csv without_background
check "control: without background_J they do not" test $? -eq 0

"$revsph" roundtrip "$cases/trex_baseline.toml" "${scene[@]}" --set sponge.reversible=false --steps 150 --no-output > plain.txt 2>/dev/null
check "control: the irreversible sponge's roundtrip exits 1" test $? -eq 1
grep -q "irreversible: Rayleigh sponge" plain.txt
check "and it is listed as irreversible" test $? -eq 0

echo "$failures failed"
test "$failures" -eq 0
