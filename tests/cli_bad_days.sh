#!/usr/bin/env bash
# What a user meets on a bad day: scenes too big for the machine, names that
# would leave the output folder, long scene files, restarts into a used
# folder, double_double snapshots, numbers out of range on the command line,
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

echo "cli_bad_days: $failures failures"
[ "$failures" -eq 0 ]
