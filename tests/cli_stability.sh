#!/usr/bin/env bash
# The energy blow-up check through the command line: a run past the
# stability edge stops with one line naming the cause, the step and the
# particle (exit 3, a JSON summary saying so, the last good state kept),
# where without the check the same run finishes silently with its energy
# multiplied.
. "$(dirname "$0")/cli_helpers.sh" "$@"

# perturbed_box at 32 x 32 (periodic gas, no walls), courant 0.6: 6 times the
# scene's dt and just past the 0.5 R/c estimate (0.5 is stable, measured).
box="$cases/perturbed_box.toml"
past_edge=(--threads 1 --until 1.0 --set particles.spacing=0.03125 --set time.courant=0.6 --set time.check_stability=false)

"$revsph" run "$box" "${past_edge[@]}" --set time.energy_tolerance=0 --json > silent.json 2> silent.err
code=$?
check "without the check: the run finishes (exit 0)" [ $code -eq 0 ]
grows=$(python3 -c "import json; d=json.loads(open('silent.json').read().strip().splitlines()[-1]); print(d['energy_final'] > 2 * d['energy_initial'])")
check "without the check: its energy more than doubled, silently" [ "$grows" = "True" ]

"$revsph" run "$box" "${past_edge[@]}" --json > stopped.json 2> stopped.err
code=$?
grep -v '^  run:' stopped.err
check "with the check: exit code 3" [ $code -eq 3 ]
check "with the check: one line with cause, step and particle" \
  grep -Eq "^revsph: run failed: energy blow-up: relative energy change [0-9.e+-]+ exceeds tolerance 0.01 at step [0-9]+, particle [0-9]+$" stopped.err
check "with the check: the JSON summary says failed" [ "$(field stopped.json failed)" = "True" ]
check "with the check: the JSON names the cause" grep -q '"failure_cause":"energy blow-up' stopped.json
check "with the check: found at a check step (every 10)" [ $(( $(field stopped.json failure_step) % 10 )) -eq 0 ]

# A run shorter than the check interval is checked at its end.
"$revsph" run "$box" --threads 1 --steps 5 --set particles.spacing=0.03125 --set time.courant=1.5 \
  --set time.check_stability=false > short.out 2> short.err
check "a 5-step run is checked at its end: exit 3" [ $? -eq 3 ]
check "a 5-step run is checked at its end: found at step 5" grep -q "energy blow-up: .* at step 5, particle" short.err

# With walls and output: the last good state is kept, exactly that of the
# last check within tolerance (here the start).
"$revsph" run "$cases/dam_break_coarse.toml" --threads 1 --steps 200 --out walls --set time.courant=0.8 \
  --set time.check_stability=false > walls.out 2> walls.err
code=$?
grep -v '^  run:' walls.err
check "dam_break_coarse at 0.8 R/c: exit 3" [ $code -eq 3 ]
check "dam_break_coarse at 0.8 R/c: stopped by the energy check" grep -q "run failed: energy blow-up" walls.err
failed_file=$(ls walls/*_failed.h5 2>/dev/null | head -1)
check "the _failed snapshot is readable" "$revsph" diff "$failed_file" "$failed_file"
check "the _failed snapshot is the start state, bit for bit" "$revsph" diff walls/dam_break_coarse_000000000.h5 "$failed_file"

# 5 times the scene's own dt (courant 0.1 -> 0.5) with yoshida4, whose edge
# is 0.4 R/c: refused before the start by the dt estimate, and with the
# estimate switched off stopped by the energy check once it blows up.
five=(--threads 1 --steps 300 --no-output --set time.integrator=yoshida4 --set time.courant=0.5)
"$revsph" run "$cases/dam_break_coarse.toml" "${five[@]}" > five_refused.out 2> five_refused.err
check "5x dt, yoshida4: refused before the start (exit 2)" [ $? -eq 2 ]
check "5x dt, yoshida4: the refusal names the limit" grep -q "0.4 R / c for yoshida4" five_refused.err
"$revsph" run "$cases/dam_break_coarse.toml" "${five[@]}" --set time.check_stability=false > five.out 2> five.err
code=$?
grep -v '^  run:' five.err
check "5x dt, yoshida4, estimate off: exit 3" [ $code -eq 3 ]
check "5x dt, yoshida4, estimate off: stopped with the energy blow-up line" grep -q "run failed: energy blow-up: relative energy change" five.err

# A stable run at the scene's dt does not trip it.
"$revsph" run "$cases/dam_break_coarse.toml" --threads 1 --steps 300 --no-output --json > stable.json 2>/dev/null
check "stable run: exit 0" [ $? -eq 0 ]
check "stable run: not failed" [ "$(field stable.json failed)" = "False" ]

echo "cli_stability: $failures failures"
[ "$failures" -eq 0 ]
