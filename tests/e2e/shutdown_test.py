#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Graceful shutdown of the real evasion-server binary: SIGTERM during a slow request
(HTTP and gRPC) lets it finish with its answer, new connections are refused meanwhile,
and the process exits 0; past --drain-seconds the request is cut short (503) and the
process still exits 0."""

import json
import signal
import socket
import sys
import threading
import time
import unittest

import grpc

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]


def exhaustive_seconds(server, n):
    start = time.time()
    status, body, _ = harness.http("POST", server.url("/v1/strategy"), json.dumps(
        harness.strategy_request(n, "ALGORITHM_EXHAUSTIVE")))
    assert status == 200, body
    return time.time() - start


def slow_n(server, seconds):
    """EXHAUSTIVE size that takes about `seconds` here (2^n n work; measured at n=16)."""
    t = max(exhaustive_seconds(server, 16), 1e-3)
    n = 16
    while n < 27 and t < seconds:
        t *= 2 * (n + 1) / n
        n += 1
    return n


def in_flight(server, transport):
    return harness.metric(harness.scrape(server), "evasion_requests_in_flight",
                          transport=transport)


def refuses_connections(port):
    try:
        socket.create_connection(("127.0.0.1", port), timeout=2).close()
        return False
    except OSError:
        return True


class ShutdownTest(unittest.TestCase):
    def test_sigterm_lets_a_slow_http_request_finish(self):
        server = harness.Server("--drain-seconds", "120", "--max-exhaustive-n", "27")
        with server:
            n = slow_n(server, 2.5)
            result = {}

            def call():
                result["r"] = harness.http("POST", server.url("/v1/strategy"), json.dumps(
                    harness.strategy_request(n, "ALGORITHM_EXHAUSTIVE")), timeout=300)
            t = threading.Thread(target=call)
            t.start()
            self.assertTrue(harness.wait_for(lambda: in_flight(server, "http") == 1))
            server.proc.send_signal(signal.SIGTERM)
            # While the request is still computing, the listener closes.
            self.assertTrue(harness.wait_for(
                lambda: refuses_connections(server.http_port) or not t.is_alive(), timeout=10))
            t.join(timeout=300)
            status, body, _ = result["r"]
            self.assertEqual(status, 200, body)
            self.assertEqual(len(json.loads(body)["speeds"]), n)
            self.assertEqual(server.proc.wait(timeout=60), 0, server.read_log())
        self.assertIsNotNone(server.find_event("stopped"))

    def test_sigterm_lets_a_slow_grpc_call_finish(self):
        server = harness.Server("--drain-seconds", "120", "--max-exhaustive-n", "27",
                                log_format="text")
        with server:
            n = slow_n(server, 1.5)
            d = harness.strategy_request(n, "ALGORITHM_EXHAUSTIVE")
            req = pb.ComputeStrategyRequest(
                pursuer=pb.Point(), evaders=[pb.Point(**e) for e in d["evaders"]],
                u_min=0.2, u_max=0.6, algorithm=pb.ALGORITHM_EXHAUSTIVE)
            with grpc.insecure_channel(server.grpc_target()) as channel:
                stub = STUBS["evasion_pb2_grpc"].EvasionServiceStub(channel)
                future = stub.ComputeStrategy.future(req, timeout=300)
                self.assertTrue(harness.wait_for(lambda: in_flight(server, "grpc") == 1))
                server.proc.send_signal(signal.SIGTERM)
                response = future.result(timeout=300)
                self.assertEqual(len(response.speeds), n)
                self.assertEqual(response.algorithm_used, pb.ALGORITHM_EXHAUSTIVE)
            self.assertEqual(server.proc.wait(timeout=60), 0, server.read_log())

    def test_sigint_past_the_drain_deadline_cuts_the_request_short(self):
        server = harness.Server("--drain-seconds", "0.3", "--max-exhaustive-n", "34")
        with server:
            result = {}

            def call():  # 2^34 assignments: hours, unless the server stops it
                result["r"] = harness.http("POST", server.url("/v1/strategy"), json.dumps(
                    harness.strategy_request(34, "ALGORITHM_EXHAUSTIVE")),
                    {"X-Request-Timeout-Ms": "600000"}, timeout=120)
            t = threading.Thread(target=call)
            t.start()
            self.assertTrue(harness.wait_for(lambda: in_flight(server, "http") == 1))
            server.proc.send_signal(signal.SIGINT)
            t.join(timeout=120)
            status, body, _ = result["r"]
            self.assertEqual(status, 503, body)
            self.assertEqual(json.loads(body)["code"], "UNAVAILABLE")
            self.assertEqual(server.proc.wait(timeout=60), 0, server.read_log())
        self.assertIsNotNone(server.find_event("drain_deadline_passed"))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
