#!/usr/bin/env bash
# What a user meets on a bad day: scenes too big for the machine, names that
# would leave the output folder, long scene files, restarts into a used
# folder, double_double snapshots, numbers out of range on the command line,
# a run's length given twice or past 10^15 steps,
# smuggled keys, a folder given as the scene. Every refusal is one line on
# stderr with exit code 2 and leaves no file behind.
. "$(dirname "$0")/cli_helpers.sh" "$@"
scene="$cases/dam_break_coarse.toml"

# refused NAME PATTERN ARGS...: exit 2, one stderr line matching PATTERN, no
# file written in the working folder (inputs prepared before are kept).
refused() {
  local name=$1 pattern=$2
  shift 2
  local before after
  before=$(ls -A | sort)
  "$revsph" "$@" > refused.out 2> refused.err
  local code=$?
  after=$(ls -A | grep -v -e '^refused\.out$' -e '^refused\.err$' | sort)
  before=$(echo "$before" | grep -v -e '^refused\.out$' -e '^refused\.err$')
  if [ "$code" -ne 2 ] || [ "$(wc -l < refused.err)" -ne 1 ] || ! grep -Eq -e "$pattern" refused.err || [ "$before" != "$after" ]; then
    echo "FAIL $name: exit $code, $(wc -l < refused.err) stderr lines, files before/after differ: $([ "$before" != "$after" ] && echo yes || echo no)"
    cat refused.err
    failures=$((failures + 1))
  else
    echo "ok   $name: $(cat refused.err)"
  fi
}

# ---- Scenes too big: refused from the estimate, before any allocation ----
# (the address-space limit keeps a regression from eating the machine).
timed_refusal() { # timed_refusal NAME PATTERN ARGS...: refused, in under 1 s and 100 MB
  local name=$1 pattern=$2
  shift 2
  ( ulimit -v 8000000; /usr/bin/time -f '%e %M' -o time.txt "$revsph" "$@" > /dev/null 2> big.err; echo $? > big.code )
  read -r seconds kilobytes < <(tail -1 time.txt)
  echo "$name: $(cat big.err), exit $(cat big.code), $seconds s, $kilobytes kB"
  check "$name: exit 2" [ "$(cat big.code)" -eq 2 ]
  check "$name: one line naming the count, the bytes and what is available" \
    grep -Eq "the scene needs [0-9.e+]+ particles \([0-9.e+]+ fluid \+ [0-9.e+]+ wall\) and about [0-9.]+ [kMGTPE]?B of memory; [0-9.]+ [kMGTPE]?B available \((MemAvailable|RLIMIT_AS)\)" big.err
  check "$name: one line" [ "$(wc -l < big.err)" -eq 1 ]
  check "$name: under 1 s" python3 -c "import sys; sys.exit(0 if $seconds < 1.0 else 1)"
  check "$name: under 100 MB resident" [ "$kilobytes" -lt 100000 ]
  rm -f time.txt big.err big.code
}
timed_refusal huge_spacing_run 'particles' run "$cases/dam_break.toml" --set particles.spacing=0.000003 --out big
timed_refusal huge_spacing_info 'particles' info "$cases/dam_break.toml" --set particles.spacing=0.000003
sed 's/^size = \[4.0, 3.0\].*/size = [1e12, 3.0]/' "$scene" > wide.toml
timed_refusal huge_domain wide info wide.toml
check "huge scene: no output folder made" [ ! -e big ]
# Within the particle limit but beyond an address-space limit.
( ulimit -v 1000000; "$revsph" info "$cases/dam_break.toml" --set particles.spacing=0.0005 > /dev/null 2> limit.err; echo $? > limit.code )
cat limit.err
check "address-space limit: exit 2" [ "$(cat limit.code)" -eq 2 ]
check "address-space limit: named" grep -q "available (RLIMIT_AS)" limit.err
# Without any limit the figure is MemAvailable's.
"$revsph" info wide.toml > /dev/null 2> free.err
check "no limit: MemAvailable named" grep -q "available (MemAvailable)" free.err
rm -f limit.err limit.code free.err wide.toml
# An allocation that fails anyway ends in one line and exit 3, not an abort.
"$revsph" run "$cases/dam_break.toml" --set particles.spacing=0.0025 --set output.picture=kind --steps 0 --out alloc > /dev/null 2>&1
big_snapshot=$(ls alloc/*_000000000.h5 | head -1)
( ulimit -v 60000; "$revsph" diff "$big_snapshot" "$big_snapshot" > /dev/null 2> alloc.err; echo $? > alloc.code )
cat alloc.err
check "allocation failure: exit 3" [ "$(cat alloc.code)" -eq 3 ]
check "allocation failure: one line" [ "$(wc -l < alloc.err)" -eq 1 ] && grep -q "out of memory" alloc.err
rm -rf alloc alloc.err alloc.code

# ---- scene.name names the output files: a plain stem only ----
mkdir names
cd names
refused name_absolute 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name="/tmp/revsph_escape"'
refused name_parent 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name="../../escape"'
refused name_empty 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name=""'
refused name_hidden 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name=".hidden"'
refused name_newline 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name="a\nb"'
refused name_nul 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set 'scene.name="a\u0000b"'
refused name_long 'scene.name: must be a plain file-name stem' run "$scene" --steps 1 --set "scene.name=$(printf 'n%.0s' $(seq 101))"
sed 's|^name = .*|name = "../escape"|' "$scene" > escape.toml
refused name_in_file 'escape.toml:[0-9]+: scene.name: must be a plain file-name stem' run escape.toml --steps 1 --out inside
cd ..
check "names: nothing written beside the output folder" [ ! -e escape ] && [ ! -e /tmp/revsph_escape_000000000.h5 ]
"$revsph" run "$scene" --steps 2 --out plain --set scene.name=run-1.a_b > /dev/null 2>&1
check "names: a plain stem with '.', '-' and '_' is accepted" [ -s plain/run-1.a_b_000000002.h5 ]
rm -rf names plain

# ---- command-line numbers: one line, exit 2, a sensible range ----
refused steps_negative '--steps: expected a step count from 0 to 1000000000000000' run "$scene" --steps -5
refused steps_word "--steps: expected a step count from 0 to 1000000000000000 \(got 'abc'\)" run "$scene" --steps abc
refused steps_huge '--steps: expected a step count from 0 to 1000000000000000' run "$scene" --steps 1e20
refused steps_roundtrip '--steps: expected a step count' roundtrip "$scene" --steps 1.5
refused until_nan '--until: expected a finite time in seconds' run "$scene" --until nan
refused until_inf '--until: expected a finite time in seconds' run "$scene" --until inf
refused until_negative '--until: expected a finite time in seconds' run "$scene" --until -1
refused out_empty '--out: must not be empty' run "$scene" --steps 1 --out ""
refused threads_huge '--threads: expected a thread count from 1 to 1024' run "$scene" --steps 1 --threads 2147483647
refused threads_zero '--threads: expected a thread count from 1 to 1024' run "$scene" --steps 1 --threads 0
( ulimit -v 4000000; "$revsph" run "$scene" --steps 1 --no-output --threads 1000 > /dev/null 2> threads.err; echo $? > threads.code )
cat threads.err
check "threads beyond an address-space limit: exit 2" [ "$(cat threads.code)" -eq 2 ]
check "threads beyond an address-space limit: one line naming --threads" [ "$(wc -l < threads.err)" -eq 1 ] && grep -q "^revsph: error: --threads 1000: " threads.err
rm -f threads.err threads.code
# Controls: the largest values in range are taken.
"$revsph" run "$scene" --steps 3 --threads 2 --no-output --json > in_range.json 2>/dev/null
check "numbers: in-range values run" [ "$(field in_range.json steps_done)" = "3" ]
rm -f in_range.json

# ---- every key is checked, wherever it comes from ----
refused set_newline_key '^revsph: error: --set time.steps=5\\nfoo=1: time.steps: a --set value must be one line' info "$scene" --set "$(printf 'time.steps=5\nfoo=1')"
refused set_unknown_section_named '^revsph: error: --set a.b=1: a: unknown section' info "$scene" --set a.b=1
refused set_deep_path '^revsph: error: --set a.b.c=1: a.b.c: expected section.key=value' info "$scene" --set a.b.c=1
refused set_bare_word_named "^revsph: error: --set kernel.type=foo: kernel.type: unknown kernel 'foo'" info "$scene" --set kernel.type=foo
refused set_unknown_key '^revsph: error: --set material.soundspeed=3: material.soundspeed: unknown key' info "$scene" --set material.soundspeed=3

# ---- what is wrong with the CASE file itself ----
mkdir folder.toml
refused case_folder 'folder.toml: is a folder, not a scene file' info folder.toml
: > empty.toml
refused case_empty 'empty.toml: the scene is empty' run empty.toml --steps 1
printf '# only a comment\n\n' > comment.toml
refused case_comment_only 'comment.toml: the scene is empty' info comment.toml
rmdir folder.toml
rm -f empty.toml comment.toml

# ---- time.until: the run's length in s; a restart without --steps ends there too ----
"$revsph" run "$scene" --set time.until=0.05 --set output.every_steps=20 --out timed --json > timed.json 2> /dev/null
check "time.until: the run ends at the first step at or past it" \
  python3 -c "import sys; t, dt = $(field timed.json time), $(field timed.json dt); sys.exit(0 if t >= 0.05 - 1e-12 and t - dt < 0.05 else 1)"
middle=$(ls timed/dam_break_coarse_0000000[1-9]*.h5 | head -1)
"$revsph" run --restart "$middle" --no-output --json > timed_rest.json 2> /dev/null
check "time.until: a restart without --steps ends at the scene's time, on the run's bits" \
  [ "$(field timed_rest.json state_hash)" = "$(field timed.json state_hash)" ]
"$revsph" run "$scene" --steps "$(field timed.json steps_done)" --no-output --json > counted.json 2> /dev/null
check "time.until: the same bits as the step count it stands for" [ "$(field counted.json state_hash)" = "$(field timed.json state_hash)" ]
"$revsph" run "$scene" --steps "$(( $(field timed.json steps_done) - 1 ))" --no-output --json > short.json 2> /dev/null
check "control: one step fewer ends on other bits" [ "$(field short.json state_hash)" != "$(field timed.json state_hash)" ]
printf '[scene]\nbase = "%s"\n[time]\nsteps = 5\nuntil = 1.0\n' "$scene" > twice.toml
refused until_twice "twice.toml:5: time.until: the run's length is given twice" info twice.toml
refused until_too_many_steps 'time.until = .* s needs more than 10\^15 steps' info "$scene" --set time.until=1e15 --set time.dt=1e-6 \
  --set time.check_stability=false
rm -rf timed twice.toml

# ---- a run and three restarts into one folder: one time series, one chain ----
# A different run's snapshots (another spacing) are in the folder first.
"$revsph" run "$scene" --steps 50 --out chain --set particles.spacing=0.05 --set output.every_steps=5 > /dev/null 2>&1
"$revsph" run "$scene" --steps 100 --out chain --set output.every_steps=10 --json > leg0.json 2>/dev/null
for leg in 1 2 3; do
  "$revsph" run --restart "$(field leg$((leg - 1)).json last_snapshot)" --steps 100 --json > leg$leg.json 2>/dev/null
done
"$revsph" run "$scene" --steps 400 --out straight --set output.every_steps=10 --json > straight.json 2>/dev/null
check "chain: the last leg ends where the straight run does" [ "$(field leg3.json state_hash)" = "$(field straight.json state_hash)" ]
python3 - chain/dam_break_coarse_timeseries.csv straight/dam_break_coarse_timeseries.csv > chain_csv.txt <<'PY'
import csv, sys
chain = list(csv.reader(open(sys.argv[1])))
straight = list(csv.reader(open(sys.argv[2])))
steps = [int(r[0]) for r in chain[1:]]
print("rows", len(steps), "first", steps[0], "last", steps[-1])
assert chain[0] == straight[0], "header"
assert steps == list(range(401)), "every step 0..400 once, in order"
by_step = {int(r[0]): r for r in chain[1:]}
shared = [r for r in straight[1:] if int(r[0]) in by_step]
assert len(shared) > 100
# Steps, times, directions and momenta are exact; energies are float sums
# in the engine's slot order, which a restart changes: equal to 1e-12.
for r in shared:
    c = by_step[int(r[0])]
    assert c[:3] == r[:3] and c[9:12] == r[9:12], (c, r)
    assert all(abs(float(x) - float(y)) <= 1e-12 * max(1.0, abs(float(y))) for x, y in zip(c[3:9], r[3:9])), (c, r)
print("ok")
PY
code=$?
cat chain_csv.txt
check "chain: one time series with every step's row, equal to the straight run's" [ $code -eq 0 ]
python3 - chain/dam_break_coarse.xmf > chain_xmf.txt <<'PY'
import re, sys
text = open(sys.argv[1]).read()
steps = [int(s) for s in re.findall(r'Grid Name="step (\d+)"', text)]
files = sorted(set(re.findall(r'>(dam_break_coarse_\d+\.h5):/fields/x<', text)))
print("steps", steps)
assert steps == list(range(0, 401, 10)), "exactly the chain's snapshots"
assert files == ["dam_break_coarse_%09d.h5" % s for s in range(0, 401, 10)]
print("ok")
PY
code=$?
cat chain_xmf.txt
check "chain: the XDMF series is exactly the chain (no stale snapshot of the other run)" [ $code -eq 0 ]
check "chain: the other run's snapshots are still on disk (not listed, not removed)" [ -s chain/dam_break_coarse_000000005.h5 ]
rm -rf chain straight leg*.json straight.json chain_csv.txt chain_xmf.txt

# ---- a scene file over 64 KiB is snapshotted, and restarts from its own text ----
cp "$scene" long.toml
for i in $(seq 1000); do echo "# a long comment line, number $i, to take the scene file past 64 KiB of text ......" >> long.toml; done
check "long scene: the file is over 64 KiB" [ "$(stat -c %s long.toml)" -gt 65536 ]
"$revsph" run long.toml --steps 20 --out long --json > long.json 2> long.err
check "long scene: run succeeds" [ $? -eq 0 ]
"$revsph" run --restart "$(field long.json last_snapshot)" --steps 10 --out long_more --json > long_more.json 2>/dev/null
check "long scene: restart from its snapshot succeeds" [ $? -eq 0 ]
"$revsph" run "$scene" --steps 30 --no-output --json > long_straight.json 2>/dev/null
check "long scene: the restart continues the same run" [ "$(field long_more.json state_hash)" = "$(field long_straight.json state_hash)" ]
head -c 17000000 /dev/zero | tr '\0' '#' > huge_comment.toml
refused scene_over_cap 'huge_comment.toml: the scene holds 17000000 bytes; at most 16777216' info huge_comment.toml
rm -rf long long_more long.toml long*.json long.err huge_comment.toml

# ---- double_double: snapshots read back by diff, refused as a restart ----
"$revsph" run "$scene" --steps 10 --out dd --set lattice.width=double_double --json > dd.json 2>/dev/null
dd_last=$(field dd.json last_snapshot)
"$revsph" diff "$dd_last" "$dd_last" > dd_diff.txt 2> dd_diff.err
check "double_double: diff of a snapshot with itself: identical, exit 0" [ $? -eq 0 ] && grep -q "^identical: " dd_diff.txt
"$revsph" diff dd/dam_break_coarse_000000000.h5 "$dd_last" > dd_diff2.txt 2>&1
check "double_double: diff of two states: exit 1, a non-zero difference with every digit" [ $? -eq 1 ] && grep -Eq "largest difference [0-9]\.[0-9]{10,}e-[0-9]+ m|largest difference 0\.[0-9]{6,}[1-9][0-9]* m" dd_diff2.txt
cat dd_diff2.txt
refused dd_restart 'a double_double snapshot keeps each value rounded to double, so a restart could not continue the run exactly' run --restart "$dd_last" --steps 5 --out dd_more
rm -rf dd dd.json dd_diff*.txt dd_diff.err

# A double_double roundtrip's difference is printed with every digit (never "0 m").
"$revsph" roundtrip "$scene" --steps 300 --no-output --set lattice.width=double_double > dd_roundtrip.txt 2>/dev/null
grep "NOT exact" dd_roundtrip.txt
check "double_double roundtrip: the difference with 17 digits, or said to be in momentum only" \
  grep -Eq "^NOT exact: [0-9]+ particles differ, (largest difference [1-9]\.[0-9]{12,}e-[0-9]+ m in position|in momentum only)" dd_roundtrip.txt
rm -f dd_roundtrip.txt

# ---- lattice.width = "double" says it is not bit-for-bit ----
"$revsph" info "$scene" --set lattice.width=double > double_info.txt
check "double: info says it is neither thread-independent nor restart-exact" grep -q "^bit-for-bit: no: .*depend on the thread count and restarts and roundtrips are not exact" double_info.txt
"$revsph" info "$scene" > lattice_info.txt
check "double: control, the integer lattice makes no such statement" [ "$(grep -c '^bit-for-bit: no' lattice_info.txt)" -eq 0 ]
rm -f double_info.txt lattice_info.txt

# ---- a roundtrip stopped by SIGTERM says it cannot be resumed ----
"$revsph" roundtrip "$scene" --steps 200000 --out stopped > stopped.out 2> stopped.err &
pid=$!
sleep 2
kill -TERM $pid
wait $pid
code=$?
cat stopped.err | grep -v "^\s*$" | tail -2
check "roundtrip SIGTERM: exit 143" [ $code -eq 143 ]
check "roundtrip SIGTERM: no resume command with --steps 0" [ "$(grep -c -- '--steps 0' stopped.err)" -eq 0 ]
check "roundtrip SIGTERM: says it cannot be resumed and why" grep -q "a roundtrip cannot be resumed (it compares the end with its start state" stopped.err
check "roundtrip SIGTERM: the checkpoint is written and readable" "$revsph" diff "$(ls stopped/*_checkpoint.h5)" "$(ls stopped/*_checkpoint.h5)"
rm -rf stopped stopped.out stopped.err

echo "cli_bad_days: $failures failures"
[ "$failures" -eq 0 ]
