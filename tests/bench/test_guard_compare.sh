#!/usr/bin/env bash
# bench/guard-compare, the comparison bench/counts --guard ends with: within 10% passes, more
# fails naming the figure, a figure missing from the values fails, a bad baseline line fails.
set -uo pipefail
guard=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
printf '# a comment\nfoo_per_thing: 100 instructions\nbar_per_thing: 200.0 instructions\n' > "$dir/base"
printf 'foo_per_thing: 109.9 instructions\nbar_per_thing: 150 instructions\n' > "$dir/ok"
out=$(bash "$guard" "$dir/ok" "$dir/base" 2>&1) || fail "9.9% more failed: $out"
grep -q '^foo_per_thing_over_baseline: 1.0990 ratio$' <<<"$out" || fail "no ratio line: $out"
printf 'foo_per_thing: 110.5 instructions\nbar_per_thing: 200 instructions\n' > "$dir/grew"
out=$(bash "$guard" "$dir/grew" "$dir/base" 2>&1) && fail "10.5% more passed: $out"
grep -q 'foo_per_thing grew 10.5% over its baseline' <<<"$out" || fail "the message does not name the figure: $out"
printf 'foo_per_thing: 100 instructions\n' > "$dir/missing"
out=$(bash "$guard" "$dir/missing" "$dir/base" 2>&1) && fail "a missing figure passed: $out"
grep -q 'bar_per_thing is not among the values' <<<"$out" || fail "no word of the missing figure: $out"
printf 'foo_per_thing: abc instructions\n' > "$dir/badbase"
out=$(bash "$guard" "$dir/ok" "$dir/badbase" 2>&1) && fail "a bad baseline passed: $out"
grep -q 'badbase:1: expected' <<<"$out" || fail "the bad line is not named: $out"
out=$(bash "$guard" "$dir/ok" "$dir/base" 5 2>&1) && fail "9.9% more passed a 5% limit: $out"
echo "guard-compare: all checks passed"
