# SPDX-License-Identifier: Apache-2.0
# Sourced by the scripts that start a real evasion-server (scripts/run.sh,
# benchmarks/smoke_test.sh, benchmarks/lib.sh): the one start-and-wait routine.
#
#   evasion_start_server BIN_DIR LOG [server flags...]
#     Starts BIN_DIR/evasion-server on $grpc_port, $http_port and $metrics_port (picks
#     three free loopback ports for the ones unset), its output to LOG ("-" for this
#     terminal), sets $server_pid, and waits up to 20 s until GET /readyz answers. On
#     failure (the server exits early or never gets ready) prints why and LOG, returns 1.
#   evasion_stop_server
#     SIGTERM and wait, if the server still runs; returns its exit status (0 if gone).
evasion_start_server() {
  local bin_dir="$1" log="$2"
  shift 2
  local lib_dir
  lib_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  if [[ -z "${grpc_port:-}" || -z "${http_port:-}" || -z "${metrics_port:-}" ]]; then
    read -r grpc_port http_port metrics_port < <("$lib_dir/free_ports.sh" 3)
  fi
  if [[ "$log" == - ]]; then
    "$bin_dir/evasion-server" --grpc-port "$grpc_port" --http-port "$http_port" \
      --metrics-port "$metrics_port" "$@" &
  else
    "$bin_dir/evasion-server" --grpc-port "$grpc_port" --http-port "$http_port" \
      --metrics-port "$metrics_port" "$@" >"$log" 2>&1 &
  fi
  server_pid=$!
  local _
  for _ in $(seq 1 100); do   # up to ~20 s
    if ! kill -0 "$server_pid" 2>/dev/null; then
      echo "evasion-server exited early; its output:" >&2
      [[ "$log" != - ]] && cat "$log" >&2
      return 1
    fi
    if curl -fsS --max-time 1 "http://127.0.0.1:$http_port/readyz" >/dev/null 2>&1; then
      return 0
    fi
    sleep 0.2
  done
  echo "evasion-server not ready on 127.0.0.1:$http_port/readyz after 20 s; its output:" >&2
  [[ "$log" != - ]] && cat "$log" >&2
  return 1
}

evasion_stop_server() {
  local status=0
  if [[ -n "${server_pid:-}" ]] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || status=$?
  fi
  return "$status"
}
