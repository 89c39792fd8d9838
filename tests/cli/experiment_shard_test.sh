#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# `evasion experiment ... --shard I/N` + `experiment merge`: three shards run as three
# concurrent processes, are merged, and must equal the unsharded run byte for byte (sims and
# upperbound: CSV and SVG; tsp: every column but the measured `seconds`). Bad merges (a
# missing shard, shards of two sweeps, a repeated shard) exit 2 with one stderr line.
# Usage: experiment_shard_test.sh PATH/TO/evasion
set -euo pipefail
cli="$1"
work="$(mktemp -d -t evasion-shard-test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() { echo "experiment_shard_test FAILED: $*" >&2; exit 1; }

# Runs `evasion experiment KIND ARGS` whole, and as 3 shard processes + merge; compares.
check() {
  local kind="$1"; shift
  "$cli" experiment "$kind" "$@" --out-dir "$work/$kind/whole" >/dev/null
  local pids=()
  for i in 0 1 2; do
    "$cli" experiment "$kind" "$@" --shard "$i/3" --out-dir "$work/$kind/parts" >/dev/null &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || fail "$kind shard process $p failed"; done
  # Any order of the files on the command line.
  "$cli" experiment merge --out-dir "$work/$kind/merged" \
    "$work/$kind/parts/$kind.shard-2-of-3.csv" "$work/$kind/parts/$kind.shard-0-of-3.csv" \
    "$work/$kind/parts/$kind.shard-1-of-3.csv" >/dev/null
  local n=0
  for f in "$work/$kind/whole"/*; do
    local name; name="$(basename "$f")"
    if [[ "$kind" == tsp ]]; then
      cmp <(cut -d, -f1-4,6- "$f") <(cut -d, -f1-4,6- "$work/$kind/merged/$name") ||
        fail "$kind: merged $name differs from the unsharded run (seconds column ignored)"
    else
      cmp "$f" "$work/$kind/merged/$name" || fail "$kind: merged $name differs from the unsharded run"
    fi
    n=$((n + 1))
  done
  [[ "$n" -ge 1 ]] || fail "$kind: the unsharded run wrote no file"
  echo "$kind: 3 shards merged == unsharded ($n files)"
}

check sims --trials 7 --n-max 12 --seed 5
check upperbound --trials 4 --n-min 10 --n-max 30 --n-step 10 --seed 5
check tsp --m 200 300 400 500 --seed 5

# Each trial in exactly one shard: the shard files hold 7 * 6 = 42 trial lines in all.
lines=$(cat "$work"/sims/parts/sims.shard-*.csv | grep -vc '^[#n]')
[[ "$lines" == 42 ]] || fail "sims shards hold $lines trial lines, want 42"

# Bad merges: exit 2, one line on stderr naming the problem.
expect_bad() {
  local want="$1"; shift
  local err rc=0
  err="$("$cli" "$@" 2>&1 >/dev/null)" || rc=$?
  [[ "$rc" == 2 ]] || fail "'$*' exited $rc, want 2 ($err)"
  [[ "$(wc -l <<<"$err")" == 1 && "$err" == *"$want"* ]] ||
    fail "'$*' printed '$err', want one line with '$want'"
}
p="$work/sims/parts"
expect_bad "shard 1 of 3 is missing" experiment merge --out-dir "$work/x" \
  "$p/sims.shard-0-of-3.csv" "$p/sims.shard-2-of-3.csv"
expect_bad "is also in" experiment merge --out-dir "$work/x" \
  "$p/sims.shard-0-of-3.csv" "$p/sims.shard-0-of-3.csv" "$p/sims.shard-2-of-3.csv"
"$cli" experiment sims --trials 7 --n-max 12 --seed 6 --shard 1/3 --out-dir "$work/other" >/dev/null
expect_bad "not from the same sweep" experiment merge --out-dir "$work/x" \
  "$p/sims.shard-0-of-3.csv" "$work/other/sims.shard-1-of-3.csv" "$p/sims.shard-2-of-3.csv"
expect_bad "not a shard file" experiment merge --out-dir "$work/x" "$work/sims/whole/sims.csv"
expect_bad "--shard must look like I/N" experiment sims --shard 1 --out-dir "$work/x"
expect_bad "shard index must be < the shard count 2 (got 2)" experiment tsp --shard 2/2 --out-dir "$work/x"
echo "experiment_shard_test passed"
