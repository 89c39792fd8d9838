#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""A CI-sized soak against the real evasion-server binary: about two minutes of mixed
traffic from several client threads, bounded in count and in time. It mixes valid calls
of every RPC over gRPC and HTTP, invalid ones, calls cancelled mid-way (gRPC cancel, HTTP
connection closed), calls past their deadline, oversized ones (a response over the limit,
a body over --max-message-bytes), HTTP bodies sent a byte at a time, and bursts of more
heavy calls than the server has workers. Afterwards:
  - the server's evasion_requests_total reconciles with what the clients sent: per method
    and transport the same number of calls, every code one the client expected, and the
    exact count of each code wherever the client knows the outcome; 0 INTERNAL/UNKNOWN,
    0 HTTP 500;
  - the server's RSS at the end is within 1.2x of its RSS after the warm-up;
  - the server still answers, and exits 0 on SIGTERM.
Environment: EVASION_SOAK_SECONDS (default 100 of main phase after a 20 s warm-up)."""

import collections
import json
import os
import random
import socket
import sys
import threading
import time
import unittest

import grpc
from google.protobuf import json_format

import harness
from proc_util import rss_bytes

pb, pb_grpc, health_pb, health_grpc = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "health_pb2", "health_pb2_grpc")

WARMUP_S = float(os.environ.get("EVASION_SOAK_WARMUP_SECONDS", "20"))
MAIN_S = float(os.environ.get("EVASION_SOAK_SECONDS", "100"))
THREADS = 6
MAX_CALLS_PER_THREAD = 20000   # the count bound; the time bound normally ends first
WORKERS = 3
BURST_LOCK = threading.Lock()  # one burst at a time keeps gRPC's thread quota in reach
MAX_MESSAGE = 256 * 1024
PATHS = {"ComputeStrategy": "/v1/strategy", "InterceptTime": "/v1/intercept-time",
         "UpperBound": "/v1/upper-bound", "CaptureTour": "/v1/capture-tour"}


def points(rnd, n):
    return [{"x": round(rnd.uniform(-20, 20), 3), "y": round(rnd.uniform(-20, 20), 3)}
            for _ in range(n)]


def valid(rnd):
    """(method, request dict) of a valid call of a random RPC."""
    kind = rnd.randrange(4)
    n = rnd.randint(1, 60)
    if kind == 0:
        algo = rnd.choice(["ALGORITHM_EXACT", "ALGORITHM_SEQ_GREC", "ALGORITHM_GREEDY",
                           "ALGORITHM_RANDOM_SAMPLING", "ALGORITHM_EXHAUSTIVE"])
        if algo == "ALGORITHM_EXHAUSTIVE":
            n = min(n, 10)
        if algo == "ALGORITHM_RANDOM_SAMPLING":
            n = min(n, 30)
        return "ComputeStrategy", {"pursuer": points(rnd, 1)[0], "evaders": points(rnd, n),
                                   "u_min": 0.2, "u_max": 0.6, "algorithm": algo,
                                   "include_intercepts": rnd.random() < 0.8}
    if kind == 1:
        return "InterceptTime", {"evaders": points(rnd, n),
                                 "speeds": [round(rnd.uniform(0.1, 0.9), 3) for _ in range(n)]}
    if kind == 2:
        return "UpperBound", {"n": rnd.randint(2, 100000), "u_min": 0.2, "u_max": 0.6,
                              "area": rnd.uniform(1, 100), "include_curve": True,
                              "curve_points": rnd.randint(2, 200)}
    return "CaptureTour", {"evaders": points(rnd, n), "fast": [rnd.random() < 0.5 for _ in range(n)],
                           "u_min": 0.2, "u_max": 0.6}


def invalid(rnd):
    method, req = valid(rnd)
    if method == "UpperBound":
        req["u_max"] = 1.5
    elif method == "InterceptTime":
        req["speeds"] = req["speeds"][:-1] + [2.0]
    else:
        req["u_min"] = 0.7
    return method, req


class Tally:
    """What the clients sent and saw, keyed by (method, transport)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.sent = collections.Counter()          # (method, transport)
        self.known = collections.Counter()         # (method, transport, code)
        self.ambiguous = collections.Counter()     # (method, transport) outcome unknown
        self.allowed = collections.defaultdict(set)  # (method, transport) -> codes
        self.kinds = collections.Counter()
        self.http_500 = 0

    def add(self, kind, method, transport, code, allowed, ambiguous=False):
        """code None, or ambiguous: the server's outcome may differ from the client's view
        (a cancel or a deadline racing the answer)."""
        with self.lock:
            self.kinds[kind] += 1
            self.sent[(method, transport)] += 1
            self.allowed[(method, transport)].update(allowed)
            if code is None or ambiguous:
                self.ambiguous[(method, transport)] += 1
            else:
                self.known[(method, transport, code)] += 1


class Client:
    def __init__(self, server, tally, seed):
        self.server = server
        self.tally = tally
        self.rnd = random.Random(seed)
        self.channel = grpc.insecure_channel(server.grpc_target())
        self.stub = pb_grpc.EvasionServiceStub(self.channel)

    def grpc_call(self, kind, method, req, allowed, timeout=20, ambiguous=False):
        message = json_format.ParseDict(req, getattr(pb, method + "Request")())
        try:
            getattr(self.stub, method)(message, timeout=timeout)
            code = "OK"
        except grpc.RpcError as e:
            code = e.code().name
        self.tally.add(kind, method, "grpc", code, allowed, ambiguous)
        if code not in allowed:
            raise AssertionError(f"{kind}: gRPC {method} gave {code}, expected {allowed}")

    def http_call(self, kind, method, body, allowed, headers=None, ambiguous=False):
        status, text, _ = harness.http("POST", self.server.url(PATHS[method]), body,
                                       headers, timeout=30)
        if status == 500:
            with self.tally.lock:
                self.tally.http_500 += 1
        code = "OK" if status == 200 else json.loads(text)["code"]
        self.tally.add(kind, method, "http", code, allowed, ambiguous)
        if code not in allowed:
            raise AssertionError(f"{kind}: HTTP {method} gave {status} {text[:200]}")

    def step(self):
        r = self.rnd.random()
        transport = "grpc" if self.rnd.random() < 0.5 else "http"
        if r < 0.45:
            method, req = valid(self.rnd)
            if transport == "grpc":
                self.grpc_call("valid", method, req, {"OK"})
            else:
                self.http_call("valid", method, json.dumps(req), {"OK"})
        elif r < 0.60:
            method, req = invalid(self.rnd)
            if transport == "grpc":
                self.grpc_call("invalid", method, req, {"INVALID_ARGUMENT"})
            else:
                body = json.dumps(req) if self.rnd.random() < 0.7 else json.dumps(req)[:-3]
                self.http_call("invalid", method, body, {"INVALID_ARGUMENT"})
        elif r < 0.68:
            # Over a limit: a response past --max-message-bytes, or a body past it.
            if transport == "grpc" or self.rnd.random() < 0.5:
                req = {"n": 10**7, "u_min": 0.2, "u_max": 0.6, "area": 10, "include_curve": True}
                if transport == "grpc":
                    self.grpc_call("oversized", "UpperBound", req, {"RESOURCE_EXHAUSTED"})
                else:
                    self.http_call("oversized", "UpperBound", json.dumps(req),
                                   {"RESOURCE_EXHAUSTED"})
            else:
                body = '{"evaders":[' + ",".join(['{"x":1,"y":2}'] * 20000) + '],"u_min":0.2,"u_max":0.6}'
                self.http_call("oversized", "ComputeStrategy", body, {"RESOURCE_EXHAUSTED"})
        elif r < 0.76:
            self.cancelled(transport)
        elif r < 0.82:
            # Past its deadline: EXHAUSTIVE n=22 does not finish in 100 ms.
            req = harness.strategy_request(22, "ALGORITHM_EXHAUSTIVE", seed=self.rnd.randrange(1000))
            allowed = {"DEADLINE_EXCEEDED", "OK", "CANCELLED"}
            if transport == "grpc":
                self.grpc_call("deadline", "ComputeStrategy", req, allowed, timeout=0.1,
                               ambiguous=True)
            else:
                self.http_call("deadline", "ComputeStrategy", json.dumps(req), allowed,
                               {"X-Request-Timeout-Ms": "100", "Content-Type": "application/json"},
                               ambiguous=True)
        elif r < 0.88:
            self.byte_at_a_time()
        else:
            self.burst()

    def cancelled(self, transport):
        req = harness.strategy_request(21, "ALGORITHM_EXHAUSTIVE", seed=self.rnd.randrange(1000))
        wait = self.rnd.uniform(0.02, 0.15)
        if transport == "grpc":
            message = json_format.ParseDict(req, pb.ComputeStrategyRequest())
            future = self.stub.ComputeStrategy.future(message, timeout=20)
            time.sleep(wait)
            future.cancel()
            try:
                future.result()
            except (grpc.FutureCancelledError, grpc.RpcError):
                pass
            self.tally.add("cancelled", "ComputeStrategy", "grpc", None,
                           {"CANCELLED", "OK", "DEADLINE_EXCEEDED"})
        else:
            body = json.dumps(req).encode()
            with socket.create_connection(("127.0.0.1", self.server.http_port), timeout=10) as s:
                s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nContent-Type: "
                          b"application/json\r\nContent-Length: %d\r\n\r\n" % len(body) + body)
                time.sleep(wait)
            self.tally.add("cancelled", "ComputeStrategy", "http", None, {"CANCELLED", "OK"})

    def byte_at_a_time(self):
        method, req = valid(self.rnd)
        if method == "UpperBound":
            req = {"n": 50, "u_min": 0.2, "u_max": 0.6, "area": 3}
        else:
            req["evaders"] = req["evaders"][:3]
            for k in ("speeds", "fast"):
                if k in req:
                    req[k] = req[k][:3]
        body = json.dumps(req).encode()
        head = (b"POST %s HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                b"Content-Length: %d\r\nConnection: close\r\n\r\n" % (PATHS[method].encode(), len(body)))
        with socket.create_connection(("127.0.0.1", self.server.http_port), timeout=30) as s:
            s.sendall(head)
            for i in range(len(body)):
                s.sendall(body[i:i + 1])
                time.sleep(0.002)
            answer = harness.read_until_eof(s)
        status = int(answer.split(b" ", 2)[1])
        if status == 500:
            with self.tally.lock:
                self.tally.http_500 += 1
        code = "OK" if status == 200 else json.loads(answer.split(b"\r\n\r\n", 1)[1])["code"]
        self.tally.add("byte_at_a_time", method, "http", code, {"OK"})
        if code != "OK":
            raise AssertionError(f"byte at a time: {answer[:300]}")

    def burst(self):
        # More heavy calls at once than the server has workers: they queue (or, with load
        # shedding, are refused with UNAVAILABLE); none may fail otherwise.
        if not BURST_LOCK.acquire(blocking=False):
            return
        try:
            self._burst()
        finally:
            BURST_LOCK.release()

    def _burst(self):
        futures = []
        for i in range(2 * WORKERS):
            req = harness.strategy_request(16, "ALGORITHM_EXHAUSTIVE", seed=self.rnd.randrange(1000))
            message = json_format.ParseDict(req, pb.ComputeStrategyRequest())
            futures.append(self.stub.ComputeStrategy.future(message, timeout=20))
        for f in futures:
            try:
                f.result()
                code = "OK"
            except grpc.RpcError as e:
                code = e.code().name
            self.tally.add("burst", "ComputeStrategy", "grpc", code, {"OK", "UNAVAILABLE"})
            if code not in ("OK", "UNAVAILABLE"):
                raise AssertionError(f"burst: {code}")

    def run(self, until, errors):
        try:
            for _ in range(MAX_CALLS_PER_THREAD):
                if time.monotonic() >= until:
                    break
                self.step()
        except Exception as e:  # reported by the test thread
            errors.append(repr(e))
        finally:
            self.channel.close()


def run_phase(server, tally, seconds, seed):
    errors = []
    until = time.monotonic() + seconds
    threads = [threading.Thread(target=Client(server, tally, seed * 100 + i).run,
                                args=(until, errors)) for i in range(THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=seconds + 120)
        if t.is_alive():
            errors.append("a client thread did not finish within its time bound")
    return errors


class SoakTest(unittest.TestCase):
    def test_soak(self):
        server = harness.Server("--workers", str(WORKERS), "--max-message-bytes",
                                str(MAX_MESSAGE))
        with server:
            tally = Tally()
            errors = run_phase(server, tally, WARMUP_S, seed=1)
            self.assertEqual(errors, [])
            self.assertTrue(harness.wait_for(lambda: harness.metric(
                harness.scrape(server), "evasion_requests_in_flight") == 0))
            rss_warm = rss_bytes(server.proc.pid)
            start = time.monotonic()
            errors = run_phase(server, tally, MAIN_S, seed=2)
            main_seconds = time.monotonic() - start
            self.assertEqual(errors, [])
            self.assertTrue(harness.wait_for(lambda: harness.metric(
                harness.scrape(server), "evasion_requests_in_flight") == 0, timeout=30))
            # Cancelled HTTP calls finish on the server after the client has gone.
            total_sent = sum(tally.sent.values())
            harness.wait_for(lambda: harness.metric(
                harness.scrape(server), "evasion_requests_total") >= total_sent, timeout=10)
            rss_end = rss_bytes(server.proc.pid)
            samples = harness.scrape(server)

            codes = collections.Counter()
            for (name, labels), v in samples.items():
                if name != "evasion_requests_total":
                    continue
                ls = dict(labels)
                codes[(ls["method"], ls["transport"], ls["code"])] += int(v)
            print(f"soak: {main_seconds:.0f} s main phase after {WARMUP_S:.0f} s warm-up, "
                  f"{total_sent} calls, {THREADS} client threads, {WORKERS} workers",
                  file=sys.stderr)
            print("soak: kinds " + ", ".join(f"{k} {v}" for k, v in sorted(tally.kinds.items())),
                  file=sys.stderr)
            print("soak: server codes " + ", ".join(
                f"{m}/{t}/{c} {v}" for (m, t, c), v in sorted(codes.items())), file=sys.stderr)
            print(f"soak: RSS after warm-up {rss_warm / 2**20:.1f} MiB, at the end "
                  f"{rss_end / 2**20:.1f} MiB (x{rss_end / rss_warm:.3f})", file=sys.stderr)

            self.assertEqual(tally.http_500, 0)
            for (m, t, c), v in codes.items():
                self.assertNotIn(c, ("INTERNAL", "UNKNOWN", "DATA_LOSS"), (m, t, v))
            for key, sent in tally.sent.items():
                method, transport = key
                served = sum(v for (m, t, _), v in codes.items() if (m, t) == key)
                ambiguous = tally.ambiguous[key]
                # A call cancelled before it reached the server is not counted there.
                self.assertLessEqual(served, sent, key)
                self.assertGreaterEqual(served, sent - ambiguous,
                                        f"{key}: server counted {served}, sent {sent}")
                for (m, t, c), v in codes.items():
                    if (m, t) != key:
                        continue
                    self.assertIn(c, tally.allowed[key], key)
                    known = tally.known[(m, t, c)]
                    # The server's count of a code is what the clients saw, plus some of
                    # the calls whose outcome the client could not see (cancelled ones).
                    self.assertGreaterEqual(v, known, (m, t, c))
                    self.assertLessEqual(v, known + ambiguous, (m, t, c))
            for (m, t, c), v in tally.known.items():
                self.assertEqual(codes[(m, t, c)] >= v, True, (m, t, c))
            self.assertLessEqual(rss_end, 1.2 * rss_warm)
            # Still answering.
            with grpc.insecure_channel(server.grpc_target()) as ch:
                r = health_grpc.HealthStub(ch).Check(health_pb.HealthCheckRequest(), timeout=5)
                self.assertEqual(r.status, health_pb.HealthCheckResponse.SERVING)
                ok = pb_grpc.EvasionServiceStub(ch).InterceptTime(pb.InterceptTimeRequest(
                    evaders=[pb.Point(x=3, y=4)], speeds=[0.5]), timeout=5)
                self.assertAlmostEqual(ok.total_time, 14.0, delta=1e-12)
        self.assertEqual(server.proc.returncode, 0, server.read_log()[-2000:])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
