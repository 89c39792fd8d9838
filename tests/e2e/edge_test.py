#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The service edge against the real evasion-server binary: HTTP keep-alive latency, slow
and idle HTTP clients, the connection limit, 50 concurrent gRPC calls on one connection,
and load shedding (--max-queued). Every loop is bounded in count and time; the time bounds
are generous (they guard behaviour; throughput lives in docs/benchmarks.md)."""

import concurrent.futures
import http.client
import json
import resource
import socket
import threading
import time
import unittest

import grpc

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]


def raise_fd_limit():
    """As the server does: soft RLIMIT_NOFILE up to the hard limit (1,000+ sockets)."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft < hard:
        resource.setrlimit(resource.RLIMIT_NOFILE, (hard, hard))
    return resource.getrlimit(resource.RLIMIT_NOFILE)[0]


def intercept_body(n):
    d = harness.strategy_request(n)
    return json.dumps({"pursuer": d["pursuer"], "evaders": d["evaders"],
                       "speeds": [0.4] * n})


def intercept_pb(n):
    d = harness.strategy_request(n)
    return pb.InterceptTimeRequest(pursuer=pb.Point(),
                                   evaders=[pb.Point(**e) for e in d["evaders"]],
                                   speeds=[0.4] * n)


def timed_get(port, path, timeout):
    """(status, seconds) of one GET on a new connection."""
    start = time.monotonic()
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        c.request("GET", path)
        r = c.getresponse()
        r.read()
        return r.status, time.monotonic() - start
    finally:
        c.close()


class HttpEdgeTest(harness.ServerTest):
    @classmethod
    def setUpClass(cls):
        cls.fd_limit = raise_fd_limit()
        super().setUpClass()

    def test_keep_alive_posts_are_not_delayed(self):
        # Nagle + delayed ACK would add ~40 ms to every call after the first.
        c = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=10)
        body = intercept_body(10)
        times = []
        c.connect()
        first_socket = c.sock
        for _ in range(100):
            start = time.monotonic()
            c.request("POST", "/v1/intercept-time", body,
                      {"Content-Type": "application/json"})
            r = c.getresponse()
            payload = r.read()
            times.append(time.monotonic() - start)
            self.assertEqual(r.status, 200, payload)
            self.assertIsNotNone(c.sock)
        self.assertIs(c.sock, first_socket, "the connection was not kept alive")
        c.close()
        times.sort()
        p95 = times[94]
        print(f"keep-alive POST n=10: p50 {times[49] * 1e3:.2f} ms, p95 {p95 * 1e3:.2f} ms")
        self.assertLess(p95, 0.035)

    def test_slow_clients_do_not_block_new_requests(self):
        self.assertGreaterEqual(self.fd_limit, 400)
        stalled = []
        try:
            for _ in range(300):
                s = socket.create_connection(("127.0.0.1", self.server.http_port), timeout=5)
                s.sendall(b"POST /v1/intercept-time HTTP/1.1\r\nHost: x\r\nContent-Le")
                stalled.append(s)
            start = time.monotonic()
            c = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=10)
            c.request("POST", "/v1/intercept-time", intercept_body(10),
                      {"Content-Type": "application/json"})
            r = c.getresponse()
            r.read()
            elapsed = time.monotonic() - start
            c.close()
            print(f"POST beside 300 half-sent headers: {elapsed * 1e3:.1f} ms")
            self.assertEqual(r.status, 200)
            self.assertLess(elapsed, 2.0)
            status, seconds = timed_get(self.server.http_port, "/healthz", 10)
            self.assertEqual(status, 200)
            self.assertLess(seconds, 2.0)
        finally:
            for s in stalled:
                s.close()

    def test_idle_keep_alive_connections_do_not_block_health(self):
        self.assertGreaterEqual(self.fd_limit, 1100)
        idle = []
        try:
            for _ in range(1000):
                c = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=10)
                c.request("GET", "/healthz")
                r = c.getresponse()
                r.read()
                self.assertEqual(r.status, 200)
                idle.append(c)  # kept alive, idle from now on
            status, seconds = timed_get(self.server.http_port, "/healthz", 10)
            print(f"GET /healthz beside 1000 idle keep-alive connections: {seconds * 1e3:.1f} ms")
            self.assertEqual(status, 200)
            self.assertLess(seconds, 2.0)
        finally:
            for c in idle:
                c.close()


class HttpTimeoutsAndLimitsTest(harness.ServerTest):
    SERVER_ARGS = ("--http-header-timeout-ms", "300", "--http-body-timeout-ms", "300",
                   "--http-idle-timeout-ms", "600", "--http-max-connections", "8")

    @classmethod
    def setUpClass(cls):
        raise_fd_limit()
        super().setUpClass()

    def closed_within(self, s, seconds):
        """True when the server closes `s` within `seconds` (recv sees EOF or a reset)."""
        s.settimeout(seconds)
        try:
            while s.recv(4096):
                pass
            return True
        except ConnectionResetError:
            return True
        except socket.timeout:
            return False

    def test_a_slow_header_is_dropped_at_the_header_timeout(self):
        s = socket.create_connection(("127.0.0.1", self.server.http_port), timeout=5)
        try:
            start = time.monotonic()
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
            for _ in range(10):  # one byte every 100 ms never finishes the header
                time.sleep(0.1)
                try:
                    s.sendall(b"X")
                except OSError:
                    break
            self.assertTrue(self.closed_within(s, 5))
            self.assertLess(time.monotonic() - start, 4.0)
        finally:
            s.close()

    def test_a_slow_body_is_dropped_at_the_body_timeout(self):
        s = socket.create_connection(("127.0.0.1", self.server.http_port), timeout=5)
        try:
            s.sendall(b"POST /v1/intercept-time HTTP/1.1\r\nHost: x\r\nContent-Length: 100"
                      b"\r\n\r\n{")
            self.assertTrue(self.closed_within(s, 5))
        finally:
            s.close()

    def test_an_idle_connection_is_closed_at_the_idle_timeout(self):
        c = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=5)
        c.request("GET", "/healthz")
        r = c.getresponse()
        r.read()
        self.assertEqual(r.status, 200)
        start = time.monotonic()
        self.assertTrue(self.closed_within(c.sock, 5))
        self.assertGreater(time.monotonic() - start, 0.3)
        c.close()


class HttpConnectionLimitTest(harness.ServerTest):
    """--http-max-connections on a server of its own: with the 600 ms idle timeout of the
    class above, a loaded machine could take that long to open the eight connections,
    and the first one was closed as idle before the ninth arrived (CI saw 200, not 503)."""

    SERVER_ARGS = ("--http-idle-timeout-ms", "60000", "--http-max-connections", "8")

    @classmethod
    def setUpClass(cls):
        raise_fd_limit()
        super().setUpClass()

    def test_connections_past_the_limit_get_503(self):
        held = []
        try:
            for _ in range(8):
                held.append(socket.create_connection(("127.0.0.1", self.server.http_port),
                                                     timeout=5))
            time.sleep(0.1)  # let the server accept all eight
            c = http.client.HTTPConnection("127.0.0.1", self.server.http_port, timeout=5)
            c.request("GET", "/healthz")
            r = c.getresponse()
            body = r.read()
            self.assertEqual(r.status, 503, body)
            self.assertEqual(json.loads(body)["code"], "UNAVAILABLE")
            self.assertEqual(r.getheader("Retry-After"), "1")
            c.close()
        finally:
            for s in held:
                s.close()
        # Once they are gone, new connections are served again.
        self.assertTrue(harness.wait_for(
            lambda: timed_get(self.server.http_port, "/healthz", 5)[0] == 200, timeout=10))


class GrpcConcurrencyTest(unittest.TestCase):
    def test_50_concurrent_calls_on_one_connection_all_succeed(self):
        with harness.Server() as server:
            channel = grpc.insecure_channel(server.grpc_target())
            grpc.channel_ready_future(channel).result(timeout=20)
            stub = STUBS["evasion_pb2_grpc"].EvasionServiceStub(channel)
            request = intercept_pb(100)
            codes = {}
            lock = threading.Lock()

            def worker(_):
                for _ in range(40):
                    try:
                        stub.InterceptTime(request, timeout=30)
                        code = "OK"
                    except grpc.RpcError as e:
                        code = f"{e.code().name}: {e.details()}"
                    with lock:
                        codes[code] = codes.get(code, 0) + 1

            with concurrent.futures.ThreadPoolExecutor(50) as pool:
                list(pool.map(worker, range(50)))
            channel.close()
            self.assertEqual(codes, {"OK": 2000})
            ok = harness.metric(harness.scrape(server), "evasion_requests_total",
                                method="InterceptTime", code="OK", transport="grpc")
            self.assertEqual(ok, 2000)


class LoadSheddingTest(unittest.TestCase):
    def test_one_worker_two_queued_sheds_the_rest_at_once(self):
        with harness.Server("--workers", "1", "--max-queued", "2",
                            "--max-exhaustive-n", "26") as server:
            # One EXHAUSTIVE call of ~0.3 s: the three admitted ones take about a second.
            d = harness.strategy_request(22, "ALGORITHM_EXHAUSTIVE")
            heavy = pb.ComputeStrategyRequest(
                pursuer=pb.Point(), evaders=[pb.Point(**e) for e in d["evaders"]],
                u_min=0.2, u_max=0.6, algorithm=pb.ALGORITHM_EXHAUSTIVE)
            # 24 independent clients (one connection each), released together.
            channels = [grpc.insecure_channel(server.grpc_target(),
                                              options=[("grpc.use_local_subchannel_pool", 1)])
                        for _ in range(24)]
            for ch in channels:
                grpc.channel_ready_future(ch).result(timeout=20)
            stubs = [STUBS["evasion_pb2_grpc"].EvasionServiceStub(ch) for ch in channels]
            barrier = threading.Barrier(24)
            results = []
            lock = threading.Lock()

            def call(i):
                barrier.wait(timeout=20)
                start = time.monotonic()
                try:
                    stubs[i].ComputeStrategy(heavy, timeout=60)
                    code = "OK"
                except grpc.RpcError as e:
                    code = e.code().name
                with lock:
                    results.append((code, time.monotonic() - start))

            health_times = []
            stop = threading.Event()

            def probe_health():
                h = STUBS["health_pb2_grpc"].HealthStub(channels[0])
                while not stop.is_set() and len(health_times) < 200:
                    start = time.monotonic()
                    r = h.Check(STUBS["health_pb2"].HealthCheckRequest(), timeout=5)
                    health_times.append((r.status, time.monotonic() - start))
                    time.sleep(0.05)

            prober = threading.Thread(target=probe_health)
            prober.start()
            with concurrent.futures.ThreadPoolExecutor(24) as pool:
                list(pool.map(call, range(24)))
            # HTTP sees the same queue: while it is full, a POST gets 503 + Retry-After.
            stop.set()
            prober.join(timeout=30)
            for ch in channels:
                ch.close()

            codes = [c for c, _ in results]
            shed = [t for c, t in results if c == "UNAVAILABLE"]
            served = codes.count("OK")
            print(f"24 heavy calls: {served} served, {len(shed)} shed, slowest shed "
                  f"{max(shed) * 1e3:.1f} ms; health max {max(t for _, t in health_times) * 1e3:.1f} ms")
            self.assertEqual(set(codes) - {"OK", "UNAVAILABLE"}, set(), codes)
            self.assertGreaterEqual(served, 1)
            self.assertGreaterEqual(len(shed), 12)
            self.assertLess(max(shed), 0.5)  # refused at once, not after queueing
            self.assertTrue(health_times)
            self.assertTrue(all(s == 1 for s, _ in health_times))  # SERVING
            self.assertLess(max(t for _, t in health_times), 1.0)

            samples = harness.scrape(server)
            self.assertEqual(harness.metric(samples, "evasion_requests_shed_total",
                                            method="ComputeStrategy", code="UNAVAILABLE"),
                             len(shed))
            self.assertEqual(harness.metric(samples, "evasion_requests_total",
                                            method="ComputeStrategy", code="OK"), served)
            refusals = [e for e in server.events()
                        if e.get("event") == "request" and e.get("status") == "UNAVAILABLE"]
            self.assertEqual(len(refusals), len(shed))
            self.assertIn("--max-queued = 2", refusals[0]["message"])

    def test_http_gets_503_with_retry_after_when_the_queue_is_full(self):
        with harness.Server("--workers", "1", "--max-queued", "0",
                            "--max-exhaustive-n", "32") as server:
            d = harness.strategy_request(32, "ALGORITHM_EXHAUSTIVE")
            body = json.dumps(d)
            blocker = http.client.HTTPConnection("127.0.0.1", server.http_port, timeout=30)
            blocker.request("POST", "/v1/strategy", body,
                            {"Content-Type": "application/json", "X-Request-Timeout-Ms": "20000"})
            self.assertTrue(harness.wait_for(lambda: harness.metric(
                harness.scrape(server), "evasion_requests_in_flight", transport="http") == 1))
            status, text, headers = harness.http("POST", server.url("/v1/intercept-time"),
                                                 intercept_body(3))
            self.assertEqual(status, 503, text)
            self.assertEqual(json.loads(text)["code"], "UNAVAILABLE")
            self.assertEqual(headers.get("Retry-After"), "1")
            blocker.close()  # hang-up cancels the blocking computation
            self.assertTrue(harness.wait_for(lambda: harness.metric(
                harness.scrape(server), "evasion_requests_total", method="ComputeStrategy",
                code="CANCELLED", transport="http") == 1))
            self.assertEqual(harness.metric(harness.scrape(server), "evasion_requests_shed_total",
                                            method="InterceptTime", transport="http"), 1)


if __name__ == "__main__":
    unittest.main(verbosity=2)
