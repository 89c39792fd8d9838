#!/usr/bin/env bash
# The README's main command: install missing packages, build, start evasion-server on free
# loopback ports, wait until GET /readyz answers, ask it for the strategy of a random
# 8-evader scenario through the CLI, print the web playground's address, then stop the
# server with SIGTERM. With --serve (or EVASION_SERVE=1) it keeps serving until Ctrl-C,
# so the playground can be opened in a browser.
# Environment: EVASION_BUILD_DIR (default build), EVASION_JOBS (default 2),
# EVASION_DEFAULT_PORTS=1 to use 50051/8080/9464 instead of free ports.
set -euo pipefail

serve="${EVASION_SERVE:-0}"
for arg in "$@"; do
  case "$arg" in
    --serve) serve=1 ;;
    *) echo "run.sh: unknown argument $arg (usage: run.sh [--serve])" >&2; exit 2 ;;
  esac
done

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
# shellcheck source=scripts/deps.sh
source scripts/deps.sh
evasion_install_deps

build_dir="${EVASION_BUILD_DIR:-build}"
jobs="${EVASION_JOBS:-2}"
cmake -S . -B "$build_dir" -G Ninja >/dev/null
cmake --build "$build_dir" -j "$jobs" --target evasion evasion-server
bin="$build_dir/bin"

if [[ "${EVASION_DEFAULT_PORTS:-0}" == 1 ]]; then
  grpc_port=50051 http_port=8080 metrics_port=9464
else
  read -r grpc_port http_port metrics_port < <(scripts/free_ports.sh 3)
fi

log="$(mktemp -t evasion-server.XXXXXX.log)"
"$bin/evasion-server" --grpc-port "$grpc_port" --http-port "$http_port" \
  --metrics-port "$metrics_port" >"$log" 2>&1 &
server_pid=$!
stop_server() {
  if kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
}
trap stop_server EXIT

ready=0
for _ in $(seq 1 100); do   # up to ~20 s
  if ! kill -0 "$server_pid" 2>/dev/null; then
    echo "run.sh: evasion-server exited early; its log:" >&2
    cat "$log" >&2
    exit 1
  fi
  if curl -fsS --max-time 1 "http://127.0.0.1:$http_port/readyz" >/dev/null 2>&1; then
    ready=1
    break
  fi
  sleep 0.2
done
if [[ "$ready" != 1 ]]; then
  echo "run.sh: evasion-server not ready on 127.0.0.1:$http_port/readyz after 20 s; log:" >&2
  cat "$log" >&2
  exit 1
fi
echo "evasion-server ready: gRPC 127.0.0.1:$grpc_port, HTTP 127.0.0.1:$http_port," \
  "metrics 127.0.0.1:$metrics_port/metrics"
echo "\$ evasion generate --n 8 --seed 1 | evasion strategy --server 127.0.0.1:$grpc_port --input - --format table"

"$bin/evasion" generate --n 8 --seed 1 |
  "$bin/evasion" strategy --server "127.0.0.1:$grpc_port" --input - --format table

# The web playground is the server's GET / (web/, compiled in).
if ! curl -fsS --max-time 5 "http://127.0.0.1:$http_port/" | grep -q 'data-role="total-time"'; then
  echo "run.sh: GET / on 127.0.0.1:$http_port did not serve the web playground" >&2
  exit 1
fi
echo "web playground: http://127.0.0.1:$http_port/"
if [[ "$serve" == 1 ]]; then
  echo "serving until Ctrl-C (the server stops with SIGTERM then)"
  trap 'kill -TERM "$server_pid" 2>/dev/null || true' INT TERM
  wait "$server_pid" || true
  wait "$server_pid" 2>/dev/null || true
  trap - EXIT
  echo "evasion-server stopped"
  exit 0
fi

trap - EXIT
kill -TERM "$server_pid"
server_status=0
wait "$server_pid" || server_status=$?
if [[ "$server_status" != 0 ]]; then
  echo "run.sh: evasion-server exited with status $server_status after SIGTERM; log:" >&2
  cat "$log" >&2
  exit 1
fi
echo "evasion-server stopped cleanly (SIGTERM, exit 0)"
rm -f "$log"
