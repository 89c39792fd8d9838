#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""One client on one gRPC connection against the real evasion-server binary, with Python
grpcio and python3-h2 (raw HTTP/2) as clients:

- the server advertises MAX_CONCURRENT_STREAMS = workers + max_queued + 8 (the 8 for
  health and reflection);
- a Health.Check on a connection that carries workers + max_queued computing calls answers
  in under 100 ms (p99 of 50 probes on that same channel);
- a client that keeps exactly workers + max_queued calls in flight (or all the advertised
  streams), sending the next one as soon as an answer arrives, is never shed (no UNAVAILABLE, evasion_requests_shed_total 0),
  with --workers=1 --max-queued=2 (heavy calls) and --workers=2 --max-queued=16 (a mix).
"""

import socket
import threading
import time
import unittest

import grpc
import h2.config
import h2.connection
import h2.events
import h2.settings

import harness
from rss_guard import RssGuard

pb, pb_grpc, health_pb, health_grpc = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "health_pb2", "health_pb2_grpc")
HEADROOM = 8
RSS_BOUND = 1 << 30


def heavy_request():
    """A ComputeStrategy call that computes for tens of milliseconds (EXHAUSTIVE)."""
    r = harness.strategy_request(20, algorithm="ALGORITHM_EXHAUSTIVE")
    return pb.ComputeStrategyRequest(
        pursuer=pb.Point(**r["pursuer"]), evaders=[pb.Point(**e) for e in r["evaders"]],
        u_min=r["u_min"], u_max=r["u_max"], algorithm=pb.ALGORITHM_EXHAUSTIVE)


def light_request(i):
    r = harness.strategy_request(40, algorithm="ALGORITHM_SEQ_GREC", seed=i)
    return pb.ComputeStrategyRequest(
        pursuer=pb.Point(**r["pursuer"]), evaders=[pb.Point(**e) for e in r["evaders"]],
        u_min=r["u_min"], u_max=r["u_max"], algorithm=pb.ALGORITHM_SEQ_GREC)


def advertised_streams(port):
    """MAX_CONCURRENT_STREAMS from the server's first SETTINGS frame (raw HTTP/2)."""
    conn = h2.connection.H2Connection(h2.config.H2Configuration(client_side=True))
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        conn.initiate_connection()
        s.sendall(conn.data_to_send())
        deadline = time.time() + 5
        while time.time() < deadline:
            data = s.recv(65536)
            if not data:
                break
            for ev in conn.receive_data(data):
                if isinstance(ev, h2.events.RemoteSettingsChanged):
                    c = ev.changed_settings.get(h2.settings.SettingCodes.MAX_CONCURRENT_STREAMS)
                    if c is not None:
                        return c.new_value
    return None


class Window:
    """Keeps exactly `width` calls in flight on `stub` for `count` calls: the next call is
    sent from the callback of the answer that frees its place."""

    def __init__(self, stub, width, count, make_request, timeout=30):
        self.stub, self.width, self.count = stub, width, count
        self.make_request, self.timeout = make_request, timeout
        self.codes = {}
        self.sent = 0
        self.lock = threading.Lock()
        self.done = threading.Event()
        self.finished = 0

    def _send(self):
        with self.lock:
            if self.sent >= self.count:
                return
            i = self.sent
            self.sent += 1
        f = self.stub.ComputeStrategy.future(self.make_request(i), timeout=self.timeout)
        f.add_done_callback(self._answered)

    def _answered(self, f):
        code = f.code()
        with self.lock:
            self.codes[code] = self.codes.get(code, 0) + 1
            self.finished += 1
            last = self.finished == self.count
        if last:
            self.done.set()
        else:
            self._send()

    def stop(self):
        """Sends no more calls; `done` is set once those in flight have answered."""
        with self.lock:
            self.count = self.sent
            if self.finished == self.count:
                self.done.set()

    def start(self):
        for _ in range(self.width):
            self._send()
        return self


class OneConnectionTest(unittest.TestCase):
    def run_case(self, workers, max_queued, count, make_request, probes,
                 stop_after_probes=False, width=None):
        with harness.Server("--workers", str(workers), "--max-queued", str(max_queued)) as server:
            with RssGuard(server.proc, RSS_BOUND) as guard:
                self.assertEqual(advertised_streams(server.grpc_port),
                                 workers + max_queued + HEADROOM)
                channel = grpc.insecure_channel(server.grpc_target())
                stub = pb_grpc.EvasionServiceStub(channel)
                health = health_grpc.HealthStub(channel)
                health.Check(health_pb.HealthCheckRequest(), timeout=5)  # connected
                window = Window(stub, width or workers + max_queued, count,
                                make_request).start()
                latencies = []
                time.sleep(0.2)  # the window is full
                for _ in range(probes):
                    if window.done.is_set():
                        break
                    t = time.perf_counter()
                    r = health.Check(health_pb.HealthCheckRequest(service=""), timeout=30)
                    latencies.append(time.perf_counter() - t)
                    self.assertEqual(r.status, health_pb.HealthCheckResponse.SERVING)
                    time.sleep(0.02)
                if stop_after_probes:
                    window.stop()
                self.assertTrue(window.done.wait(120), "the calls did not finish in 120 s")
                shed = harness.metric(harness.scrape(server), "evasion_requests_shed_total")
                channel.close()
            self.assertIsNone(guard.tripped, guard.tripped)
        return window.codes, shed, latencies

    def test_health_answers_fast_on_a_full_connection_and_nothing_is_shed(self):
        codes, shed, lat = self.run_case(1, 2, 10_000, lambda i: heavy_request(), 50,
                                         stop_after_probes=True)
        self.assertEqual(len(lat), 50, f"the window emptied before 50 probes ({codes})")
        lat.sort()
        p50, p99 = lat[len(lat) // 2], lat[int(0.99 * len(lat))]
        print(f"workers=1 max_queued=2: health p50 {p50 * 1e3:.1f} ms, p99 {p99 * 1e3:.1f} ms"
              f" over {len(lat)} probes; codes {codes}; shed {shed}")
        self.assertLess(p99, 0.100)
        self.assertEqual(shed, 0)
        self.assertEqual(set(codes), {grpc.StatusCode.OK}, codes)

    def test_a_client_at_the_advertised_width_is_never_shed(self):
        # A mix: every fourth call computes for tens of milliseconds, the others for less
        # than one. Before a job freed its slot ahead of its answer, 209 of these 1,200
        # calls were shed.
        mix = lambda i: heavy_request() if i % 4 == 0 else light_request(i)
        codes, shed, lat = self.run_case(2, 16, 1200, mix, 10)
        print(f"workers=2 max_queued=16: 1200 calls 18 in flight: codes {codes}; shed {shed}")
        self.assertEqual(shed, 0)
        self.assertEqual(codes, {grpc.StatusCode.OK: 1200})

    def test_a_client_at_the_whole_advertised_width_is_never_shed(self):
        # All workers + max_queued + 8 streams computing: gRPC calls may queue 8 beyond
        # --max-queued, so one connection cannot overflow the queue (health then waits for
        # a stream in the client, as the docs say).
        mix = lambda i: heavy_request() if i % 4 == 0 else light_request(i)
        codes, shed, _ = self.run_case(1, 2, 300, mix, 0, width=1 + 2 + HEADROOM)
        print(f"workers=1 max_queued=2: 300 calls 11 in flight: codes {codes}; shed {shed}")
        self.assertEqual(shed, 0)
        self.assertEqual(codes, {grpc.StatusCode.OK: 300})


if __name__ == "__main__":
    unittest.main(verbosity=2)
