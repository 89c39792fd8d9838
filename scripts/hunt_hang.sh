#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Hunts a rare hang in a GoogleTest binary: repeats the tests matching a filter with the
# CPUs kept busy (preemption widens race windows), and when the output stops growing for
# 10 s prints every thread's stack (gdb) and stops. Bounded by a time limit.
#   scripts/hunt_hang.sh BINARY FILTER [SECONDS=300] [BUSY_LOOPS=3]
#   scripts/hunt_hang.sh build/tests/http_server_test 'HttpServerTest.LimitOverrun*' 300
# Exit 0: no stall within the limit; 1: a stall (stacks in $OUT/stacks.txt); 2: usage.
set -euo pipefail
if [[ $# -lt 2 ]]; then echo "usage: $0 BINARY FILTER [SECONDS] [BUSY_LOOPS]" >&2; exit 2; fi
bin=$1 filter=$2 limit=${3:-300} busy=${4:-3}
out=$(mktemp -d /tmp/hunt_hang.XXXXXX)
pids=()
cleanup() { kill "${pids[@]}" 2>/dev/null || true; }
trap cleanup EXIT
for _ in $(seq 1 "$busy"); do (while :; do :; done) & pids+=($!); done
"$bin" --gtest_filter="$filter" --gtest_repeat=-1 >"$out/log" 2>&1 &
test_pid=$!; pids+=("$test_pid")
start=$(date +%s) prev=-1
while kill -0 "$test_pid" 2>/dev/null; do
  sleep 10
  cur=$(wc -l <"$out/log")
  if [[ "$cur" == "$prev" ]]; then
    echo "stall after $(grep -c 'OK \]' "$out/log") passing runs; last lines:"
    tail -3 "$out/log"
    gdb -p "$test_pid" -batch -ex "thread apply all bt" >"$out/stacks.txt" 2>&1 || true
    echo "stacks: $out/stacks.txt"
    exit 1
  fi
  prev=$cur
  if (( $(date +%s) - start >= limit )); then
    echo "no stall in ${limit} s: $(grep -c 'OK \]' "$out/log") passing runs"
    exit 0
  fi
done
echo "the test binary exited (a failure?); log: $out/log"; tail -5 "$out/log"; exit 1
