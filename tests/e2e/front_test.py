# SPDX-License-Identifier: Apache-2.0
"""The hardened front (deploy/lb/haproxy.cfg) against the HTTP/2 attacks Debian 12's
grpc 1.51.1 cannot defend (issue 17: D6 rapid reset, D7 CONTINUATION flood, D9 incomplete
4 MiB messages), with the real evasion-server and Debian's /usr/sbin/haproxy on loopback.

The front's configuration is the shipped file rendered by deploy/lb/render.py (only the
listen addresses and the backend change), so this tests the limits that ship. For each
attack: a fresh server, HAProxy in front, the attack from 127.0.0.2 through the front while
gRPC health (its own connection) and a well-behaved InterceptTime client (another one) run
from 127.0.0.1, and the bounds asserted: server RSS growth, health p99, the client's
errors, the front's own RSS, and the attack's connections closed by the front in time.
The front's HTTP port must still answer, and close a slow header at its 10 s timeout.
Then the same attack against the bare server (a fresh one), measured and printed, not
asserted (it is the comparison docs/security.md quotes). The server is killed if its RSS
passes 2 GB. Also: the committed Kubernetes ConfigMap is what render.py prints.
Run with /usr/bin/python3; EVASION_SERVER and EVASION_PROTO_DIR as in harness.py.
EVASION_FRONT_ONLY=d6,d7,d9 runs a subset; EVASION_FRONT_SKIP_BARE=1 skips the bare runs;
EVASION_FRONT_CONFIG=FILE fronts with another haproxy.cfg (to measure a variant);
EVASION_FRONT_D9_SOURCES=N runs D9 from N addresses at once (measuring; the asserted
bound is for one).
"""

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "deploy", "lb"))

import h2_attacks  # noqa: E402
import harness  # noqa: E402
import render  # noqa: E402

HAPROXY = os.environ.get("EVASION_HAPROXY", "/usr/sbin/haproxy")
KILL_RSS_MB = 2048
ATTACKER = "127.0.0.2"   # a source of its own: the per-source limits see it apart

# The bounds asserted through the front (measured values in docs/security.md).
MAX_SERVER_RSS_GROWTH_MB = {"d6": 100, "d7": 50, "d9": 400}
MAX_FRONT_RSS_MB = 200
# Measured through the front: 6-300 ms (740 ms once) on a 2-core machine shared with builds
# (load 8-14), while the bare server's probes time out at 5 s. The bound leaves room for
# that load; a probe that fails at all fails the test.
MAX_HEALTH_P99_MS = 1000
MAX_CLIENT_ERRORS = 0
MAX_CLOSE_SECONDS = {"d6": 3.0, "d7": 2.0}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Front:
    """Debian's haproxy with the shipped limits, in front of one server on loopback."""

    def __init__(self, server):
        self.grpc_port, self.http_port = free_port(), free_port()
        with open(os.environ.get("EVASION_FRONT_CONFIG", render.SHIPPED)) as f:
            cfg = render.render(f.read(), f"127.0.0.1:{self.grpc_port}",
                                f"127.0.0.1:{self.http_port}",
                                f"127.0.0.1:{server.grpc_port}", f"127.0.0.1:{server.http_port}")
        self.dir = tempfile.mkdtemp(prefix="evasion-front-")
        self.cfg_path = os.path.join(self.dir, "haproxy.cfg")
        with open(self.cfg_path, "w") as f:
            f.write(cfg)
        self.log_path = os.path.join(self.dir, "haproxy.log")

    def __enter__(self):
        subprocess.run([HAPROXY, "-c", "-q", "-dW", "-f", self.cfg_path], check=True)
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen([HAPROXY, "-db", "-f", self.cfg_path],
                                     stdout=self.log, stderr=subprocess.STDOUT)
        end = time.time() + 10
        while time.time() < end:
            try:
                socket.create_connection(("127.0.0.1", self.grpc_port), timeout=1).close()
                socket.create_connection(("127.0.0.1", self.http_port), timeout=1).close()
                break
            except OSError:
                if self.proc.poll() is not None:
                    raise RuntimeError("haproxy exited:\n" + open(self.log_path).read())
                time.sleep(0.05)
        # The backend's health check must have passed before the first call.
        time.sleep(1.2)
        return self

    def __exit__(self, *exc):
        harness.stop_process(self.proc, signal.SIGUSR1, 5)  # soft stop
        self.log.close()
        return False


def attack(name, host, port, source, seconds):
    if name == "d6":
        return h2_attacks.rapid_reset(host, port, connections=4, seconds=seconds, source=source)
    if name == "d7":
        return h2_attacks.continuation_flood(host, port, connections=2, seconds=seconds,
                                             max_bytes=512 << 20, source=source)
    if name == "d9":
        sources = int(os.environ.get("EVASION_FRONT_D9_SOURCES", "1"))
        if sources == 1:
            return h2_attacks.incomplete_messages(host, port, connections=4, streams=120,
                                                  seconds=seconds, max_bytes=1200 << 20,
                                                  source=source)
        # Measuring mode: the same attack from several addresses at once (127.0.0.2...).
        import threading
        results = [None] * sources

        def one(i):
            results[i] = h2_attacks.incomplete_messages(
                host, port, connections=4, streams=120, seconds=seconds,
                max_bytes=(1200 << 20) // sources, source=f"127.0.0.{2 + i}")
        threads = [threading.Thread(target=one, args=(i,)) for i in range(sources)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        total = results[0]
        for r in results[1:]:
            for k in ("connections", "refused", "streams", "bytes_sent", "goaway",
                      "rst_received", "closed", "stalled"):
                setattr(total, k, getattr(total, k) + getattr(r, k))
            total.close_seconds += r.close_seconds
            total.open_at_end += r.open_at_end
            total.errors += r.errors
        total.name += f" from {sources} sources"
        return total
    raise ValueError(name)


# Seconds per attack: through the front (asserted), against the bare server (measured).
FRONT_SECONDS = {"d6": 5.0, "d7": 3.0, "d9": 5.0}
BARE_SECONDS = {"d6": 4.0, "d7": 3.0, "d9": 4.0}


def settle(seconds=0.5):
    time.sleep(seconds)


def run_one(stubs, name, through_front):
    t0 = time.monotonic()
    # A short drain: nothing is in flight once the attack has stopped.
    with harness.Server("--drain-seconds", "0.5") as server:
        pid = server.proc.pid
        if through_front:
            with Front(server) as front:
                target = f"127.0.0.1:{front.grpc_port}"
                with h2_attacks.Measure(stubs, target, [pid, front.proc.pid], kill_pid=pid,
                                        kill_rss_mb=KILL_RSS_MB) as m:
                    settle()
                    result = attack(name, "127.0.0.1", front.grpc_port, ATTACKER, FRONT_SECONDS[name])
                    settle()
                # The HTTP frontend still serves (its limits are the shipped ones too).
                status, body, _ = harness.http(
                    "POST", f"http://127.0.0.1:{front.http_port}/v1/intercept-time",
                    '{"pursuer": {"x": 0, "y": 0}, "evaders": [{"x": 1, "y": 2}], "speeds": [0.5]}',
                    timeout=10)
                http_ok = status == 200 and "time" in body.lower()
                names = {pid: "server", front.proc.pid: "front"}
                front_rss = m.rss_max[front.proc.pid]
                front_alive = front.proc.poll() is None
        else:
            with h2_attacks.Measure(stubs, server.grpc_target(), [pid], kill_rss_mb=KILL_RSS_MB) as m:
                settle()
                result = attack(name, "127.0.0.1", server.grpc_port, ATTACKER, BARE_SECONDS[name])
                settle()
            names = {pid: "server"}
            front_rss, front_alive, http_ok = None, True, True
        alive = server.proc.poll() is None
        if not through_front:
            # A bare server after D6 may take tens of seconds to work off the backlog
            # before it exits on SIGTERM; its numbers are taken, so it is killed.
            server.proc.kill()
            server.proc.wait()
    where = "through the front" if through_front else "bare server"
    print(f"{name} {where}: {result.summary()}")
    print(f"{name} {where}: {m.summary(names)} ({time.monotonic() - t0:.1f} s in all)",
          flush=True)
    return result, m, pid, front_rss, alive, front_alive, http_ok


def check_front(name, result, m, pid, front_rss, alive, front_alive, http_ok, failures):
    def want(ok, what):
        if not ok:
            failures.append(f"{name} through the front: {what}")

    growth = m.rss_max[pid] - m.rss_start[pid]
    want(alive and not m.killed, "the server died or was killed")
    want(front_alive, "haproxy died")
    want(http_ok, "POST /v1/intercept-time through the front's HTTP port did not answer 200")
    want(growth < MAX_SERVER_RSS_GROWTH_MB[name],
         f"server RSS grew {growth:.0f} MB, bound {MAX_SERVER_RSS_GROWTH_MB[name]} MB")
    want(front_rss < MAX_FRONT_RSS_MB, f"haproxy RSS {front_rss:.0f} MB, bound {MAX_FRONT_RSS_MB} MB")
    p99 = m.health_p99_ms()
    want(not m.health_failures, f"health probes failed: {m.health_failures}")
    want(p99 is not None and p99 < MAX_HEALTH_P99_MS,
         f"health p99 {p99} ms, bound {MAX_HEALTH_P99_MS} ms")
    want(len(m.call_errors) <= MAX_CLIENT_ERRORS and m.calls_ok >= 10,
         f"well-behaved client: {m.calls_ok} ok, errors {m.call_errors}")
    want(result.streams > 0 and result.bytes_sent > 0, "the attack sent nothing")
    if name in MAX_CLOSE_SECONDS:
        # Every attack connection closed by the front within the bound: those still open
        # when the attack stopped count with their age then (they were not closed yet).
        ages = result.close_seconds + result.open_at_end
        slowest = max(ages) if ages else None
        want(result.connections > 0 and slowest is not None and slowest < MAX_CLOSE_SECONDS[name],
             f"attack connections: {result.closed} of {result.connections} closed by the front, "
             f"{len(result.open_at_end)} still open; slowest {slowest} s, bound "
             f"{MAX_CLOSE_SECONDS[name]} s")


def check_http_slow_header(failures):
    """The HTTP frontend's `timeout http-request 10s`: a header sent one line a second is
    answered 408 and closed at 10 s (the bare server's --http-header-timeout-ms is its own
    business: issue 17, D3)."""
    with harness.Server("--drain-seconds", "0.5") as server, Front(server) as front:
        c = socket.create_connection(("127.0.0.1", front.http_port), timeout=5)
        start = time.monotonic()
        c.sendall(b"GET /healthz HTTP/1.1\r\nHost: front-test\r\n")
        answer = b""
        c.settimeout(1.0)
        while time.monotonic() - start < 20 and not answer:
            try:
                c.sendall(b"X-Slow: 1\r\n")
                answer = c.recv(200) or b"(closed)"
            except socket.timeout:
                pass
            except OSError as e:
                answer = f"({type(e).__name__})".encode()
        took = time.monotonic() - start
        c.close()
    print(f"http slow header through the front: {answer[:30]!r} after {took:.1f} s")
    if not (answer.startswith(b"HTTP/1.1 408") and 9.0 <= took <= 12.0):
        failures.append(f"http slow header through the front: {answer[:30]!r} after {took:.1f} s, "
                        "want 408 at 10 s")


def check_k8s_configmap(failures):
    with open(render.SHIPPED) as f:
        want = render.k8s_configmap(f.read())
    path = os.path.join(REPO, "deploy", "k8s", "front-configmap.yaml")
    with open(path) as f:
        have = f.read()
    if have != want:
        failures.append("deploy/k8s/front-configmap.yaml differs from deploy/lb/haproxy.cfg: "
                        "run python3 deploy/lb/render.py k8s > deploy/k8s/front-configmap.yaml")
    else:
        print("ok  deploy/k8s/front-configmap.yaml is deploy/lb/haproxy.cfg rendered")


def main():
    started = time.monotonic()
    stubs = harness.load_stubs()
    only = os.environ.get("EVASION_FRONT_ONLY", "d6,d7,d9").split(",")
    failures = []
    check_k8s_configmap(failures)
    for name in only:
        check_front(name, *run_one(stubs, name, True), failures)
    check_http_slow_header(failures)
    if os.environ.get("EVASION_FRONT_SKIP_BARE") != "1":
        for name in only:
            run_one(stubs, name, False)
    print(f"front_test: {time.monotonic() - started:.1f} s")
    if failures:
        for f in failures:
            print("FAIL", f)
        sys.exit(1)
    print("PASS")


if __name__ == "__main__":
    main()
