#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The batch stream's throughput target of issue 19 (docs/benchmarks.md, "The batch
# stream"), in one run on one server: n = 10 ComputeStrategy scenarios through one
# ComputeStrategyBatch stream against unary calls with 64 in flight on one connection,
# both with evasion-loadgen, ROUNDS times in turn (unary, stream; unary, stream; ...).
# Each ratio is taken within a round, so that load from other jobs that changes between
# rounds moves one ratio, not all; prints each round and the median ratio.
# Usage: benchmarks/batch_stream.sh [BIN_DIR] [SECONDS] [ROUNDS]   (build/bin, 5, 3)
# EVASION_SERVER_FLAGS: more server flags; EVASION_STREAM_FLAGS: more flags of the stream
# run (e.g. --cork 1: flush every message).
# Performance numbers only: nothing is asserted. Traffic goes to 127.0.0.1 only.
set -euo pipefail
# shellcheck source=benchmarks/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
seconds="${2:-5}"
rounds="${3:-3}"
evasion_bench_require jq jq
evasion_bench_server "${1:-}" || exit 1
run() {
  "$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --channels 1 --n 10 \
    --requests 100000000 --duration "$seconds" --json "$@"
}
ratios=()
echo "| round | unary, 64 in flight, 1 connection | one stream | ratio |"
echo "|---:|---:|---:|---:|"
for ((r = 1; r <= rounds; ++r)); do
  unary="$(run --mode grpc --in-flight 64)"
  # shellcheck disable=SC2086  # a word list on purpose
  stream="$(run --mode stream ${EVASION_STREAM_FLAGS:-})"
  u="$(jq -r 'if .failed == 0 then .rps else "failed" end' <<<"$unary")"
  s="$(jq -r 'if .failed == 0 then .rps else "failed" end' <<<"$stream")"
  ratio="$(awk -v s="$s" -v u="$u" 'BEGIN { printf "%.2f", s / u }')"
  ratios+=("$ratio")
  echo "| $r | $u calls/s | $s items/s | ${ratio}x |"
done
median="$(printf '%s\n' "${ratios[@]}" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')"
echo "median ratio: ${median}x (range $(printf '%s\n' "${ratios[@]}" | sort -n | head -1)-$(printf '%s\n' "${ratios[@]}" | sort -n | tail -1))"
