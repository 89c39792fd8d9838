"""Keeps the compose network's DNS server (podman's aardvark-dns) answering during the
container test, and logs every time it had to step in.

Why: Debian 12's aardvark-dns 1.4.0 tears its listener down and sets it up again on every
SIGHUP (containers/aardvark-dns#389), and podman sends it one whenever a container on any
network starts or stops. When that SIGHUP arrives while queries are in flight, it often
stops answering altogether until some later SIGHUP happens to bring it back
(tests/container/aardvark_repro.sh: with one container querying in a loop, 14 of 20
restarts of another container left it silent; docs/deploy.md). HAProxy, Prometheus and the
gRPC clients of deploy/compose.yaml query it all the time and the suite starts and stops
containers, so a silent resolver fails the suite sooner or later (one CI run: silent for
over 30 s from the start of the suite, longer than HAProxy then held its last answer).

What it does: every INTERVAL seconds it sends one DNS query for NAME to the network's
gateway (where aardvark-dns listens) from inside the network namespace of a container of
the test (PID), so the query is what a container sends. After MISSES queries in a row got
no answer within INTERVAL, it stops that aardvark-dns process and starts it again with the
same command line (podman would start the same one; a fresh process serves until the
next bad SIGHUP). Only ever talks to the gateway of the test's own network.

    python3 dns_watchdog.py --pid PID --server GATEWAY --name server.dns.podman --log FILE
    python3 dns_watchdog.py --pid PID --server GATEWAY --name NAME --once --interval 2
        one probe: exit 0 when answered within INTERVAL seconds, 1 when not
    python3 dns_watchdog.py --pid PID --server GATEWAY --name NAME --steady 4 --max-seconds 60
        probes every INTERVAL until 4 in a row were answered (exit 0, prints how long it
        took) or MAX_SECONDS passed (exit 1); restarts nothing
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
# Set by SIGTERM: the loop ends after the current probe, and a restart under way is
# finished first (never left with aardvark-dns stopped and not started again).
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


def aardvark_processes():
    """(pid, argv) of every running aardvark-dns."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/comm") as f:
                if f.read().strip() != "aardvark-dns":
                    continue
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                argv = [a.decode() for a in f.read().split(b"\0") if a]
            with open(f"/proc/{entry}/stat") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if argv and state != "Z":
            found.append((int(entry), argv))
    return found


def restart(log, answered):
    """Stops the running aardvark-dns and starts it again; `answered()` is one probe."""
    processes = aardvark_processes()
    if not processes:
        log("no aardvark-dns process to restart")
        return
    pid, argv = processes[0]
    started = time.monotonic()
    os.kill(pid, signal.SIGTERM)
    end = time.monotonic() + 3
    while time.monotonic() < end and any(p == pid for p, _ in aardvark_processes()):
        time.sleep(0.02)
    how = "SIGTERM"
    if any(p == pid for p, _ in aardvark_processes()):
        os.kill(pid, signal.SIGKILL)
        how = "SIGKILL"
        time.sleep(0.2)
    stopped = time.monotonic()
    # Detached (setsid -f): it outlives this watchdog, as the one podman starts does, and
    # podman's next SIGHUP or network teardown finds it through its pid file.
    subprocess.run(["setsid", "-f", *argv], stdin=subprocess.DEVNULL,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    first = None
    for _ in range(10):
        if stopping:
            break
        if answered():
            first = time.monotonic()
            break
    new = [p for p, _ in aardvark_processes()]
    log(f"restarted aardvark-dns: pid {pid} stopped by {how} in {stopped - started:.2f} s, "
        f"now pid {new}; " +
        (f"answered {first - stopped:.2f} s after the start" if first else "no answer yet") +
        f" ({' '.join(argv)})")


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
    misses, queries, restarts = 0, 0, 0
    deadline = time.monotonic() + args.max_seconds  # bounded, even if never stopped
    try:
        while time.monotonic() < deadline and not stopping:
            started = time.monotonic()
            queries += 1
            if query(container_ns, host_ns, args.server, args.name, args.interval):
                misses = 0
            else:
                misses += 1
                if misses == args.misses:
                    log(f"no answer to {misses} queries in a row")
                    restart(log, lambda: query(container_ns, host_ns, args.server,
                                               args.name, args.interval))
                    restarts += 1
                    misses = 0
            time.sleep(max(0.0, args.interval - (time.monotonic() - started)))
    finally:
        log(f"stopped after {queries} queries, {restarts} restarts")


if __name__ == "__main__":
    main()
