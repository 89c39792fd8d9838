#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Hamiltonian-path table of issue 21 from one run: `evasion path --time-limit` on the
# seeded uniform point sets of docs/benchmarks.md (`evasion generate --side 1 --seed 1`),
# for m = 10^4 and 10^5 at the issue's budgets, free end from point 0 and fixed ends
# (start 0, end m-1). Every case is run by NEW and, when given, by BASE (an `evasion`
# binary built from an older commit) one after the other, so that both see the same load.
# Prints L/sqrt(mA) (A: the points' bounding box, as `evasion path` reports it), wall and
# CPU (user + sys) seconds, the kicks done and the peak RSS (/usr/bin/time), then the gap
# to linkern's figures of the issue and the ratio NEW/BASE.
#
#   benchmarks/path_table.sh NEW_EVASION [BASE_EVASION]
#
# Environment: PATH_TABLE_LARGE=1 adds m = 10^5 at 60 s and m = 10^6 at 60 s (minutes);
# PATH_TABLE_DIR (default: a fresh mktemp -d) keeps the generated inputs between runs.
# Bounded: at most 10 cases x 2 binaries, each stopped by its own --time-limit.
set -euo pipefail
new="${1:?usage: path_table.sh NEW_EVASION [BASE_EVASION]}"
base="${2:-}"
dir="${PATH_TABLE_DIR:-$(mktemp -d)}"
mkdir -p "$dir"

# case: m budget end linkern
cases=(
  "10000 0.6 free 0.7259"
  "10000 7 free 0.7216"
  "10000 7 fixed 0.7214"
  "100000 10 free 0.7188"
)
if [[ "${PATH_TABLE_LARGE:-0}" == 1 ]]; then
  cases+=("100000 60 free 0.7151" "1000000 60 free -")
fi

input() {
  local m="$1" f="$dir/g$1.json"
  [[ -s "$f" ]] || "$new" generate --n "$m" --seed 1 --side 1 --out "$f"
  echo "$f"
}

# run BIN m budget end -> "ratio wall cpu kicks rss_mb"
run() {
  local bin="$1" m="$2" t="$3" end="$4" f extra=()
  f="$(input "$m")"
  [[ "$end" == fixed ]] && extra=(--end "$((m - 1))")
  /usr/bin/time -f "%e %U %S %M" -o "$dir/time.txt" \
    "$bin" path --input "$f" --time-limit "$t" "${extra[@]}" >"$dir/out.json"
  python3 - "$dir/out.json" "$dir/time.txt" <<'EOF'
import json, sys
out = json.load(open(sys.argv[1]))
wall, user, sys_, rss = open(sys.argv[2]).read().split()[-4:]
print(f"{out['length_over_sqrt_mA']:.4f} {float(wall):.2f} {float(user) + float(sys_):.2f} "
      f"{out['kicks']} {int(rss) / 1024:.0f}")
EOF
}

echo "# $(date -u +%FT%TZ) load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| m | budget | ends | linkern | new L/sqrt(mA) | wall | CPU | kicks | RSS MB | gap to linkern |" \
     "base L/sqrt(mA) | base wall | base CPU | base kicks | new/base |"
echo "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for c in "${cases[@]}"; do
  read -r m t end lk <<<"$c"
  read -r r wall cpu kicks rss <<<"$(run "$new" "$m" "$t" "$end")"
  gap="-"
  [[ "$lk" != - ]] && gap="$(python3 -c "print(f'{($r / $lk - 1) * 100:+.2f} %')")"
  b="| - | - | - | - | - |"
  if [[ -n "$base" ]]; then
    read -r br bwall bcpu bkicks _ <<<"$(run "$base" "$m" "$t" "$end")"
    ratio="$(python3 -c "print(f'{$r / $br:.4f}')")"
    b="| $br | $bwall | $bcpu | $bkicks | $ratio |"
  fi
  echo "| $m | $t s | $end | $lk | $r | $wall | $cpu | $kicks | $rss | $gap $b"
done
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
