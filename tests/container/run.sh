#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Container test: builds the image with podman (the unchanged Dockerfile), runs it with
# ports published on loopback, queries it from the host (HTTP, gRPC via the host CLI when
# built, metrics, health check), checks the recorded revision, non-root user and SIGTERM
# exit, then brings deploy/compose.yaml up (3 replicas, HAProxy, Prometheus) and runs the
# compose suite (tests/compose/stack_test.py) against it, a replica stopped and started
# during a bounded run of calls. Everything it starts is removed on exit, also on
# failure. Needs root and podman (apt-get install podman buildah podman-compose runc
# debootstrap uidmap slirp4netns iproute2).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
export CONTAINERS_CONF="$root/deploy/containers.conf"
export BUILDAH_ISOLATION=chroot

t0=$(date +%s)
step() { echo "== container test: $1 ($(( $(date +%s) - t0 )) s)"; }
# The reason is printed again as the very last line (after the containers' logs), where a
# CI log cut to its tail still shows it.
failure=""
fail() { failure="$*"; echo "container test FAILED: $*" >&2; exit 1; }

id="$$"
tag="localhost/evasion:test-$id"
lb_tag="localhost/evasion-lb:test-$id"
prom_tag="localhost/evasion-prometheus:test-$id"
tests_tag="localhost/evasion-tests:test-$id"
name="evasion-test-$id"
project="evasiontest$id"
revision="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
compose=(podman-compose -p "$project" -f deploy/compose.yaml)
compose_up=0
runner="${project}_tests_runner"
network="${project}_default"
gateway="" bridge="" monitor_pid=""

cleanup() {
  local status=$?
  set +e
  # First: once the stack goes down the monitor would log the silence as an outage.
  stop_dns_monitor
  if [[ "$status" != 0 && -n "$(podman ps -a -q --filter "name=^$name\$")" ]]; then
    echo "--- logs of $name:" >&2
    podman logs "$name" >&2
  fi
  podman rm -f -t 2 "$name" >/dev/null 2>&1
  if [[ "$compose_up" == 1 ]]; then
    if [[ "$status" != 0 ]]; then
      for c in $(podman ps -a --format '{{.Names}}' --filter "name=^${project}_"); do
        echo "--- last logs of $c:" >&2
        podman logs --tail 30 "$c" >&2
      done
    fi
    podman rm -f -t 2 "$runner" >/dev/null 2>&1
    "${compose[@]}" down -t 5 >/dev/null 2>&1
  fi
  podman network rm -f "$network" >/dev/null 2>&1
  if [[ "$status" != 0 ]]; then
    echo "--- summary: DNS monitor log, then the failed step's last lines" >&2
    cat "$tmp/dns_monitor.log" >&2 2>/dev/null
    [[ -s "$tmp/failed_step.log" ]] && tail -n 25 "$tmp/failed_step.log" >&2
    echo "container test FAILED after $(( $(date +%s) - t0 )) s: ${failure:-exit status $status}" >&2
  fi
  rm -rf "$tmp"
  podman rmi -f "$tests_tag" "$lb_tag" "$prom_tag" "$tag" >/dev/null 2>&1
  exit "$status"
}
tmp="$(mktemp -d -t evasion-container-test.XXXXXX)"
trap cleanup EXIT

# tests/container/dns_monitor.py logs every outage of the compose network's DNS server
# seen from the balancer's network namespace, with the listener's state (docs/deploy.md,
# "Limits found on the way"); it changes nothing.
start_dns_monitor() {
  local lb_pid
  lb_pid="$(podman inspect -f '{{.State.Pid}}' "${project}_lb_1")"
  python3 tests/container/dns_monitor.py --pid "$lb_pid" --server "$gateway" \
    --bridge "$bridge" --name server.dns.podman --log "$tmp/dns_monitor.log" \
    --max-seconds 1800 &
  monitor_pid=$!
}
stop_dns_monitor() {
  [[ -n "$monitor_pid" ]] || return 0
  kill "$monitor_pid" 2>/dev/null
  wait "$monitor_pid" 2>/dev/null
  monitor_pid=""
  echo "--- DNS monitor (tests/container/dns_monitor.py):"
  cat "$tmp/dns_monitor.log" 2>/dev/null
}

step "base image"
deploy/make-base-image.sh

step "podman build"
# --layers=false leaves no ~900 MB build-stage images behind; EVASION_KEEP_BUILD_CACHE=1
# keeps layers as a cache for the next local run instead.
layers=false
[[ "${EVASION_KEEP_BUILD_CACHE:-0}" == 1 ]] && layers=true
podman build --isolation=chroot --format docker --layers="$layers" \
  --build-arg GIT_REVISION="$revision" -t "$tag" -f Dockerfile .
label="$(podman image inspect --format '{{index .Config.Labels "org.opencontainers.image.revision"}}' "$tag")"
[[ "$label" == "$revision" ]] || fail "image label revision is '$label', want '$revision'"
size="$(podman image inspect --format '{{.Size}}' "$tag")"
echo "image $tag: revision $label, $((size / 1000000)) MB"

step "podman run with ports published on 127.0.0.1"
read -r grpc_port http_port metrics_port < <(scripts/free_ports.sh 3)
# The HEALTHCHECK is run once by hand below: without systemd podman cannot schedule it.
podman run -d --name "$name" --health-interval=disable \
  -p "127.0.0.1:$grpc_port:50051" -p "127.0.0.1:$http_port:8080" \
  -p "127.0.0.1:$metrics_port:9464" "$tag" >/dev/null
ready=0
for _ in $(seq 1 60); do
  [[ "$(podman inspect --format '{{.State.Running}}' "$name")" == true ]] ||
    fail "container exited before it was ready"
  if curl -fsS --max-time 1 "http://127.0.0.1:$http_port/readyz" >/dev/null 2>&1; then
    ready=1; break
  fi
  sleep 0.5
done
[[ "$ready" == 1 ]] || fail "GET /readyz on 127.0.0.1:$http_port not ready after 30 s"

[[ "$(podman exec "$name" id -u)" != 0 ]] || fail "the server runs as root"
env_rev="$(podman exec "$name" printenv EVASION_GIT_REVISION)"
[[ "$env_rev" == "$revision" ]] || fail "EVASION_GIT_REVISION is '$env_rev', want '$revision'"
podman healthcheck run "$name" >/dev/null || fail "the image's HEALTHCHECK failed"

step "HTTP from the host"
curl -fsS --max-time 5 "http://127.0.0.1:$http_port/healthz" >/dev/null
request="$(podman exec "$name" evasion generate --n 8 --seed 1)"
response="$(curl -fsS --max-time 10 -H 'Content-Type: application/json' \
  --data "$request" "http://127.0.0.1:$http_port/v1/strategy")"
jq -e '(.speeds | length) == 8 and (.total_time | type) == "number" and .total_time > 0
       and .proven_optimal == true' <<<"$response" >/dev/null ||
  fail "POST /v1/strategy: want 8 speeds, a positive total_time, proven_optimal: $response"
total="$(jq -r '.total_time' <<<"$response")"
echo "POST /v1/strategy: total_time $total"
code="$(curl -sS -o /dev/null -w '%{http_code}' --max-time 5 -H 'Content-Type: application/json' \
  --data '{"evaders": [' "http://127.0.0.1:$http_port/v1/strategy")"
[[ "$code" == 400 ]] || fail "malformed body gave HTTP $code, want 400"

step "gRPC from the host"
host_cli="${EVASION_BUILD_DIR:-build}/bin/evasion"
if [[ -x "$host_cli" ]]; then
  grpc_total="$("$host_cli" strategy --server "127.0.0.1:$grpc_port" --input - <<<"$request" |
    jq -r '.total_time')"
  [[ "$grpc_total" == "$total" ]] || fail "gRPC total_time $grpc_total differs from HTTP $total"
  "$host_cli" health --server "127.0.0.1:$grpc_port" >/dev/null
  echo "gRPC ComputeStrategy via $host_cli: total_time $grpc_total (same as HTTP)"
else
  echo "no host CLI at $host_cli; gRPC checked through the container's HEALTHCHECK only"
fi
metrics="$(curl -fsS --max-time 5 "http://127.0.0.1:$metrics_port/metrics")"
grep -q '^evasion_' <<<"$metrics" || fail "/metrics has no evasion_ metric"

step "SIGTERM stops the container with exit 0"
podman stop -t 15 "$name" >/dev/null
exit_code="$(podman inspect --format '{{.State.ExitCode}}' "$name")"
[[ "$exit_code" == 0 ]] || fail "server exited with $exit_code after SIGTERM"
podman rm "$name" >/dev/null

step "compose: images of the balancer, Prometheus and the test runner"
podman build --isolation=chroot --format docker --layers="$layers" -t "$lb_tag" deploy/lb
podman build --isolation=chroot --format docker --layers="$layers" -t "$prom_tag" \
  -f deploy/prometheus/Dockerfile deploy
podman build --isolation=chroot --format docker --layers="$layers" -t "$tests_tag" \
  --build-arg EVASION_IMAGE="$tag" deploy/tests

step "compose: up (3 replicas, balancer, Prometheus)"
read -r c_grpc c_http c_prom < <(scripts/free_ports.sh 3)
export EVASION_IMAGE="$tag" EVASION_LB_IMAGE="$lb_tag" EVASION_PROMETHEUS_IMAGE="$prom_tag" \
  EVASION_TESTS_IMAGE="$tests_tag" EVASION_GRPC_PORT="$c_grpc" EVASION_HTTP_PORT="$c_http" \
  EVASION_PROMETHEUS_PORT="$c_prom" GIT_REVISION="$revision"
compose_up=1
# The project's network is made here (podman-compose uses a network of its name as it
# finds it), so that its bridge's MAC address can be set before the stack's containers
# ask for the gateway's: a Linux bridge whose MAC was never set takes the lowest MAC of
# its ports and changes it as containers come and go, and every container's ARP entry
# for the gateway (where the DNS server listens) then points at nothing for 20-40 s.
# That was the "silent DNS" of earlier CI runs (tests/container/dns_outage_repro.sh:
# silent after 7 of 15 container restarts as it was, 0 of 20 with the MAC set).
podman network create --label "io.podman.compose.project=$project" \
  --label "com.docker.compose.project=$project" "$network" >/dev/null
gateway="$(podman network inspect "$network" --format '{{(index .Subnets 0).Gateway}}')"
bridge="$(podman network inspect "$network" --format '{{.NetworkInterface}}')"
# The test runner, the first container on the network (netavark makes the bridge with
# it): the compose `tests` service's image, mounts and environment, started once and
# kept for every mode of the suite (each mode is a `podman exec` in it), so no container
# comes or goes during the suite but the replica it stops and starts on purpose. Its
# resolv.conf lists the network's DNS server alone: podman adds the host's resolver after
# it, which answers "not found" for every name of the stack, so a client that found the
# network's server slow for a moment failed at once instead of asking it again.
podman run -d --name "$runner" --network "$network" \
  --dns "$gateway" --dns-search dns.podman \
  -v "$root:/src:ro" -e EVASION_PROTO_DIR=/src/proto -e PYTHONDONTWRITEBYTECODE=1 \
  "$tests_tag" sleep 3600 >/dev/null
[[ -e "/sys/class/net/$bridge/address" ]] || fail "no bridge $bridge for network $network"
ip link set dev "$bridge" address "$(cat "/sys/class/net/$bridge/address")"
echo "network $network: bridge $bridge, MAC set to $(cat "/sys/class/net/$bridge/address")"
"${compose[@]}" up --no-build -d server lb prometheus >/dev/null
start_dns_monitor
replicas=($(podman ps --format '{{.Names}}' --filter "name=^${project}_server_" | sort))
[[ "${#replicas[@]}" == 3 ]] || fail "want 3 server replicas, got: ${replicas[*]}"
[[ "$(podman inspect --format '{{.State.Running}}' "$runner" 2>/dev/null)" == true ]] ||
  fail "the test runner container $runner is not running"

# Waits (at most 60 s) until the network's DNS server answered 4 probes in a row from the
# runner's network namespace; prints how long when it had to wait.
dns_steady() {
  python3 tests/container/dns_monitor.py --pid "$(podman inspect -f '{{.State.Pid}}' "$runner")" \
    --server "$gateway" --name server.dns.podman --steady 4 --max-seconds 60 ||
    fail "the network's DNS server did not answer 4 probes in a row within 60 s"
}

# Runs stack_test.py MODE in the test runner; it passes when it exits 0 and its last line
# is "stack_test MODE: PASSED". Its output is kept for the failure summary.
stack_test() {
  local mode="$1" rc=0
  podman exec "$runner" python3 /src/tests/compose/stack_test.py "$@" \
    > "$tmp/step.log" 2>&1 || rc=$?
  cat "$tmp/step.log"
  if [[ "$rc" != 0 ]] || ! grep -qx "stack_test $mode: PASSED" "$tmp/step.log"; then
    cp "$tmp/step.log" "$tmp/failed_step.log"
    fail "stack_test $mode did not pass (exit $rc)"
  fi
}

step "compose suite: answers, every replica, Prometheus, bad input"
dns_steady
stack_test checks
# The balancer from the host too (published on loopback).
curl -fsS --max-time 5 "http://127.0.0.1:$c_http/readyz" >/dev/null ||
  fail "balancer not reachable on 127.0.0.1:$c_http"

step "compose suite: ${replicas[1]} stopped and started during a bounded run of calls"
dns_steady
stack_test load 25 4000 > "$tmp/load.log" 2>&1 &
load_pid=$!
sleep 6
podman stop -t 10 "${replicas[1]}" >/dev/null
echo "stopped ${replicas[1]} at $(( $(date +%s) - t0 )) s"
sleep 4
podman start "${replicas[1]}" >/dev/null
echo "started ${replicas[1]} at $(( $(date +%s) - t0 )) s"
load_status=0
wait "$load_pid" || load_status=$?
cat "$tmp/load.log"
[[ "$load_status" == 0 ]] || { cp "$tmp/load.log" "$tmp/failed_step.log"
                               fail "the bounded run of calls had failures"; }

step "compose suite: ${replicas[1]} is counted again"
dns_steady
stack_test back

step "compose: down"
stop_dns_monitor || true
podman rm -f -t 2 "$runner" >/dev/null 2>&1
"${compose[@]}" down -t 10 >/dev/null 2>&1
compose_up=0

step "passed"
