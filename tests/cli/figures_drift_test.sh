#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# scripts/figures.sh --check fails, naming file, row and column, when a committed figure or
# a quoted number drifts, and passes when only a timing column changes. Works on copies of
# docs/ (--root), so the tree is never touched.
# Usage: figures_drift_test.sh REPO EVASION CLOSED_FORM_TEST
set -euo pipefail
repo=$1 evasion=$2 cft=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

fresh_copy() { rm -rf "$tmp/root"; mkdir -p "$tmp/root"; cp -r "$repo/docs" "$tmp/root/"; }
# set_cell FILE KEY COLUMN VALUE: the row whose first field is KEY gets VALUE in COLUMN.
set_cell() {
  local f="$tmp/root/docs/figures/$1"
  awk -F, -v OFS=, -v key="$2" -v col="$3" -v val="$4" \
    'NR > 1 && $1 == key { $col = val } { print }' "$f" > "$f.new" && mv "$f.new" "$f"
}
figures() {
  "$repo/scripts/figures.sh" --root "$tmp/root" --evasion "$evasion" \
    --closed-form-test "$cft" "$@" > "$tmp/out" 2>&1
}
# expect WANT_RC TEXT... -- ARGS: figures ARGS exits WANT_RC and prints every TEXT.
expect() {
  local want=$1; shift
  local texts=()
  while [ "$1" != "--" ]; do texts+=("$1"); shift; done
  shift
  local rc=0
  figures "$@" || rc=$?
  if [ "$rc" != "$want" ]; then
    echo "FAIL: figures.sh $* exited $rc, want $want:"; cat "$tmp/out"; fails=$((fails + 1))
    return
  fi
  for t in "${texts[@]}"; do
    if ! grep -qF -- "$t" "$tmp/out"; then
      echo "FAIL: figures.sh $* did not print: $t"; cat "$tmp/out"; fails=$((fails + 1))
    fi
  done
  echo "ok: figures.sh $* -> exit $rc"
}

# The committed copy passes.
fresh_copy
expect 0 "match the code" -- --check --jobs sims,render
# A cell no doc quotes (sims.csv, n = 10, seq_grec_sd is column 7).
fresh_copy
set_cell sims.csv 10 7 1.5
expect 1 "docs/figures/sims.csv line 6 (n=10) column seq_grec_sd: committed 1.5, the code gives" \
  -- --check --jobs sims
# A quoted cell: the CSV check and the quoted-number check both fire (n = 4, column 2).
fresh_copy
good=$(awk -F, '$1 == 4 { print $2 }' "$tmp/root/docs/figures/sims.csv")
set_cell sims.csv 4 2 17
expect 1 "docs/figures/sims.csv line 3 (n=4) column trials_seq_grec_optimal: committed 17, the code gives $good" \
  "docs/experiments.md line" "quotes $good in \`SEQ_GREC found it in" "column trials_seq_grec_optimal gives 17" \
  -- --check --jobs sims
# A number in the prose (no experiment is run).
fresh_copy
sed -i "s|SEQ_GREC found it in $good/50 (n = 4)|SEQ_GREC found it in 17/50 (n = 4)|" \
  "$tmp/root/docs/experiments.md"
expect 1 "quotes 17 in \`SEQ_GREC found it in" "sims.csv (n=4) column trials_seq_grec_optimal gives $good" \
  -- --numbers-only --check
# The plain run puts the number back.
expect 0 -- --numbers-only
expect 0 -- --numbers-only --check
# A paper-notes count (closed_form_counts.txt) and the sentence that quotes it.
fresh_copy
sed -i 's|vs evaluation: 13727 agree, 6273 disagree|vs evaluation: 13700 agree, 6300 disagree|' \
  "$tmp/root/docs/figures/closed_form_counts.txt"
expect 1 "docs/figures/closed_form_counts.txt line" "closed_form_test prints" \
  "docs/paper-notes.md line" "quotes 6,273" "gives 6,300" -- --check --jobs counts
# A timing column is not compared (tsp.csv seconds is column 5).
fresh_copy
set_cell tsp.csv 1000 5 999.999
expect 0 "match the code" -- --check --quick --jobs tsp

if [ "$fails" != 0 ]; then echo "$fails failure(s)"; exit 1; fi
echo "all drift cases behave"
