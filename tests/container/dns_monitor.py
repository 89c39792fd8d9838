# SPDX-License-Identifier: Apache-2.0
"""Watches the compose network's DNS server (podman's aardvark-dns, at the network's
gateway address) during the container test and logs every outage: when it began and
ended, and what the kernel said of the DNS listener meanwhile. It changes nothing.

Why: after a container on the network started or stopped, the other containers often got
no answer from the gateway for 20-40 s. The cause (tests/container/dns_outage_repro.sh,
docs/deploy.md): the network is a Linux bridge whose MAC address was never set, so the
kernel gives it the lowest MAC of its ports, which changes as containers come and go;
every container's ARP entry for the gateway then names a MAC that no longer exists until
the entry is re-checked. The queries never reach aardvark-dns (its receive queue stays
empty; restarting it, which an earlier version of this script did, never helped).
tests/container/run.sh now sets the bridge's MAC once; this monitor shows that it holds.

Every INTERVAL seconds it sends one DNS query for NAME to the gateway from inside the
network namespace of a container of the test (PID), so the query is what a container
sends. MISSES probes in a row without an answer within INTERVAL make an outage. Only ever
talks to the gateway of the test's own network.

    python3 dns_monitor.py --pid PID --server GATEWAY --name server.dns.podman --log FILE \
        [--bridge IFNAME]
    python3 dns_monitor.py --pid PID --server GATEWAY --name NAME --once --interval 2
        one probe: exit 0 when answered within INTERVAL seconds, 1 when not
    python3 dns_monitor.py --pid PID --server GATEWAY --name NAME --steady 4 --max-seconds 60
        probes every INTERVAL until 4 in a row were answered (exit 0, prints how long it
        took) or MAX_SECONDS passed (exit 1)
"""

import argparse
import ctypes
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import time

CLONE_NEWNET = 0x40000000
libc = ctypes.CDLL("libc.so.6", use_errno=True)
# Set by SIGTERM: the loop ends after the current probe.
stopping = False


def setns(fd):
    if libc.setns(fd, CLONE_NEWNET) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"setns: {os.strerror(err)}")


def query(container_ns, host_ns, server, name, timeout):
    """True when the server answers a query for `name` (any rcode) within `timeout`."""
    setns(container_ns)
    try:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    finally:
        setns(host_ns)
    with sock:
        sock.settimeout(timeout)
        tid = random.randint(0, 0xFFFF)
        message = struct.pack(">HHHHHH", tid, 0x0100, 1, 0, 0, 0)
        for label in name.split("."):
            message += bytes([len(label)]) + label.encode()
        message += b"\0" + struct.pack(">HH", 1, 1)
        sock.sendto(message, (server, 53))
        end = time.monotonic() + timeout
        while True:
            try:
                data, _ = sock.recvfrom(4096)
            except (socket.timeout, OSError):
                return False
            if len(data) >= 2 and struct.unpack(">H", data[:2])[0] == tid:
                return True
            if time.monotonic() >= end:
                return False


def aardvark_states():
    """'PID:STATE' of every aardvark-dns process (STATE as in /proc/PID/stat)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/comm") as f:
                if f.read().strip() != "aardvark-dns":
                    continue
            with open(f"/proc/{entry}/stat") as f:
                found.append(f"{entry}:{f.read().rsplit(')', 1)[1].split()[0]}")
        except OSError:
            continue
    return found


def listener_state(server, bridge):
    """What the kernel says of the DNS listener, for the log: the UDP sockets bound to
    SERVER:53 with their receive queue (a queue that grows while nothing answers means
    the process stopped reading; an empty one, that the queries do not arrive), the
    state of each aardvark-dns process, and the bridge's MAC address."""
    try:
        out = subprocess.run(["ss", "-H", "-uanp", "sport", "=", ":53"], capture_output=True,
                             text=True, timeout=5, check=False).stdout
    except (OSError, subprocess.SubprocessError) as e:
        out = f"ss failed: {e}"
    sockets = [" ".join(line.split()[:5]) for line in out.splitlines() if f"{server}:53" in line]
    mac = "?"
    if bridge:
        try:
            with open(f"/sys/class/net/{bridge}/address") as f:
                mac = f.read().strip()
        except OSError:
            pass
    return (f"udp sockets [{'; '.join(sockets) or 'none'}], "
            f"aardvark-dns [{' '.join(aardvark_states())}], bridge {bridge or '?'} MAC {mac}")


def wait_steady(answered, in_a_row, interval, max_seconds):
    """0 once `in_a_row` probes in a row were answered, 1 after `max_seconds` without."""
    start = time.monotonic()
    streak, probes = 0, 0
    while streak < in_a_row:
        if time.monotonic() - start > max_seconds:
            print(f"DNS: not {in_a_row} answers in a row within {max_seconds:.0f} s "
                  f"({probes} probes)")
            return 1
        began = time.monotonic()
        probes += 1
        streak = streak + 1 if answered() else 0
        if streak < in_a_row:
            time.sleep(max(0.0, interval - (time.monotonic() - began)))
    waited = time.monotonic() - start
    if probes > in_a_row:  # quiet when the first probes were all answered
        print(f"DNS: steady after {waited:.1f} s ({probes} probes)")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pid", type=int, required=True)
    parser.add_argument("--server", required=True)
    parser.add_argument("--name", required=True)
    parser.add_argument("--log")
    parser.add_argument("--bridge", help="the network's bridge interface, for the log")
    parser.add_argument("--once", action="store_true")
    parser.add_argument("--steady", type=int, default=0)
    parser.add_argument("--interval", type=float, default=0.5)
    parser.add_argument("--misses", type=int, default=3)
    parser.add_argument("--max-seconds", type=float, default=3600)
    args = parser.parse_args()
    if not args.once and not args.steady and not args.log:
        parser.error("--log is required unless --once or --steady")

    def log(text):
        with open(args.log, "a") as f:
            f.write(f"{time.strftime('%H:%M:%S')} {text}\n")

    host_ns = os.open("/proc/self/ns/net", os.O_RDONLY)
    container_ns = os.open(f"/proc/{args.pid}/ns/net", os.O_RDONLY)
    if args.once:
        sys.exit(0 if query(container_ns, host_ns, args.server, args.name,
                            args.interval) else 1)

    if args.steady:
        sys.exit(wait_steady(lambda: query(container_ns, host_ns, args.server, args.name,
                                           args.interval),
                             args.steady, args.interval, args.max_seconds))

    def on_sigterm(*_):
        global stopping
        stopping = True
    signal.signal(signal.SIGTERM, on_sigterm)
    log(f"watching {args.server}:53 for {args.name} from the netns of pid {args.pid}")
    misses, queries, outages, longest = 0, 0, 0, 0.0
    first_miss = 0.0
    deadline = time.monotonic() + args.max_seconds  # bounded, even if never stopped
    try:
        while time.monotonic() < deadline and not stopping:
            started = time.monotonic()
            queries += 1
            if query(container_ns, host_ns, args.server, args.name, args.interval):
                if misses >= args.misses:
                    length = time.monotonic() - first_miss
                    longest = max(longest, length)
                    log(f"answered again after {length:.1f} s without ({misses} probes)")
                misses = 0
            else:
                misses += 1
                if misses == 1:
                    first_miss = started
                if misses == args.misses:
                    outages += 1
                    log(f"no answer to {misses} probes in a row: "
                        f"{listener_state(args.server, args.bridge)}")
            time.sleep(max(0.0, args.interval - (time.monotonic() - started)))
    finally:
        if misses >= args.misses:
            log(f"still no answer at the end, for {time.monotonic() - first_miss:.1f} s")
        log(f"stopped after {queries} queries: {outages} outages, longest {longest:.1f} s")


if __name__ == "__main__":
    main()
