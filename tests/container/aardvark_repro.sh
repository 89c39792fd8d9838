#!/usr/bin/env bash
# Reproduces the podman DNS fault that tests/container/dns_watchdog.py works around:
# Debian 12's aardvark-dns 1.4.0 often stops answering after the SIGHUP podman sends it
# when a container starts, if queries are in flight at that moment. Not part of CI.
#
#   tests/container/aardvark_repro.sh [ROUNDS] [--watchdog]
#
# One network, three containers under the alias `server`, one container querying it in a
# loop (as HAProxy and Prometheus do in deploy/compose.yaml). Each round stops and starts
# one of the three, waits 3 s and sends one query for server.dns.podman from another
# container's network namespace; it prints how many rounds got no answer within 2 s.
# With --watchdog, dns_watchdog.py runs meanwhile. Needs root and podman; everything it
# starts is removed on exit. Traffic goes only to the gateway of the network it made.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CONTAINERS_CONF="$root/deploy/containers.conf"
rounds="${1:-20}"
watchdog=0
[[ "${2:-}" == --watchdog ]] && watchdog=1
img=docker.io/library/debian:bookworm-slim
net="aardvarkrepro$$"
tmp="$(mktemp -d)"
names=(ar_s1_$$ ar_s2_$$ ar_s3_$$ ar_probe_$$)
cleanup() {
  set +e
  [[ -n "${wd_pid:-}" ]] && kill "$wd_pid" 2>/dev/null && wait "$wd_pid" 2>/dev/null
  [[ -f "$tmp/watchdog.log" ]] && cat "$tmp/watchdog.log"
  podman rm -f -t 0 "${names[@]}" >/dev/null 2>&1
  podman network rm -f "$net" >/dev/null 2>&1
  rm -rf "$tmp"
}
trap cleanup EXIT
podman network create "$net" >/dev/null
for c in "${names[@]:0:3}"; do
  podman run -d --name "$c" --network "$net" --network-alias server "$img" sleep 900 >/dev/null
done
podman run -d --name "${names[3]}" --network "$net" "$img" bash -c \
  'while true; do timeout 2 getent hosts server >/dev/null; sleep 0.05; done' >/dev/null
gateway="$(podman network inspect "$net" --format '{{(index .Subnets 0).Gateway}}')"
pid="$(podman inspect -f '{{.State.Pid}}' "${names[0]}")"
if [[ "$watchdog" == 1 ]]; then
  python3 "$root/tests/container/dns_watchdog.py" --pid "$pid" --server "$gateway" \
    --name server.dns.podman --log "$tmp/watchdog.log" &
  wd_pid=$!
fi
silent=0
for round in $(seq 1 "$rounds"); do
  podman stop -t 0 "${names[1]}" >/dev/null 2>&1
  podman start "${names[1]}" >/dev/null
  sleep 3
  if ! python3 "$root/tests/container/dns_watchdog.py" --pid "$pid" --server "$gateway" \
      --name server.dns.podman --once --interval 2; then
    silent=$((silent + 1))
  fi
done
echo "aardvark-dns silent 3 s after $silent of $rounds container restarts (watchdog: $watchdog)"
