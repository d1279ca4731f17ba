#!/usr/bin/env bash
# Output, restarts and interruptions through the command line:
#  - N + M steps straight equals N steps, restart, M steps (hash and diff);
#  - a roundtrip from the last snapshot recovers the first snapshot;
#  - SIGINT finishes the step, writes a checkpoint, prints the resume
#    command; resuming gives the uninterrupted result;
#  - SIGKILL during writes never leaves a damaged file under a final name;
#  - a truncated restart file is refused (exit 2, one line, nothing written);
#  - writing snapshots costs a piece of memory, not a copy of the state.
. "$(dirname "$0")/cli_helpers.sh" "$@"
scene="$cases/dam_break_coarse.toml"

# Restart equivalence.
"$revsph" run "$scene" --steps 500 --out straight --json > straight.json 2>/dev/null
"$revsph" run "$scene" --steps 200 --out part --json > part.json 2>/dev/null
"$revsph" run --restart "$(field part.json last_snapshot)" --steps 300 --out resumed --json > resumed.json 2>/dev/null
check "restart: same state_hash as uninterrupted" [ "$(field straight.json state_hash)" = "$(field resumed.json state_hash)" ]
"$revsph" diff "$(field straight.json last_snapshot)" "$(field resumed.json last_snapshot)" > diff.txt
check "restart: revsph diff reports identical" [ $? -eq 0 ]
check "restart: resumed run reached step 500" [ "$(field resumed.json steps_done)" = "500" ]
ls straight/*.xmf > /dev/null 2>&1
check "series: XDMF file written" [ $? -eq 0 ]
check "picture: PNG written" test -s "$(field straight.json picture)"

# Roundtrip from the last snapshot recovers the first.
"$revsph" roundtrip --restart "$(field straight.json last_snapshot)" --steps 500 --out back --json > back.json 2>/dev/null
check "roundtrip --restart: exact" [ $? -eq 0 ]
"$revsph" diff straight/dam_break_coarse_000000000.h5 "$(field back.json turn_snapshot)" > /dev/null
check "roundtrip --restart: the turn equals the forward run's first snapshot" [ $? -eq 0 ]
"$revsph" diff straight/dam_break_coarse_000000000.h5 "$(field straight.json last_snapshot)" > /dev/null
check "diff: different states exit 1" [ $? -eq 1 ]

# The state hash covers the scene: equal positions and momenta under another
# scene differ (and diff says in what); an output setting is not part of it.
"$revsph" run "$scene" --steps 1 --out plain --json > plain.json 2>/dev/null
"$revsph" run "$scene" --steps 1 --out viscous0 --set sph.viscosity=0.0 --json > viscous0.json 2>/dev/null
"$revsph" run "$scene" --steps 1 --out every7 --set output.every_steps=7 --json > every7.json 2>/dev/null
check "state hash: equal phase space under another scene value" [ "$(field plain.json phase_space_hash)" = "$(field viscous0.json phase_space_hash)" ]
check "state hash: the scene value moves the state hash" [ "$(field plain.json state_hash)" != "$(field viscous0.json state_hash)" ]
"$revsph" diff "$(field plain.json last_snapshot)" "$(field viscous0.json last_snapshot)" > scene_diff.txt
check "diff: another scene, same phase space: exit 1, naming the scene" [ $? -eq 1 ] && grep -q "but not: scene" scene_diff.txt
check "state hash: an output setting is not part of it" [ "$(field plain.json state_hash)" = "$(field every7.json state_hash)" ]
"$revsph" diff "$(field plain.json last_snapshot)" "$(field every7.json last_snapshot)" > /dev/null
check "diff: another output setting: identical" [ $? -eq 0 ]
rm -rf plain viscous0 every7 plain.json viscous0.json every7.json scene_diff.txt

# SIGINT, checkpoint, resume.
"$revsph" run "$scene" --steps 2500 --out whole --json --set output.every_steps=500 > whole.json 2>/dev/null
"$revsph" run "$scene" --steps 2500 --out cut --set output.every_steps=500 > cut.out 2> cut.err &
pid=$!
# Interrupted a fifth of the way in, once the snapshot of step 500 is there
# (the whole run takes about 1.5 s on 2 cores).
for _ in $(seq 1200); do
  [ -f cut/dam_break_coarse_000000500.h5 ] && break
  sleep 0.05
done
kill -INT $pid
wait $pid
code=$?
check "SIGINT: exit code 130" [ $code -eq 130 ]
resume=$(sed -n 's/.*resume with: revsph //p' cut.err)
check "SIGINT: resume command printed" [ -n "$resume" ]
# shellcheck disable=SC2086
"$revsph" $resume --json > cut_resumed.json 2>/dev/null
check "SIGINT: resumed run matches the uninterrupted one" [ "$(field cut_resumed.json state_hash)" = "$(field whole.json state_hash)" ]

# SIGKILL while writing a snapshot every step.
"$revsph" run "$scene" --steps 100000 --out killed --set output.every_steps=1 > /dev/null 2>&1 &
pid=$!
sleep 2
kill -KILL $pid
wait $pid 2>/dev/null
good=0
bad=0
for file in killed/*.h5; do
  if "$revsph" diff "$file" "$file" > /dev/null 2>&1; then good=$((good + 1)); else bad=$((bad + 1)); echo "damaged: $file"; fi
done
echo "SIGKILL: $good readable snapshots, $bad damaged, $(ls killed | grep -c '\.tmp\.') temporary files left"
check "SIGKILL: every snapshot under a final name is readable and verified" [ $bad -eq 0 ] && [ $good -gt 0 ]
python3 -c "import csv; rows=list(csv.reader(open('killed/dam_break_coarse_timeseries.csv'))) if __import__('os').path.exists('killed/dam_break_coarse_timeseries.csv') else [['step']]; assert rows[0][0]=='step'"
check "SIGKILL: time series intact (or not yet written)" [ $? -eq 0 ]

# A failing run stops with the cause, the step and the particle, and keeps
# the last good state.
"$revsph" run "$scene" --steps 200 --out unstable --set time.courant=0.8 --set time.check_stability=false > unstable.out 2> unstable.err
code=$?
cat unstable.err
check "failure: exit code 3" [ $code -eq 3 ]
check "failure: one line with cause, step and particle" grep -Eq "run failed: .* at step [0-9]+, particle [0-9]+; last good state in unstable/.*_failed.h5" unstable.err
failed_file=$(ls unstable/*_failed.h5 2>/dev/null | head -1)
check "failure: the last good state is a readable snapshot" "$revsph" diff "$failed_file" "$failed_file"
"$revsph" run "$scene" --steps 200 --out unstable2 --set time.courant=0.8 > /dev/null 2> refused.err
code=$?
check "instability: dt above the estimate is refused (exit 2)" [ $code -eq 2 ]
grep -q "above the stability estimate" refused.err
check "instability: the message names the estimate" [ $? -eq 0 ]

# Truncated restart file: exit 2, one line, nothing written.
cp "$(field straight.json last_snapshot)" whole_copy.h5
head -c 5000 whole_copy.h5 > truncated.h5
touch trunc.out trunc.err
before=$(find . -type f ! -name 'trunc.*' -exec md5sum {} + | sort | md5sum)
"$revsph" run --restart truncated.h5 --steps 10 > trunc.out 2> trunc.err
code=$?
after=$(find . -type f ! -name 'trunc.*' -exec md5sum {} + | sort | md5sum)
check "truncated restart: exit 2" [ $code -eq 2 ]
check "truncated restart: one line naming the file" [ "$(wc -l < trunc.err)" -eq 1 ] && grep -q "truncated.h5" trunc.err
check "truncated restart: nothing written" [ "$before" = "$after" ]
cat trunc.err

# Writing snapshots holds one piece of rows beside the state, not a copy of
# it (a whole record of a 2D int64 state is about 140 bytes a particle, twice
# the state's own): 262 144 particles, three snapshots and the picture drawn
# from the last one. A writer that exported whole records would peak at
# about 3.5 times the run without output.
box=("$cases/perturbed_box.toml" --set particles.spacing=0.001953125 --steps 2 --threads 2)
"$revsph" run "${box[@]}" --no-output --json > quiet.json 2> /dev/null
"$revsph" run "${box[@]}" --set output.enabled=true --out box --json > written.json 2> /dev/null
check "memory: 3 snapshots and the picture of 262 144 particles peak below 1.6 times the run without output" \
  python3 -c "import sys; sys.exit(0 if $(field written.json peak_rss_bytes) < 1.6 * $(field quiet.json peak_rss_bytes) else 1)"
check "memory: the run wrote its snapshots and picture" test -s "$(field written.json picture)"
echo "peak memory: $(field quiet.json peak_rss_bytes) bytes without output, $(field written.json peak_rss_bytes) with"

echo "cli_output: $failures failures"
[ "$failures" -eq 0 ]
