#!/usr/bin/env bash
# The command line end to end: roundtrip exits 0 with exact recovery and the
# JSON summary on its last line; 1 and 2 threads print the same state_hash.
set -eu
revsph=$1
cases=$2
json_field() { python3 -c "import json,sys; print(json.loads(sys.stdin.read().strip().splitlines()[-1])['$1'])"; }

out1=$("$revsph" roundtrip "$cases/dam_break_coarse.toml" --steps 300 --threads 1 --json --no-output 2>/dev/null)
out2=$("$revsph" roundtrip "$cases/dam_break_coarse.toml" --steps 300 --threads 2 --json --no-output 2>/dev/null)
[ "$(echo "$out1" | json_field exact)" = "True" ]
[ "$(echo "$out2" | json_field max_lattice_diff)" = "0" ]
turn1=$(echo "$out1" | json_field state_hash_turn)
turn2=$(echo "$out2" | json_field state_hash_turn)
echo "state hash at the turn: 1 thread $turn1, 2 threads $turn2"
[ "$turn1" = "$turn2" ]

for key in case particles steps threads lattice_bits state_hash total_momentum_initial total_momentum_final \
           energy_initial energy_final wall_seconds particle_steps_per_second reversible exact max_lattice_diff; do
  echo "$out1" | json_field "$key" >/dev/null
done

# taylor_green through the command line: momentum as integers, start = end.
tg=$("$revsph" run "$cases/taylor_green.toml" --steps 200 --json --no-output 2>/dev/null)
[ "$(echo "$tg" | json_field total_momentum_initial)" = "$(echo "$tg" | json_field total_momentum_final)" ]

# The double reference does not come back, and says so with exit code 1.
set +e
"$revsph" roundtrip "$cases/dam_break_coarse.toml" --steps 300 --no-output --set lattice.width=double > double.txt 2>/dev/null
code=$?
set -e
grep -q "NOT exact" double.txt
rm -f double.txt
[ "$code" -eq 1 ]
echo "cli_roundtrip: all checks passed"
