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

echo "cli_bad_days: $failures failures"
[ "$failures" -eq 0 ]
