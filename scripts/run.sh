#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's main command: install missing packages, build, start evasion-server on free
# loopback ports, wait until GET /readyz answers, ask it for the strategy of a random
# 8-evader scenario through the CLI, check that GET / serves the web playground, then keep
# the server in the foreground (its addresses printed, its log followed) until Ctrl-C or
# SIGTERM, which stop it cleanly.
# Usage: run.sh [--serve | --once]. --serve (the default) keeps the server running after
# the query; --once stops it right after (as EVASION_RUN_ONCE=1 does; CI and tests).
# Environment: EVASION_BUILD_DIR (default build), EVASION_JOBS (default 2),
# EVASION_DEFAULT_PORTS=1 to use 50051/8080/9464 instead of free ports,
# EVASION_RUN_ONCE=1 to stop the server right after the demo query (--serve overrides it).
set -euo pipefail

usage="usage: run.sh [--serve | --once]  (--serve, the default: keep the server running until Ctrl-C; --once: stop it after the query, as EVASION_RUN_ONCE=1)"
if [[ $# -gt 1 ]]; then
  echo "run.sh: takes at most one argument (got $#: $*); $usage" >&2
  exit 2
fi
case "${1:-}" in
  "") ;;
  --serve) EVASION_RUN_ONCE=0 ;;
  --once) EVASION_RUN_ONCE=1 ;;
  -h|--help) echo "$usage"; exit 0 ;;
  *) echo "run.sh: unknown argument '$1'; $usage" >&2; exit 2 ;;
esac

# shellcheck source=scripts/deps.sh
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
evasion_command_setup  # cd to the root, missing packages installed, $build_dir, $jobs
cmake -S . -B "$build_dir" -G Ninja >/dev/null
cmake --build "$build_dir" -j "$jobs" --target evasion evasion-server
bin="$build_dir/bin"

if [[ "${EVASION_DEFAULT_PORTS:-0}" == 1 ]]; then
  grpc_port=50051 http_port=8080 metrics_port=9464
fi

# shellcheck source=scripts/server_lib.sh
source scripts/server_lib.sh
log="$(mktemp -t evasion-server.XXXXXX.log)"
stop_server() { evasion_stop_server || true; }
trap stop_server EXIT
evasion_start_server "$bin" "$log" || exit 1
echo "evasion-server ready: gRPC 127.0.0.1:$grpc_port, HTTP 127.0.0.1:$http_port," \
  "metrics 127.0.0.1:$metrics_port/metrics"
echo "\$ evasion generate --n 8 --seed 1 | evasion strategy --server 127.0.0.1:$grpc_port --input - --format table"

"$bin/evasion" generate --n 8 --seed 1 |
  "$bin/evasion" strategy --server "127.0.0.1:$grpc_port" --input - --format table

# The web playground is the server's GET / (web/, compiled in). The page is read whole
# before grep: `curl | grep -q` under pipefail fails when grep stops reading early
# (curl: (23) Failed writing body).
page="$(curl -fsS --max-time 5 "http://127.0.0.1:$http_port/" || true)"
if ! grep -q 'data-role="total-time"' <<<"$page"; then
  echo "run.sh: GET / on 127.0.0.1:$http_port did not serve the web playground" >&2
  exit 1
fi
echo "web playground: http://127.0.0.1:$http_port/"

# Stops the server with SIGTERM and checks that it drained and exited 0.
finish() {
  trap - EXIT INT TERM
  kill -TERM "$server_pid" 2>/dev/null || true
  server_status=0
  wait "$server_pid" || server_status=$?
  [[ -n "${tail_pid:-}" ]] && { kill "$tail_pid" 2>/dev/null || true; wait "$tail_pid" 2>/dev/null || true; }
  if [[ "$server_status" != 0 ]]; then
    echo "run.sh: evasion-server exited with status $server_status after SIGTERM; log:" >&2
    cat "$log" >&2
    exit 1
  fi
  echo "evasion-server stopped cleanly (SIGTERM, exit 0)"
  rm -f "$log"
  exit 0
}

if [[ "${EVASION_RUN_ONCE:-0}" == 1 ]]; then
  finish
fi

trap finish INT TERM
echo
echo "evasion-server is running (pid $server_pid): gRPC 127.0.0.1:$grpc_port," \
  "HTTP http://127.0.0.1:$http_port, metrics http://127.0.0.1:$metrics_port/metrics"
echo "Ctrl-C (or SIGTERM to pid $$) stops it. Its log ($log):"
tail -n +1 -f --pid="$server_pid" "$log" &
tail_pid=$!
# `wait` returns early when a trapped signal arrives; finish then stops the server.
while kill -0 "$server_pid" 2>/dev/null; do
  wait "$server_pid" || true
done
trap - EXIT INT TERM
[[ -n "${tail_pid:-}" ]] && wait "$tail_pid" 2>/dev/null || true
echo "run.sh: evasion-server exited on its own; log: $log" >&2
exit 1
