#!/usr/bin/env bash
# tests/bench/test_bench_output.sh BENCH-INTERP BENCH-SIM BENCH-HUMANOID DATA [BENCH-MUJOCO]: the benchmark programs run on a tiny
# workload and print only well-formed `name: value unit` lines; every spread has its four lines
# with min <= median <= max and the repetition count asked for; a bad option is refused with
# status 2 and a message naming it. Checks the output's form, never a timing.
set -euo pipefail
interp=$1 sim=$2 humanoid=$3 data=$4 mujoco=${5:-}
fail() { echo "FAIL: $*" >&2; exit 1; }

# check NAME REPS: checks the output in $out of program NAME run with REPS repetitions.
check() {
  local name=$1 reps=$2
  [ -s "$out" ] || fail "$name printed nothing"
  awk -v name="$name" -v reps="$reps" '
    !/^[a-z][a-z0-9_]*: [^ ]+ [^ ]+$/ { printf "FAIL: %s: not a `name: value unit` line: %s\n", name, $0; bad = 1; next }
    {
      key = substr($1, 1, length($1) - 1)
      if (match(key, /_(median|min|max|reps)$/)) {
        base = substr(key, 1, RSTART - 1); part = substr(key, RSTART + 1)
        if ($2 !~ /^-?[0-9]+(\.[0-9]+)?$/) { printf "FAIL: %s: %s is not a number\n", name, $0; bad = 1 }
        v[base, part] = $2 + 0; n[base]++
      }
    }
    END {
      for (b in n) {
        if (n[b] != 4) { printf "FAIL: %s: %s has %d of its 4 spread lines\n", name, b, n[b]; bad = 1; continue }
        if (!(v[b, "min"] <= v[b, "median"] && v[b, "median"] <= v[b, "max"])) {
          printf "FAIL: %s: %s: min %g, median %g, max %g out of order\n", name, b, v[b, "min"], v[b, "median"], v[b, "max"]; bad = 1 }
        if (v[b, "reps"] != reps && b !~ /^calibration/) {
          printf "FAIL: %s: %s has %d repetitions, not %d\n", name, b, v[b, "reps"], reps; bad = 1 }
        spreads++
      }
      if (spreads < 5) { printf "FAIL: %s: only %d spreads\n", name, spreads; bad = 1 }
      exit bad
    }' "$out" || fail "$name output is malformed (above)"
}

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$dir/out

"$interp" --nodes 20 --genomes 12 --steps 5 --reps 3 --pop 10 >"$out" || fail "bench-interp exited with $?"
check bench-interp 3
grep -q '^checksum_20: .* agree$' "$out" || fail "bench-interp: compiled and reference checksums disagree"
grep -q '^breed_children: 10 children$' "$out" || fail "bench-interp: breed_children is not the --pop asked"

"$sim" --nodes 10 --controllers 2 --steps 20 --reps 2 --calibration 1 >"$out" 2>"$dir/err" || fail "bench-sim exited with $?: $(cat "$dir/err")"
check bench-sim 2
grep -q '^outside_worldstep_share_10_median: ' "$out" || fail "bench-sim: no outside_worldstep_share"
grep -q '^passes_with_other_records_10: 0 passes$' "$out" || fail "bench-sim: records differ between passes"
grep -q '^calibration_efficiency_2threads_after_median: ' "$out" || fail "bench-sim: no calibration after the run"

"$sim" --counts --nodes 10 --controllers 2 --steps 20 >"$out" || fail "bench-sim --counts exited with $?"
grep -q '^steps_simulated_10: [0-9]* steps$' "$out" || fail "bench-sim --counts: no steps_simulated line"

set +e
"$sim" --steps -3 >"$out" 2>"$dir/err"; status=$?
set -e
[ "$status" -eq 2 ] || fail "bench-sim --steps -3 exited with $status, not 2"
grep -q -- "--steps expects an integer" "$dir/err" || fail "bench-sim --steps -3: the message does not name the option: $(cat "$dir/err")"
[ ! -s "$out" ] || fail "bench-sim --steps -3 printed figures before refusing"
set +e
"$sim" --creature "$dir/missing.bvh" >"$out" 2>"$dir/err"; status=$?
set -e
[ "$status" -eq 2 ] || fail "bench-sim --creature MISSING exited with $status, not 2"
grep -q "missing.bvh" "$dir/err" || fail "bench-sim --creature MISSING: the message does not name the file: $(cat "$dir/err")"
# bench-humanoid on the hand-made toe rig: every line, the solver options' and the pushes'
# included, is a `name: value unit` line.
"$humanoid" "$data/toe-rig.bvh" "$data/toe-rig.limits" --steps 5 --rounds 1 --quick 40:1.3:1e-5:1 --quick step \
    --push-fractions 0.2,0.33 >"$out" 2>"$dir/err" || fail "bench-humanoid exited with $?: $(cat "$dir/err")"
awk '!/^[a-z][a-z0-9_]*: -?[0-9][^ ]* [^ ]+$/ { printf "FAIL: bench-humanoid: not a `name: value unit` line: %s\n", $0; bad = 1 }
     END { if (NR < 20) { printf "FAIL: bench-humanoid printed only %d lines\n", NR; bad = 1 }; exit bad }' "$out" ||
  fail "bench-humanoid output is malformed (above)"
grep -q '^push_force_quick40_w1p3_cfm1em05_nf1_0p33: [0-9]* N$' "$out" || fail "bench-humanoid: no push_force line for 0.33"
set +e
"$humanoid" --nonsense >"$out" 2>"$dir/err"; status=$?
set -e
[ "$status" -eq 2 ] || fail "bench-humanoid --nonsense exited with $status, not 2"
grep -q -- "--nonsense" "$dir/err" || fail "bench-humanoid --nonsense: the message does not name it: $(cat "$dir/err")"
# bench-mujoco (built where libmujoco-dev is installed): the same form, and the repeat flags.
if [ -n "$mujoco" ]; then
  "$mujoco" "$data/toe-rig.bvh" "$data/toe-rig.limits" --steps 5 --rounds 2 >"$out" 2>"$dir/err" ||
    fail "bench-mujoco exited with $?: $(cat "$dir/err")"
  awk '!/^[a-z][a-z0-9_]*: -?[0-9][^ ]* [^ ]+$/ { printf "FAIL: bench-mujoco: not a `name: value unit` line: %s\n", $0; bad = 1 }
       END { if (NR < 30) { printf "FAIL: bench-mujoco printed only %d lines\n", NR; bad = 1 }; exit bad }' "$out" ||
    fail "bench-mujoco output is malformed (above)"
  for v in euler euler_damping implicit; do
    grep -q "^mujoco_repeat_identical_$v: 1 flag$" "$out" || fail "bench-mujoco: $v did not repeat bit for bit"
  done
  set +e
  "$mujoco" --kv 0 >"$out" 2>"$dir/err"; status=$?
  set -e
  [ "$status" -eq 2 ] || fail "bench-mujoco --kv 0 exited with $status, not 2"
  grep -q -- "--kv" "$dir/err" || fail "bench-mujoco --kv 0: the message does not name it: $(cat "$dir/err")"
fi
echo "bench output well-formed"
