#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Functional smoke test of the benchmark programs (no timing is asserted):
#   smoke_test.sh core BIN_DIR     every core benchmark runs once, none reports an error,
#                                  and the ratio tables are printed;
#   smoke_test.sh json BIN_DIR     evasion-json-bench runs both parsers at n = 10 and 100
#                                  without an error and prints the ratio table;
#   smoke_test.sh loadgen BIN_DIR  evasion-loadgen refuses non-loopback targets and bad
#                                  flags, and completes exactly --requests calls against a
#                                  real evasion-server on free loopback ports.
set -euo pipefail
mode="$1"
bin="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
fail() { echo "FAIL: $*" >&2; exit 1; }

case "$mode" in
core)
  out="$("$bin/evasion-core-bench" --benchmark_min_time=0.001 \
           --benchmark_filter='/(16|20)$')"
  echo "$out"
  if grep -q "ERROR OCCURRED" <<<"$out"; then fail "a benchmark reported an error"; fi
  for family in BM_Evaluate BM_Exact BM_Greedy BM_SeqGrec BM_Small_Exact \
                BM_Small_Greedy BM_Small_SeqGrec BM_Small_Exhaustive; do
    grep -qE "^$family/(16|20) " <<<"$out" || fail "$family did not run"
  done
  grep -q "^Scaling within this run" <<<"$out" || fail "no scaling table"
  grep -q "^Speed-up over BM_Small_Exhaustive" <<<"$out" || fail "no speed-up table"
  # EXACT and EXHAUSTIVE agree: of_optimum is exactly 1 for both at n = 16 and 20.
  for n in 16 20; do
    for family in BM_Small_Exact BM_Small_Exhaustive; do
      awk -v f="$family/$n" '$1 == f { found = 1; if ($NF != 1) exit 1 } END { exit !found }' \
        <<<"$out" || fail "$family/$n of_optimum is not 1"
    done
  done
  ;;
json)
  out="$("$bin/evasion-json-bench" --benchmark_min_time=0.001)"
  echo "$out"
  if grep -q "ERROR OCCURRED" <<<"$out"; then fail "a benchmark reported an error"; fi
  for run in BM_Parse_ParseJson/10 BM_Parse_ParseJson/100 BM_Parse_Protobuf/10 \
             BM_Parse_Protobuf/100; do
    grep -qE "^$run " <<<"$out" || fail "$run did not run"
  done
  grep -q "^Speed-up over BM_Parse_Protobuf" <<<"$out" || fail "no speed-up table"
  ;;
loadgen)
  status=0
  "$bin/evasion-loadgen" --server 192.0.2.1:50051 --requests 1 2>/tmp/loadgen.$$ || status=$?
  [[ "$status" == 2 ]] || fail "non-loopback --server gave exit $status, want 2"
  grep -q "must be loopback" /tmp/loadgen.$$ || fail "no loopback message"
  status=0
  "$bin/evasion-loadgen" --algorithm NOPE --requests 1 2>/tmp/loadgen.$$ || status=$?
  [[ "$status" == 2 ]] || fail "bad --algorithm gave exit $status, want 2"
  status=0
  "$bin/evasion-loadgen" --server 127.0.0.1:99999 --requests 1 2>/tmp/loadgen.$$ || status=$?
  [[ "$status" == 2 ]] || fail "port 99999 gave exit $status, want 2"
  grep -q "port must be 1..65535" /tmp/loadgen.$$ || fail "no port message"
  rm -f /tmp/loadgen.$$

  # shellcheck source=scripts/server_lib.sh
  source "$here/../scripts/server_lib.sh"
  trap 'evasion_stop_server' EXIT
  evasion_start_server "$bin" - --log-level warn || fail "evasion-server did not start"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --channels 3 \
           --requests 60 --duration 30 --n 12 --json)"
  echo "$out"
  jq -e '.ok == 60 and .failed == 0 and .channels == 3 and .p50_ms > 0
         and .p50_ms <= .p90_ms and .p90_ms <= .p99_ms and .p99_ms <= .max_ms' \
    <<<"$out" >/dev/null || fail "loadgen result: $out"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --channels 2 \
           --requests 10 --n 3 --algorithm SEQ_GREC --json)"
  jq -e '.ok == 10 and .failed == 0' <<<"$out" >/dev/null || fail "SEQ_GREC run: $out"
  # The other two modes: HTTP keep-alive POSTs and the gRPC health Check.
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$http_port" --mode http --call intercept \
           --channels 2 --requests 40 --n 10 --json)"
  echo "$out"
  jq -e '.ok == 40 and .failed == 0 and .mode == "http"' <<<"$out" >/dev/null \
    || fail "http mode: $out"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$http_port" --mode http --call strategy \
           --channels 1 --requests 5 --n 6 --json)"
  jq -e '.ok == 5 and .failed == 0' <<<"$out" >/dev/null || fail "http strategy: $out"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --mode health --channels 2 \
           --requests 40 --json)"
  echo "$out"
  jq -e '.ok == 40 and .failed == 0 and .mode == "health"' <<<"$out" >/dev/null \
    || fail "health mode: $out"
  # The batch stream (one stream per connection, exactly --requests items) and several
  # unary calls in flight on one connection.
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --mode stream --channels 2 \
           --requests 333 --n 10 --json)"
  echo "$out"
  jq -e '.ok == 333 and .failed == 0 and .mode == "stream" and .p50_ms <= .max_ms' \
    <<<"$out" >/dev/null || fail "stream mode: $out"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --channels 1 --in-flight 8 \
           --requests 80 --n 10 --json)"
  jq -e '.ok == 80 and .failed == 0 and .in_flight == 8' <<<"$out" >/dev/null \
    || fail "in-flight run: $out"
  status=0
  "$bin/evasion-loadgen" --mode stream --call intercept --requests 1 2>/dev/null || status=$?
  [[ "$status" == 2 ]] || fail "--mode stream --call intercept gave exit $status, want 2"
  out="$("$bin/evasion-loadgen" --server "127.0.0.1:$grpc_port" --call intercept \
           --channels 2 --requests 40 --n 100 --json)"
  jq -e '.ok == 40 and .failed == 0 and .call == "intercept"' <<<"$out" >/dev/null \
    || fail "grpc intercept: $out"
  # Every call above reached the server's OK counter (HTTP: 45, gRPC InterceptTime: 40).
  metrics="$(curl -fsS "http://127.0.0.1:$metrics_port/metrics")"
  grep -q 'evasion_requests_total{code="OK",method="InterceptTime",transport="http"} 40' \
    <<<"$metrics" || fail "server did not count 40 OK HTTP InterceptTime calls"
  grep -q 'evasion_requests_total{code="OK",method="InterceptTime",transport="grpc"} 40' \
    <<<"$metrics" || fail "server did not count 40 OK gRPC InterceptTime calls"
  ;;
*)
  fail "mode must be core, json or loadgen (got '$mode')"
  ;;
esac
echo "PASS: $mode"
