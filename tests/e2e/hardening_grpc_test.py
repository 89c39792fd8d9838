#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Attacks on the gRPC front and the compute queue (issue 17, rows D8, D10, D11, D12, L3)
against the real evasion-server binary, each bounded in count and time, each asserting the
bound that now holds: the server's RSS growth (VmHWM from /proc/PID/status), its CPU time
(/proc/PID/stat), the status code and the message naming the flag, and for D12 that the
listener self-check turns /healthz and gRPC health to not serving. Clients: grpcio,
python3-h2 over raw sockets where grpcio cannot send the frame (a pre-compressed message,
a grpc-timeout of 2600000H). A watchdog kills the server if its RSS passes RSS_KILL."""

import gzip
import json
import os
import resource
import socket
import struct
import subprocess
import sys
import threading
import time
import unittest
import zlib

import grpc
import h2.config
import h2.connection
import h2.events

import harness
from proc_util import cpu_seconds, rss_and_hwm
from rss_guard import RssGuard

pb, pb_grpc, health_pb, health_grpc = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "health_pb2", "health_pb2_grpc")

MIB = 1 << 20
RSS_KILL = 3 << 30  # the watchdog's bound: no test here may take the server past 3 GiB


class Watchdog(RssGuard):
    """rss_guard's RssGuard at RSS_KILL (sampled every 50 ms)."""

    def __init__(self, proc, limit=RSS_KILL):
        super().__init__(proc, limit)


class LimitedServer(harness.Server):
    """harness.Server with RLIMIT_NOFILE set (soft and hard) before exec."""

    def __init__(self, nofile, *extra_args):
        super().__init__(*extra_args)
        self.nofile = nofile

    def __enter__(self):
        real_popen = subprocess.Popen
        limit = self.nofile

        def popen(*a, **kw):
            kw["preexec_fn"] = lambda: resource.setrlimit(resource.RLIMIT_NOFILE,
                                                          (limit, limit))
            return real_popen(*a, **kw)

        subprocess.Popen = popen
        try:
            return super().__enter__()
        finally:
            subprocess.Popen = real_popen


class HealthProber:
    """grpc.health.v1 Check every 50 ms on a connection of its own, while an attack runs;
    p99() is the 99th percentile latency in seconds (a failed or timed-out probe counts
    as its 5 s timeout)."""

    def __init__(self, target):
        self.channel = grpc.insecure_channel(target)
        self.stub = health_grpc.HealthStub(self.channel)
        self.latencies, self.failures = [], 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            start = time.monotonic()
            try:
                self.stub.Check(health_pb.HealthCheckRequest(), timeout=5)
                self.latencies.append(time.monotonic() - start)
            except grpc.RpcError:
                self.failures += 1
                self.latencies.append(5.0)
            self._stop.wait(0.05)

    def __enter__(self):
        self.stub.Check(health_pb.HealthCheckRequest(), timeout=5)  # connected first
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.channel.close()
        return False

    def p99(self):
        ordered = sorted(self.latencies)
        return ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))] if ordered else 0.0


def grpc_frame(payload, compressed=False):
    return bytes([1 if compressed else 0]) + len(payload).to_bytes(4, "big") + payload


def h2_call(port, method, message, extra_headers=(), timeout=20.0):
    """One unary call over python3-h2: `message` is the whole gRPC-framed body (sent as
    flow control allows). Returns (grpc-status, grpc-message, seconds) of the answer;
    stops sending once the server has answered or reset the stream."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    sock.settimeout(0.2)
    conn = h2.connection.H2Connection(h2.config.H2Configuration(client_side=True))
    conn.initiate_connection()
    sid = conn.get_next_available_stream_id()
    headers = [(":method", "POST"), (":scheme", "http"), (":authority", f"127.0.0.1:{port}"),
               (":path", f"/evasion.v1.EvasionService/{method}"),
               ("content-type", "application/grpc"), ("te", "trailers")] + list(extra_headers)
    conn.send_headers(sid, headers)
    sock.sendall(conn.data_to_send())
    start = time.monotonic()
    sent, answer, done = 0, {}, False
    try:
        while not done and time.monotonic() - start < timeout:
            while sent < len(message):
                window = min(conn.local_flow_control_window(sid), conn.max_outbound_frame_size)
                if window <= 0:
                    break
                chunk = message[sent:sent + window]
                sent += len(chunk)
                conn.send_data(sid, chunk, end_stream=sent == len(message))
            if len(message) == 0 and sent == 0:
                conn.end_stream(sid)
                sent = -1
            out = conn.data_to_send()
            if out:
                sock.sendall(out)
            try:
                data = sock.recv(65536)
            except socket.timeout:
                continue
            if not data:
                break
            for ev in conn.receive_data(data):
                if isinstance(ev, (h2.events.ResponseReceived, h2.events.TrailersReceived)):
                    for k, v in ev.headers:
                        answer[k.decode() if isinstance(k, bytes) else k] = (
                            v.decode() if isinstance(v, bytes) else v)
                    if "grpc-status" in answer:
                        done = True
                elif isinstance(ev, h2.events.DataReceived):
                    conn.acknowledge_received_data(ev.flow_controlled_length, sid)
                elif isinstance(ev, h2.events.StreamReset) and ev.stream_id == sid:
                    done = True
                elif isinstance(ev, h2.events.StreamEnded) and ev.stream_id == sid:
                    done = True
            out = conn.data_to_send()
            if out:
                sock.sendall(out)
    except (BrokenPipeError, ConnectionResetError, h2.exceptions.StreamClosedError):
        pass
    finally:
        elapsed = time.monotonic() - start
        sock.close()
    status = answer.get("grpc-status")
    return (None if status is None else int(status)), answer.get("grpc-message", ""), elapsed


def gzip_bomb(inflated_bytes):
    """A valid gzip member of `inflated_bytes` zero bytes (about 1/1000 of it). Made fast:
    after a full flush the deflate of a 1 MiB block of zeros is the same bytes each time,
    so one block is compressed and repeated, and the trailer (CRC-32, size) written here."""
    n = inflated_bytes // MIB
    block = bytes(MIB)
    c = zlib.compressobj(9, zlib.DEFLATED, 31)
    first = c.compress(block) + c.flush(zlib.Z_FULL_FLUSH)
    repeat = c.compress(block) + c.flush(zlib.Z_FULL_FLUSH)
    final = c.flush()[:-8]  # the last (empty) block, without zlib's trailer
    crc = 0
    for _ in range(n):
        crc = zlib.crc32(block, crc)
    return first + repeat * (n - 1) + final + struct.pack("<II", crc, (n * MIB) & 0xFFFFFFFF)


def long_tour():
    """A CaptureTour of 5,000 points with max_passes 100: well over 10 s of work."""
    import random
    rnd = random.Random(3)
    n = 5000
    return pb.CaptureTourRequest(
        pursuer=pb.Point(x=0, y=0),
        evaders=[pb.Point(x=rnd.uniform(-100, 100), y=rnd.uniform(-100, 100))
                 for _ in range(n)],
        fast=[rnd.random() < 0.5 for _ in range(n)], u_min=0.2, u_max=0.6, max_passes=100,
        include_intercepts=False)


def small_strategy():
    return pb.ComputeStrategyRequest(pursuer=pb.Point(x=0, y=0),
                                     evaders=[pb.Point(x=1, y=2), pb.Point(x=-3, y=1)],
                                     u_min=0.2, u_max=0.6)


def occupy(stub, workers, timeout):
    """Starts `workers` long calls on other threads; returns their futures."""
    futures = [stub.CaptureTour.future(long_tour(), timeout=timeout)
               for _ in range(workers)]
    return futures


def health_check(channel, timeout=5.0):
    return health_grpc.HealthStub(channel).Check(health_pb.HealthCheckRequest(),
                                                 timeout=timeout).status


def http2_settings_within(port, timeout):
    """True when the port answers the HTTP/2 client preface with SETTINGS in time."""
    try:
        s = socket.create_connection(("127.0.0.1", port), timeout=timeout)
    except OSError:
        return False
    try:
        s.settimeout(timeout)
        s.sendall(b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0]))
        head = b""
        while len(head) < 9:
            chunk = s.recv(9 - len(head))
            if not chunk:
                return False
            head += chunk
        return head[3] == 4
    except OSError:
        return False
    finally:
        s.close()


class CompressionBomb(unittest.TestCase):
    """D8: a 1 GiB gzip bomb (about 1 MB on the wire) is refused before it is inflated."""

    def test_gzip_bomb_is_refused_before_inflation(self):
        self.assertEqual(gzip.decompress(gzip_bomb(4 * MIB)), bytes(4 * MIB))
        bomb = gzip_bomb(1 << 30)
        self.assertLess(len(bomb), 2 * MIB)
        with harness.Server() as server, Watchdog(server.proc) as dog:
            pid = server.proc.pid
            rss0, _ = rss_and_hwm(pid)
            cpu0 = cpu_seconds(pid)
            results = []
            with HealthProber(server.grpc_target()) as health:
                threads = [threading.Thread(target=lambda: results.append(h2_call(
                    server.grpc_port, "ComputeStrategy", grpc_frame(bomb, compressed=True),
                    [("grpc-encoding", "gzip")]))) for _ in range(3)]
                for t in threads:
                    t.start()
                for t in threads:
                    t.join(30)
                time.sleep(0.5)  # a few probes after the bombs too
            _, hwm = rss_and_hwm(pid)
            cpu = cpu_seconds(pid) - cpu0
            self.assertFalse(dog.killed)
            self.assertEqual(len(results), 3)
            for status, message, seconds in results:
                self.assertEqual(status, grpc.StatusCode.UNIMPLEMENTED.value[0], message)
                self.assertIn("gzip", message)
                self.assertLess(seconds, 5.0)
            # Before: +1,032 MB and 5.6 s of CPU for one bomb (issue 17).
            print(f"D8: 3 bombs of {len(bomb)} bytes: VmHWM {(hwm - rss0) / MIB:+.1f} MiB, "
                  f"server CPU {cpu:.3f} s, answers in "
                  f"{max(r[2] for r in results):.3f} s; health p99 {health.p99() * 1e3:.1f} ms "
                  f"({len(health.latencies)} probes, {health.failures} failed)",
                  file=sys.stderr)
            self.assertEqual(health.failures, 0)
            self.assertLess(health.p99(), 1.0)
            self.assertLess(hwm - rss0, 64 * MIB)
            self.assertLess(cpu, 1.0)
            with grpc.insecure_channel(server.grpc_target()) as ch:
                self.assertEqual(health_check(ch), health_pb.HealthCheckResponse.SERVING)

    def test_compression_is_accepted_with_the_flag(self):
        with harness.Server("--grpc-accept-compression") as server:
            with grpc.insecure_channel(server.grpc_target(),
                                       compression=grpc.Compression.Gzip) as ch:
                r = pb_grpc.EvasionServiceStub(ch).ComputeStrategy(small_strategy(), timeout=10)
                self.assertEqual(len(r.speeds), 2)
        with harness.Server() as server:
            with grpc.insecure_channel(server.grpc_target(),
                                       compression=grpc.Compression.Gzip) as ch:
                with self.assertRaises(grpc.RpcError) as e:
                    pb_grpc.EvasionServiceStub(ch).ComputeStrategy(small_strategy(), timeout=10)
                self.assertEqual(e.exception.code(), grpc.StatusCode.UNIMPLEMENTED)
                self.assertIn("gzip", e.exception.details())


class AdmissionBeforeTheQueue(unittest.TestCase):
    """D10: over-limit requests are refused when they arrive, not after they waited."""

    def test_junk_requests_are_refused_at_once_while_every_slot_is_busy(self):
        # 2,097,000 empty evaders (field 2, length 0 each): 4,194,000 bytes, under 4 MiB.
        junk = b"\x12\x00" * 2_097_000
        self.assertEqual(len(pb.ComputeStrategyRequest.FromString(junk).evaders), 2_097_000)
        with harness.Server("--workers", "1") as server, Watchdog(server.proc) as dog:
            pid = server.proc.pid
            with grpc.insecure_channel(server.grpc_target()) as ch:
                stub = pb_grpc.EvasionServiceStub(ch)
                raw = ch.unary_unary("/evasion.v1.EvasionService/ComputeStrategy")
                busy = occupy(stub, 1, timeout=60)
                time.sleep(0.3)
                rss0, _ = rss_and_hwm(pid)
                refused = []
                health = HealthProber(server.grpc_target()).__enter__()
                attack = time.monotonic()
                # 8 rounds of 2 at once. Queued, as before admission, 16 of them held
                # about 1.1 GB (each parses to ~70 MB of messages); every method now counts
                # the evaders on the wire first (api::AdmitWire), so none is parsed.
                for _ in range(8):
                    futures = [raw.future(junk, timeout=20) for _ in range(2)]
                    for f in futures:
                        start = time.monotonic()
                        with self.assertRaises(grpc.RpcError) as e:
                            f.result()
                        refused.append((e.exception, time.monotonic() - start))
                attack = time.monotonic() - attack
                health.__exit__()
                self.assertFalse(dog.killed, f"RSS passed {RSS_KILL >> 20} MiB")
                _, hwm = rss_and_hwm(pid)
                self.assertFalse(busy[0].done(), "the slot was not busy during the attack")
                for f in busy:
                    f.cancel()
            self.assertFalse(dog.killed)
            for e, _ in refused:
                self.assertEqual(e.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
                self.assertIn("evaders: 2097000 exceeds the limit of 100000", e.details())
            # Before: 44 queued took RSS 845 -> 5,121 MB (issue 17).
            print(f"D10: 16 junk requests while the slot was busy: VmHWM "
                  f"{(hwm - rss0) / MIB:+.0f} MiB, all refused in {attack:.2f} s, slowest "
                  f"{max(t for _, t in refused):.2f} s; health p99 {health.p99() * 1e3:.1f} ms "
                  f"({len(health.latencies)} probes, {health.failures} failed)",
                  file=sys.stderr)
            # Counted on the wire before any parse: measured +37 MiB and health p99 24 ms
            # (before every method took its bytes raw: +240-252 MiB, p99 1.7-3.3 s).
            self.assertLess(hwm - rss0, 128 * MIB)
            self.assertEqual(health.failures, 0)
            self.assertLess(health.p99(), 1.0)

    def test_junk_is_refused_from_its_bytes_where_the_method_parses_them(self):
        # InterceptTime takes its bytes raw: the evaders are counted on the wire
        # (api::AdmitWire) before any parse, so the junk costs neither memory nor CPU.
        junk = b"\x12\x00" * 2_097_000
        with harness.Server("--workers", "1") as server, Watchdog(server.proc) as dog:
            pid = server.proc.pid
            with grpc.insecure_channel(server.grpc_target()) as ch:
                raw = ch.unary_unary("/evasion.v1.EvasionService/InterceptTime")
                rss0, _ = rss_and_hwm(pid)
                cpu0 = cpu_seconds(pid)
                refused = []
                with HealthProber(server.grpc_target()) as health:
                    for _ in range(8):
                        futures = [raw.future(junk, timeout=20) for _ in range(2)]
                        for f in futures:
                            with self.assertRaises(grpc.RpcError) as e:
                                f.result()
                            refused.append(e.exception)
                    time.sleep(0.3)
                _, hwm = rss_and_hwm(pid)
                cpu = cpu_seconds(pid) - cpu0
            self.assertFalse(dog.killed)
            for e in refused:
                self.assertEqual(e.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
                self.assertIn("evaders: 2097000 exceeds the limit of 100000", e.details())
            print(f"D10 (InterceptTime, counted on the wire): 16 junk requests: VmHWM "
                  f"{(hwm - rss0) / MIB:+.0f} MiB, server CPU {cpu:.2f} s; health p99 "
                  f"{health.p99() * 1e3:.1f} ms ({len(health.latencies)} probes, "
                  f"{health.failures} failed)", file=sys.stderr)
            self.assertLess(hwm - rss0, 128 * MIB)
            self.assertEqual(health.failures, 0)
            self.assertLess(health.p99(), 1.0)

    def test_queue_is_bounded_in_bytes_naming_the_flag(self):
        # 8 MiB of waiting requests; each InterceptTime below is about 1.2 MB encoded.
        with harness.Server("--workers", "1", "--max-queued-bytes", str(8 * MIB)) as server:
            d = harness.strategy_request(40_000)
            big = pb.InterceptTimeRequest(
                pursuer=pb.Point(x=0, y=0),
                evaders=[pb.Point(x=e["x"], y=e["y"]) for e in d["evaders"]],
                speeds=[0.5] * 40_000, include_intercepts=False)
            size = big.ByteSize()
            self.assertGreater(size, MIB)
            fits = (8 * MIB) // size
            with grpc.insecure_channel(server.grpc_target()) as ch:
                stub = pb_grpc.EvasionServiceStub(ch)
                busy = occupy(stub, 1, timeout=20)
                time.sleep(0.3)
                waiting = [stub.InterceptTime.future(big, timeout=20) for _ in range(fits)]
                time.sleep(0.5)
                with self.assertRaises(grpc.RpcError) as e:
                    stub.InterceptTime(big, timeout=20)
                self.assertEqual(e.exception.code(), grpc.StatusCode.UNAVAILABLE)
                self.assertIn(f"--max-queued-bytes = {8 * MIB}", e.exception.details())
                # HTTP shares the queue: 503 + Retry-After naming the flag.
                body = json.dumps({"pursuer": {"x": 0, "y": 0}, "evaders": d["evaders"],
                                   "speeds": [0.5] * 40_000, "include_intercepts": False})
                status, text, headers = harness.http("POST", server.url("/v1/intercept-time"),
                                                     body, timeout=20)
                self.assertEqual(status, 503, text)
                self.assertIn("--max-queued-bytes", json.loads(text)["message"])
                self.assertIn("Retry-After", headers)
                for f in busy:
                    f.cancel()
                for f in waiting:  # they were admitted and run once the slot frees
                    self.assertEqual(len(f.result().intercepts), 0)


class TransportQuota(unittest.TestCase):
    """--grpc-memory-bytes at its smallest allowed value (16 MiB) still serves 2.8 MB
    requests, three at once on three connections."""

    def test_smallest_quota_serves_large_messages(self):
        with harness.Server("--grpc-memory-bytes", str(16 * MIB)) as server:
            self.assertIn(f'"grpc_memory_bytes":{16 * MIB}',
                          server.read_log().replace(" ", ""))
            d = harness.strategy_request(100_000)
            big = pb.InterceptTimeRequest(
                pursuer=pb.Point(x=0, y=0),
                evaders=[pb.Point(x=e["x"], y=e["y"]) for e in d["evaders"]],
                speeds=[0.5] * 100_000, include_intercepts=False)
            self.assertGreater(big.ByteSize(), 2 * MIB)
            channels = [grpc.insecure_channel(server.grpc_target(),
                                              options=[("grpc.use_local_subchannel_pool", 1)])
                        for _ in range(3)]
            try:
                futures = [pb_grpc.EvasionServiceStub(ch).InterceptTime.future(big, timeout=30)
                           for ch in channels]
                for f in futures:
                    self.assertGreater(f.result().total_time, 0)
            finally:
                for ch in channels:
                    ch.close()


class DefaultDeadline(unittest.TestCase):
    """D11: a gRPC call without a deadline gets --grpc-default-deadline-ms."""

    def test_call_without_deadline_ends_at_the_default(self):
        with harness.Server("--workers", "1", "--grpc-default-deadline-ms", "1000") as server:
            with grpc.insecure_channel(server.grpc_target()) as ch:
                stub = pb_grpc.EvasionServiceStub(ch)
                start = time.monotonic()
                with self.assertRaises(grpc.RpcError) as e:
                    stub.CaptureTour(long_tour())  # no timeout
                took = time.monotonic() - start
                self.assertEqual(e.exception.code(), grpc.StatusCode.DEADLINE_EXCEEDED)
                self.assertIn("deadline of 1000 ms exceeded", e.exception.details())
                print(f"D11: a call without a deadline ended after {took:.2f} s "
                      f"(--grpc-default-deadline-ms 1000)", file=sys.stderr)
                self.assertLess(took, 3.0)
                # The slot is free again: a small call is served at once.
                r = stub.ComputeStrategy(small_strategy(), timeout=5)
                self.assertEqual(len(r.speeds), 2)
                # A longer deadline asked for explicitly is honoured.
                start = time.monotonic()
                with self.assertRaises(grpc.RpcError) as e:
                    stub.CaptureTour(long_tour(), timeout=2.5)
                took = time.monotonic() - start
                self.assertEqual(e.exception.code(), grpc.StatusCode.DEADLINE_EXCEEDED)
                self.assertGreater(took, 2.0)


class HugeTimeout(unittest.TestCase):
    """L3: grpc-timeout: 2600000H is capped to --max-deadline-ms, not expired."""

    def test_huge_grpc_timeout_is_capped(self):
        with harness.Server("--workers", "1", "--http-deadline-ms", "1000",
                            "--max-deadline-ms", "2000") as server:
            small = grpc_frame(small_strategy().SerializeToString())
            status, message, _ = h2_call(server.grpc_port, "ComputeStrategy", small,
                                         [("grpc-timeout", "2600000H")])
            self.assertEqual(status, 0, message)
            status, message, took = h2_call(server.grpc_port, "CaptureTour",
                                            grpc_frame(long_tour().SerializeToString()),
                                            [("grpc-timeout", "2600000H")])
            self.assertEqual(status, grpc.StatusCode.DEADLINE_EXCEEDED.value[0], message)
            self.assertIn("deadline of 2000 ms exceeded", message)
            print(f"L3: grpc-timeout 2600000H: ended after {took:.2f} s "
                  f"(--max-deadline-ms 2000)", file=sys.stderr)
            self.assertGreater(took, 1.8)
            self.assertLess(took, 4.0)


class ListenerSelfCheck(unittest.TestCase):
    """D12: fd exhaustion (nofile 256, 400 idle connections, released). Either the gRPC
    port accepts again, or /healthz, /readyz and gRPC health report not serving within
    the self-check's bound, so that a supervisor restarts the process."""

    INTERVAL_MS = 500
    FAILURES = 3

    def test_fd_exhaustion_is_reported_or_recovered(self):
        with LimitedServer(256, "--listener-check-interval-ms", str(self.INTERVAL_MS),
                           "--listener-check-failures", str(self.FAILURES)) as server:
            ch = grpc.insecure_channel(server.grpc_target())  # opened before the attack
            self.assertEqual(health_check(ch), health_pb.HealthCheckResponse.SERVING)
            self.assertEqual(harness.http("GET", server.url("/healthz"))[0], 200)
            socks = []
            for _ in range(400):
                try:
                    socks.append(socket.create_connection(("127.0.0.1", server.grpc_port),
                                                          timeout=2))
                except OSError:
                    break
            time.sleep(1.0)
            for s in socks:
                s.close()
            released = time.monotonic()
            # The bound: FAILURES probes of at most an interval each, after an interval.
            bound = (2 * self.FAILURES + 2) * self.INTERVAL_MS / 1000 + 2.0
            verdict = None
            while time.monotonic() - released < bound and verdict is None:
                if harness.http("GET", server.url("/healthz"), timeout=5)[0] == 503:
                    verdict = "reported"
                elif http2_settings_within(server.grpc_port, 0.5):
                    # Accepting again; give the self-check a round to agree.
                    time.sleep(self.INTERVAL_MS / 1000)
                    if harness.http("GET", server.url("/healthz"), timeout=5)[0] == 200:
                        verdict = "recovered"
                time.sleep(0.1)
            took = time.monotonic() - released
            print(f"D12: {len(socks)} idle connections under nofile 256, released: "
                  f"{verdict} after {took:.2f} s (bound {bound:.1f} s)", file=sys.stderr)
            self.assertIsNotNone(verdict, "neither accepting again nor reported unhealthy")
            if verdict == "reported":
                status, text, _ = harness.http("GET", server.url("/healthz"))
                self.assertIn("--listener-check-failures", json.loads(text)["message"])
                self.assertEqual(harness.http("GET", server.url("/readyz"))[0], 503)
                self.assertEqual(health_check(ch), health_pb.HealthCheckResponse.NOT_SERVING)
                self.assertIsNotNone(server.find_event("grpc_listener_unhealthy"))
            ch.close()

    def test_healthy_listener_passes_its_checks(self):
        with harness.Server("--listener-check-interval-ms", "100") as server:
            time.sleep(1.0)  # about 10 probes
            self.assertEqual(harness.http("GET", server.url("/healthz"))[0], 200)
            self.assertIsNone(server.find_event("grpc_listener_check_failed"))

    def test_healthy_tls_listener_passes_its_checks(self):
        import tempfile
        d = tempfile.mkdtemp(prefix="evasion-listener-tls-")
        subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt",
                        "ec_paramgen_curve:prime256v1", "-nodes", "-days", "1", "-subj",
                        "/CN=127.0.0.1", "-addext", "subjectAltName=IP:127.0.0.1",
                        "-keyout", "key.pem", "-out", "cert.pem"],
                       cwd=d, check=True, capture_output=True)
        with harness.Server("--listener-check-interval-ms", "100",
                            "--tls-cert", os.path.join(d, "cert.pem"),
                            "--tls-key", os.path.join(d, "key.pem")) as server:
            time.sleep(1.0)  # about 5 probes: a ClientHello each, answered by a ServerHello
            self.assertIsNone(server.find_event("grpc_listener_check_failed"))
            self.assertIsNone(server.find_event("grpc_listener_unhealthy"))


if __name__ == "__main__":
    unittest.main(verbosity=2)
