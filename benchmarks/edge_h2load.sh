#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The service-edge throughput table of docs/benchmarks.md, in one run: starts a real
# evasion-server (default flags, --log-level warn) on free loopback ports and drives it
# with h2load (Debian's nghttp2-client): the library's own grpc.health.v1 Check (the
# yardstick), gRPC InterceptTime n = 10 and n = 100 at 64 calls in flight, HTTP/1.1
# keep-alive POST /v1/intercept-time n = 10, and the same gRPC call at 4 in flight. A call
# counts only when the server's evasion_requests_total{code="OK"} moved by it (scraped
# before and after each row), because h2load counts gRPC errors in trailers as HTTP 200.
# Prints one markdown table with the ratios of that run. The rows run ROUNDS times in turn
# (health, n = 10, n = 100, HTTP, 4 in flight; then again), and each ratio is taken within
# a round, so that a change of load on this shared machine between two rows moves one
# round's ratio, not the table: the table gives the median rate of each row and the median
# ratio over the rounds with its range.
# Usage: benchmarks/edge_h2load.sh [BIN_DIR] [CALLS] [ROUNDS]   (default build/bin, 20000, 3)
# Performance numbers only: nothing is asserted. Traffic goes to 127.0.0.1 only.
set -euo pipefail
# shellcheck source=benchmarks/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
calls="${2:-20000}"
rounds="${3:-3}"
evasion_bench_require h2load nghttp2-client
work="$(mktemp -d)"
evasion_bench_server "${1:-}" 'rm -rf "$work"' || exit 1

# Request bodies: InterceptTimeRequest with n seeded evaders at speed 0.4, as gRPC frames
# (flag byte, 4-byte length, message) and as proto3 JSON; the health frame is empty.
/usr/bin/python3 - "$bench_root/tests/e2e" "$work" <<'PY'
import random, struct, sys
sys.path.insert(0, sys.argv[1])
import harness
from google.protobuf import json_format
pb = harness.load_stubs()["evasion_pb2"]
out = sys.argv[2]
def frame(msg):
    data = msg.SerializeToString()
    return b"\0" + struct.pack(">I", len(data)) + data
for n in (10, 100):
    rng = random.Random(n)
    r = pb.InterceptTimeRequest()
    for _ in range(n):
        p = r.evaders.add(); p.x = rng.uniform(-20, 20); p.y = rng.uniform(-20, 20)
        r.speeds.append(0.4)
    open(f"{out}/it{n}.grpc", "wb").write(frame(r))
    open(f"{out}/it{n}.json", "w").write(json_format.MessageToJson(r))
open(f"{out}/health.grpc", "wb").write(b"\0\0\0\0\0")
PY

ok_count() {  # OK calls the server counted for InterceptTime on transport $1
  curl -fsS "http://127.0.0.1:$metrics_port/metrics" |
    awk -v t="$1" '$1 ~ /^evasion_requests_total\{/ && $1 ~ /method="InterceptTime"/ &&
                   $1 ~ /code="OK"/ && $1 ~ ("transport=\"" t "\"") { s += $2 } END { print s + 0 }'
}
G="http://127.0.0.1:$grpc_port"
GH=(-H 'content-type: application/grpc' -H 'te: trailers')
rows=()
run() {  # label in_flight transport h2load-args...
  local label="$1" inflight="$2" transport="$3"; shift 3
  local before after out secs done_
  before=$(ok_count "$transport")
  out="$(h2load -t 1 "$@" 2>&1)"
  after=$(ok_count "$transport")
  secs=$(grep -oP 'finished in \K[0-9.]+(ms|s)' <<<"$out" | head -1 |
         awk '/ms$/ { printf "%.3f", $0 / 1000; next } { printf "%.3f", $0 + 0 }')
  done_=$(grep -oP 'requests: .* \K[0-9]+(?= succeeded)' <<<"$out" | head -1)
  local counted=$((after - before))
  [[ "$label" == *health* ]] && counted="$done_"
  rows+=("$round|$label|$inflight|$counted|$secs")
}
for round in $(seq 1 "$rounds"); do
  run "gRPC health Check" 64 grpc -c 4 -m 16 -n "$calls" "${GH[@]}" -d "$work/health.grpc" \
    "$G/grpc.health.v1.Health/Check"
  run "gRPC InterceptTime n = 10" 64 grpc -c 4 -m 16 -n "$calls" "${GH[@]}" -d "$work/it10.grpc" \
    "$G/evasion.v1.EvasionService/InterceptTime"
  run "gRPC InterceptTime n = 100" 64 grpc -c 4 -m 16 -n "$calls" "${GH[@]}" -d "$work/it100.grpc" \
    "$G/evasion.v1.EvasionService/InterceptTime"
  run "HTTP/1.1 keep-alive POST n = 10" 4 http --h1 -c 4 -n "$calls" \
    -H 'content-type: application/json' -d "$work/it10.json" \
    "http://127.0.0.1:$http_port/v1/intercept-time"
  run "gRPC InterceptTime n = 10, 4 in flight" 4 grpc -c 4 -m 1 -n "$calls" "${GH[@]}" \
    -d "$work/it10.grpc" "$G/evasion.v1.EvasionService/InterceptTime"
done

/usr/bin/python3 - "$calls" "${rows[@]}" <<'PY'
import statistics, sys
calls = int(sys.argv[1])
rows = [r.split("|") for r in sys.argv[2:]]
labels = list(dict.fromkeys(r[1] for r in rows))          # in run order
inflight = {r[1]: r[2] for r in rows}
rate, counted, secs = {}, {}, {}                           # per (round, label)
for rnd, label, _, ok, s in rows:
    s = float(s) if s else 0.0
    rate[rnd, label] = int(ok) / s if s > 0 else 0.0
    counted[label] = counted.get(label, 0) + int(ok)
    secs.setdefault(label, []).append(s)
rounds = sorted(set(r[0] for r in rows), key=int)
def ratios(num, den):
    return [rate[r, num] / rate[r, den] if rate[r, den] > 0 else 0.0 for r in rounds]
def show(values, what):
    return "%.2fx %s (%.2f-%.2f)" % (statistics.median(values), what, min(values), max(values))
print(f"{len(rounds)} rounds of {calls} calls a row; median (min-max) over the rounds")
print()
print("| call | in flight | OK calls (server-counted) | median time s | median OK calls/s | ratio |")
print("|---|---:|---:|---:|---:|---|")
H, G10, G10_4 = ("gRPC health Check", "gRPC InterceptTime n = 10",
                 "gRPC InterceptTime n = 10, 4 in flight")
for label in labels:
    ratio = ""
    if label in (G10, "gRPC InterceptTime n = 100"):
        ratio = show(ratios(label, H), "health")
    elif label.startswith("HTTP"):
        ratio = show(ratios(label, G10), "gRPC n = 10 at 64 in flight") + ", " + \
                show(ratios(label, G10_4), "at 4 in flight")
    median_rate = statistics.median(rate[r, label] for r in rounds)
    print(f"| {label} | {inflight[label]} | {counted[label]}/{calls * len(rounds)} | "
          f"{statistics.median(secs[label]):.3f} | {median_rate:.0f} | {ratio} |")
PY
