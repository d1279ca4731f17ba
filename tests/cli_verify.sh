#!/usr/bin/env bash
# revsph verify: every canonical run gives its golden bits (exit 0, one
# line per case, a summary); control: a case whose scene is changed by one
# value fails, by name, with exit 1.
. "$(dirname "$0")/cli_helpers.sh" "$@"

"$revsph" verify --cases "$cases" --threads 2 --json > verify.txt
code=$?
cat verify.txt | grep -v "^pass"
check "verify: exit 0" [ $code -eq 0 ]
check "verify: every case passes" [ "$(field verify.txt all_pass)" = "True" ]
check "verify: one line per case" [ "$(grep -c '^pass ' verify.txt)" = "$(field verify.txt cases)" ]
check "verify: at least 20 cases" [ "$(field verify.txt cases)" -ge 20 ]

# Control: the same cases with acoustic_box's velocity amplitude changed by 1%.
cp -r "$cases" altered
sed -i 's/^amplitude = 0.1 /amplitude = 0.101 /' altered/acoustic_box.toml
grep -q "^amplitude = 0.101 " altered/acoustic_box.toml
check "control: the altered scene was written" [ $? -eq 0 ]
"$revsph" verify --cases altered > altered.txt
code=$?
check "control: an altered case fails the verify (exit 1)" [ $code -eq 1 ]
check "control: the failing case is named" grep -q "^FAIL acoustic_box .*state hash differ" altered.txt
check "control: the others still pass" [ "$(grep -c '^FAIL' altered.txt)" = "1" ]

"$revsph" verify --cases "$work/nowhere" > /dev/null 2> missing.err
check "verify --cases of a missing folder: exit 2, one line" [ $? -eq 2 ] && [ "$(wc -l < missing.err)" = "1" ]
echo "cli_verify: $failures failures"
[ "$failures" -eq 0 ]
