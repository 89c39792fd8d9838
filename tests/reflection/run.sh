#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# ctest reflection_resolves_every_service: builds the Go reflection client offline
# (GO111MODULE=off, Debian's GOPATH /usr/share/gocode), starts build/bin/evasion-server on
# free loopback ports, and requires the client to list and resolve every service and method,
# including grpc.health.v1.Health (whose file the server registers by linking the
# third-party proto target) and the reflection service itself.
# Usage: run.sh SERVER_BINARY WORK_DIR
set -euo pipefail
server_bin="$1"
mkdir -p "$2"
work="$(cd "$2" && pwd)"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
client="$work/reflection_client"
GO111MODULE=off GOPATH=/usr/share/gocode GOCACHE="$work/gocache" \
  go build -o "$client" "$here/reflection_client.go"

read -r grpc_port http_port metrics_port < <("$root/scripts/free_ports.sh" 3)
log="$work/server.log"
"$server_bin" --bind-address 127.0.0.1 --grpc-port "$grpc_port" --http-port "$http_port" \
  --metrics-port "$metrics_port" >"$log" 2>&1 &
server_pid=$!
trap 'kill -TERM "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do  # up to ~20 s
  curl -fsS --max-time 1 "http://127.0.0.1:$http_port/readyz" >/dev/null 2>&1 && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$log" >&2; exit 1; }
  sleep 0.2
done

out="$("$client" -addr "127.0.0.1:$grpc_port" -timeout 20s)"
echo "$out"
for want in evasion.v1.EvasionService/ComputeStrategy evasion.v1.EvasionService/CaptureTour \
            grpc.health.v1.Health/Check grpc.health.v1.Health/Watch \
            grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo; do
  grep -qx "$want" <<<"$out" || { echo "run.sh: $want was not resolved" >&2; exit 1; }
done
