#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Reproduces the podman DNS fault of docs/deploy.md ("Limits found on the way"): after a
# container on the network starts or stops, the other containers often get no answer from
# the network's DNS server (aardvark-dns, at the bridge's gateway address) for tens of
# seconds. Not part of CI.
#
#   tests/container/dns_outage_repro.sh [ROUNDS] [--pin-mac]
#
# One network, three containers under the alias `server`, one container querying it in a
# loop (as HAProxy and Prometheus do in deploy/compose.yaml). Each round stops and starts
# one of the three, waits 3 s and sends one query for server.dns.podman from another
# container's network namespace; it prints, per round, whether the query got an answer
# within 2 s and whether the bridge's MAC address changed, then how many rounds were silent.
# The cause it shows: a Linux bridge whose MAC address was never set takes the lowest MAC
# of its ports, so it changes as containers come and go, and the containers' ARP entries
# for the gateway point at a MAC that no longer exists until they expire. --pin-mac sets
# the bridge's MAC once (tests/container/run.sh does the same): no round is silent.
# Needs root and podman; everything it starts is removed on exit. Traffic goes only to
# the gateway of the network it made.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export CONTAINERS_CONF="$root/deploy/containers.conf"
rounds="${1:-20}"
pin_mac=0
for arg in "${@:2}"; do
  case "$arg" in
    --pin-mac) pin_mac=1 ;;
    *) echo "usage: $0 [ROUNDS] [--pin-mac]" >&2; exit 2 ;;
  esac
done
img=docker.io/library/debian:bookworm-slim
net="dnsrepro$$"
names=(dr_s1_$$ dr_s2_$$ dr_s3_$$ dr_probe_$$)
cleanup() {
  set +e
  podman rm -f -t 0 "${names[@]}" >/dev/null 2>&1
  podman network rm -f "$net" >/dev/null 2>&1
}
trap cleanup EXIT
podman network create "$net" >/dev/null
bridge="$(podman network inspect "$net" --format '{{.NetworkInterface}}')"
for c in "${names[@]:0:3}"; do
  podman run -d --name "$c" --network "$net" --network-alias server "$img" sleep 900 >/dev/null
  if [[ "$pin_mac" == 1 && "$c" == "${names[0]}" ]]; then
    # The bridge exists once its first container is attached; nothing has asked for the
    # gateway's MAC yet.
    ip link set dev "$bridge" address "$(cat "/sys/class/net/$bridge/address")"
  fi
done
podman run -d --name "${names[3]}" --network "$net" "$img" bash -c \
  'while true; do timeout 2 getent hosts server >/dev/null; sleep 0.05; done' >/dev/null
gateway="$(podman network inspect "$net" --format '{{(index .Subnets 0).Gateway}}')"
pid="$(podman inspect -f '{{.State.Pid}}' "${names[0]}")"
silent=0 changed=0 silent_changed=0
for round in $(seq 1 "$rounds"); do
  before="$(cat "/sys/class/net/$bridge/address")"
  podman stop -t 0 "${names[1]}" >/dev/null 2>&1
  podman start "${names[1]}" >/dev/null
  sleep 3
  after="$(cat "/sys/class/net/$bridge/address")"
  mac="bridge MAC kept"
  [[ "$before" != "$after" ]] && { mac="bridge MAC $before -> $after"; changed=$((changed + 1)); }
  answer=answered
  if ! python3 "$root/tests/container/dns_monitor.py" --pid "$pid" --server "$gateway" \
      --name server.dns.podman --once --interval 2; then
    answer=SILENT
    silent=$((silent + 1))
    [[ "$before" != "$after" ]] && silent_changed=$((silent_changed + 1))
  fi
  echo "round $round: $answer, $mac"
done
echo "DNS silent 3 s after $silent of $rounds container restarts ($silent_changed of them" \
  "right after a change of the bridge's MAC; $changed changes in all); bridge MAC set: $pin_mac"
