#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Bounded work per request against the real evasion-server binary at its default limits:
for every RPC, over gRPC and HTTP, the largest request that each limit allows and one just
past it. Each answer or refusal must come within the deadline (an allowed request may end
DEADLINE_EXCEEDED on a slow machine, but never later), the server's resident memory must
stay under 1 GB (VmHWM, the peak, read from /proc at the end), and the server keeps
serving (health and a small call after every case). The boundaries are computed here from
the byte sizes documented in docs/service.md, independently of api/budget.cc."""

import json
import math
import socket
import sys
import time
import unittest

import grpc
from google.protobuf import json_format

import harness
from proc_util import rss_and_hwm

pb, pb_grpc, health_pb, health_grpc = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "health_pb2", "health_pb2_grpc")

MIB = 1 << 20
MAX_MESSAGE = 4 * MIB       # --max-message-bytes default = the gRPC client default
DEADLINE_S = 30.0           # gRPC timeout and X-Request-Timeout-Ms here
SLACK_S = 3.0               # transfer of a 4 MiB body on a loaded machine
RSS_BOUND = 1 << 30         # the stated bound: 1 GB
INTERCEPT = 57              # docs/service.md: bytes per intercept, at most
OVERHEAD = 1024             # docs/service.md: scalar fields of any response
BOUND_ROW = 44              # docs/service.md: bytes per curve row, at most


def varint(v):
    n = 1
    while v >= 0x80:
        v >>= 7
        n += 1
    return n


def largest(fits, lo, hi):
    """Largest n in [lo, hi] with fits(n), for a monotone predicate."""
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if fits(mid):
            lo = mid
        else:
            hi = mid - 1
    return lo


# The largest counts whose responses fit 4 MiB with intercepts.
N_STRATEGY = largest(lambda n: OVERHEAD + 1 + varint(8 * n) + 8 * n + INTERCEPT * n <= MAX_MESSAGE,
                     1, 10**6)
N_INTERCEPT = largest(lambda n: OVERHEAD + INTERCEPT * n <= MAX_MESSAGE, 1, 10**6)
N_TOUR = largest(lambda n: OVERHEAD + 1 + varint(5 * n) + varint(n - 1) * n + INTERCEPT * n
                 <= MAX_MESSAGE, 1, 10**6)
ROWS = largest(lambda r: OVERHEAD + 3 * BOUND_ROW + r * BOUND_ROW <= MAX_MESSAGE, 2, 10**7)
# RANDOM_SAMPLING: ceil(10 n ln(2/delta)) samples x n evaluations <= 2e8 (delta 0.1).
N_SAMPLING = largest(lambda n: math.ceil(10.0 * n * math.log(2.0 / 0.1)) * n <= 2e8, 1, 10**5)


def evaders_json(n, digits=2):
    # Small integer coordinates keep 100000 evaders (200000 tour points with one digit)
    # inside a 4 MiB body.
    m = 97 if digits == 2 else 9
    return ",".join('{"x":%d,"y":%d}' % (1 + i % m, 1 + (i * 31) % (m - 8 if m > 9 else 7))
                    for i in range(n))


def strategy(n, **extra):
    # A narrow speed range keeps the capture times of 100,000 evaders finite (they grow like
    # exp(n (u_max - u_min) / (1 - u_max)) when cooperation pays).
    narrow = n > 1000
    body = '{"pursuer":{"x":0,"y":0},"evaders":[%%s],"u_min":%s,"u_max":%s%%s}' % (
        ("0.3", "0.3000001") if narrow else ("0.2", "0.6"))
    body = body % (
        evaders_json(n), "".join(',"%s":%s' % (k, json.dumps(v)) for k, v in extra.items()))
    return "ComputeStrategy", body


def intercept(n, **extra):
    body = '{"evaders":[%s],"speeds":[%s]%s}' % (
        evaders_json(n), ",".join(["0.4"] * n),
        "".join(',"%s":%s' % (k, json.dumps(v)) for k, v in extra.items()))
    return "InterceptTime", body


def tour(n, **extra):
    body = '{"evaders":[%s],"fast":[%s],"u_min":0.2,"u_max":0.6%s}' % (
        evaders_json(n, digits=1 if n > 150000 else 2), ",".join("true" if i % 2 else "false" for i in range(n)),
        "".join(',"%s":%s' % (k, json.dumps(v)) for k, v in extra.items()))
    return "CaptureTour", body


def bound(n, **extra):
    req = {"n": n, "u_min": 0.2, "u_max": 0.6, "area": 100}
    req.update(extra)
    return "UpperBound", json.dumps(req)


def plan(n, pursuers=1, **extra):
    ps = ",".join('{"x":%d,"y":%d}' % (-1 - j % 13, -1 - (j * 7) % 11) for j in range(pursuers))
    # As for strategy(): a narrow speed range keeps 20,000 worst-case captures finite.
    speeds = ("0.3", "0.3000001") if n > 1000 else ("0.2", "0.6")
    body = '{"pursuers":[%s],"evaders":[%s],"u_min":%s,"u_max":%s%s}' % (
        ps, evaders_json(n), speeds[0], speeds[1],
        "".join(',"%s":%s' % (k, json.dumps(v)) for k, v in extra.items()))
    return "PlanCapture", body


PATHS = {"ComputeStrategy": "/v1/strategy", "InterceptTime": "/v1/intercept-time",
         "UpperBound": "/v1/upper-bound", "CaptureTour": "/v1/capture-tour",
         "PlanCapture": "/v1/plan"}
REQUESTS = {"ComputeStrategy": pb.ComputeStrategyRequest, "InterceptTime": pb.InterceptTimeRequest,
            "UpperBound": pb.UpperBoundRequest, "CaptureTour": pb.CaptureTourRequest,
            "PlanCapture": pb.PlanCaptureRequest}

# (name, request, expected codes). "OK*" means OK, or DEADLINE_EXCEEDED within the deadline
# on a slow machine: the limit allowed the request.
ALLOWED = ("OK", "DEADLINE_EXCEEDED")
REFUSED = ("RESOURCE_EXHAUSTED",)
CASES = [
    ("strategy max_evaders", strategy(100000, include_intercepts=False), ALLOWED),
    ("strategy max_evaders + 1", strategy(100001, include_intercepts=False), REFUSED),
    ("strategy response bytes", strategy(N_STRATEGY), ALLOWED),
    ("strategy response bytes + 1", strategy(N_STRATEGY + 1), REFUSED),
    ("strategy max_exhaustive_n", strategy(24, algorithm="ALGORITHM_EXHAUSTIVE"), ALLOWED),
    ("strategy max_exhaustive_n + 1", strategy(25, algorithm="ALGORITHM_EXHAUSTIVE"), REFUSED),
    ("strategy max_sampling_work", strategy(N_SAMPLING, algorithm="ALGORITHM_RANDOM_SAMPLING"),
     ALLOWED),
    ("strategy max_sampling_work + 1",
     strategy(N_SAMPLING + 1, algorithm="ALGORITHM_RANDOM_SAMPLING"), REFUSED),
    ("strategy max_seq_grec_passes",
     strategy(2000, algorithm="ALGORITHM_SEQ_GREC", seq_grec_max_passes=1000), ALLOWED),
    ("strategy max_seq_grec_passes + 1",
     strategy(20, algorithm="ALGORITHM_SEQ_GREC", seq_grec_max_passes=1001), REFUSED),
    ("intercept max_evaders", intercept(100000, include_intercepts=False), ALLOWED),
    ("intercept max_evaders + 1", intercept(100001, include_intercepts=False), REFUSED),
    ("intercept response bytes", intercept(N_INTERCEPT), ALLOWED),
    ("intercept response bytes + 1", intercept(N_INTERCEPT + 1), REFUSED),
    ("bound max_bound_n", bound(10**7), ALLOWED),
    ("bound max_bound_n + 1", bound(10**7 + 1), REFUSED),
    ("bound the reported defect", bound(10**7, include_curve=True), REFUSED),
    ("bound curve rows", bound(ROWS - 1, include_curve=True), ALLOWED),
    ("bound curve rows + 1", bound(ROWS, include_curve=True), REFUSED),
    ("bound curve_points", bound(10**7, include_curve=True, curve_points=ROWS), ALLOWED),
    ("bound curve_points + 1", bound(10**7, include_curve=True, curve_points=ROWS + 1), REFUSED),
    ("tour max_tour_points", tour(200000, include_intercepts=False, max_passes=1), ALLOWED),
    ("tour max_tour_points + 1", tour(200001, include_intercepts=False), REFUSED),
    ("tour response bytes", tour(N_TOUR, max_passes=1), ALLOWED),
    ("tour response bytes + 1", tour(N_TOUR + 1), REFUSED),
    # PlanCapture: at 20,000 evaders the response (about 1.3 MB) fits 4 MiB, so the evader
    # limit binds before the response limit; EXACT's frontier memory is capped by
    # --max-call-memory-bytes inside the call (api/handlers_plan_test.cc).
    ("plan max_plan_evaders", plan(20000, method="PLAN_METHOD_HEURISTIC"), ALLOWED),
    ("plan max_plan_evaders + 1", plan(20001), REFUSED),
    ("plan max_plan_pursuers", plan(100, pursuers=64), ALLOWED),
    ("plan max_plan_pursuers + 1", plan(100, pursuers=65), REFUSED),
    ("plan max_plan_exact_evaders + 1", plan(17, method="PLAN_METHOD_EXACT"), REFUSED),
]


class LimitsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = harness.Server().__enter__()
        opts = [("grpc.max_receive_message_length", MAX_MESSAGE),  # the default, said aloud
                ("grpc.max_send_message_length", 64 * MIB)]
        cls.channel = grpc.insecure_channel(cls.server.grpc_target(), options=opts)
        cls.stub = pb_grpc.EvasionServiceStub(cls.channel)
        cls.health = health_grpc.HealthStub(cls.channel)
        cls.report = []

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        _, peak = rss_and_hwm(cls.server.proc.pid)
        cls.server.__exit__(None, None, None)
        for line in cls.report:
            print(line, file=sys.stderr)
        print(f"limits: server peak RSS (VmHWM) {peak / MIB:.0f} MiB", file=sys.stderr)
        assert peak < RSS_BOUND, f"server peak RSS {peak} >= {RSS_BOUND}"
        assert cls.server.proc.returncode == 0, cls.server.read_log()

    def still_serving(self):
        r = self.health.Check(health_pb.HealthCheckRequest(), timeout=5)
        self.assertEqual(r.status, health_pb.HealthCheckResponse.SERVING)
        ok = self.stub.InterceptTime(pb.InterceptTimeRequest(
            evaders=[pb.Point(x=3, y=4)], speeds=[0.5]), timeout=5)
        self.assertAlmostEqual(ok.total_time, 14.0, delta=1e-12)
        current, _ = rss_and_hwm(self.server.proc.pid)
        self.assertLess(current, RSS_BOUND)

    def call_grpc(self, method, body):
        request = json_format.Parse(body, REQUESTS[method]())
        start = time.monotonic()
        try:
            response = getattr(self.stub, method)(request, timeout=DEADLINE_S)
            code, size, message = "OK", response.ByteSize(), ""
        except grpc.RpcError as e:
            code, size, message = e.code().name, 0, e.details()
        return code, time.monotonic() - start, size, message

    def call_http(self, method, body):
        start = time.monotonic()
        status, text, _ = harness.http(
            "POST", self.server.url(PATHS[method]), body,
            {"Content-Type": "application/json",
             "X-Request-Timeout-Ms": str(int(DEADLINE_S * 1000))},
            timeout=DEADLINE_S + 30)
        elapsed = time.monotonic() - start
        if status == 200:
            return "OK", elapsed, len(text), ""
        err = json.loads(text)
        self.assertEqual(set(err), {"code", "message", "field"}, text)
        return err["code"], elapsed, len(text), err["message"]

    def run_cases(self, transport):
        call = self.call_grpc if transport == "grpc" else self.call_http
        for name, (method, body), expected in CASES:
            with self.subTest(case=name, transport=transport):
                if transport == "http":
                    self.assertLessEqual(len(body), MAX_MESSAGE, name)
                elif json_format.Parse(body, REQUESTS[method]()).ByteSize() > MAX_MESSAGE:
                    # 200,000 tour points do not fit one 4 MiB gRPC message: there the
                    # message limit binds first, and gRPC refuses the call itself.
                    expected = REFUSED
                code, elapsed, size, message = call(method, body)
                self.report.append(f"limits: {transport:4} {name:34} {code:18} "
                                   f"{elapsed:6.2f} s {size:9d} B")
                self.assertIn(code, expected, f"{name}: {message}")
                self.assertLess(elapsed, DEADLINE_S + SLACK_S, name)
                if code == "RESOURCE_EXHAUSTED":
                    self.assertRegex(message, r"limit|--max|larger than max", name)
                if code == "OK" and transport == "grpc":
                    self.assertLessEqual(size, MAX_MESSAGE, name)
                self.still_serving()

    def test_grpc(self):
        self.run_cases("grpc")

    def test_http(self):
        self.run_cases("http")

    def test_request_size_limit(self):
        # The body limit itself: exactly --max-message-bytes is read (and parsed), one
        # more byte is refused with 413 / RESOURCE_EXHAUSTED before parsing.
        method, body = intercept(3)
        padded = body + " " * (MAX_MESSAGE - len(body))
        code, elapsed, _, message = self.call_http(method, padded)
        self.assertEqual(code, "OK", message)
        # One byte more: the server answers 413 as soon as it reads the Content-Length and
        # may close before the client has sent everything, so send raw and read what comes.
        over = (padded + " ").encode()
        head = (b"POST %s HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                b"Content-Length: %d\r\n\r\n" % (PATHS[method].encode(), len(over)))
        start = time.monotonic()
        with socket.create_connection(("127.0.0.1", self.server.http_port), timeout=30) as s:
            s.sendall(head)
            try:
                s.sendall(over)
            except OSError:
                pass  # the server stopped reading after its answer
            answer = b""
            try:
                while True:
                    chunk = s.recv(65536)
                    if not chunk:
                        break
                    answer += chunk
            except OSError:
                pass
        self.assertLess(time.monotonic() - start, DEADLINE_S)
        self.assertTrue(answer.startswith(b"HTTP/1.1 413"), answer[:200])
        err = json.loads(answer.split(b"\r\n\r\n", 1)[1])
        self.assertEqual(err["code"], "RESOURCE_EXHAUSTED")
        self.assertIn("--max-message-bytes", err["message"])
        big = pb.InterceptTimeRequest(evaders=[pb.Point(x=1.5, y=2.5)] * 160000,
                                      speeds=[0.4] * 160000)
        self.assertGreater(big.ByteSize(), MAX_MESSAGE)
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.InterceptTime(big, timeout=DEADLINE_S)
        self.assertEqual(e.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
        self.still_serving()


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
