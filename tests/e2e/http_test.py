#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""HTTP/JSON and /metrics against the real evasion-server binary: every endpoint, every
error status with its JSON body, and Prometheus counters that move by exactly the number
of requests sent (HTTP and gRPC)."""

import json
import sys
import unittest

import grpc

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]


def post(server, path, body, headers=None):
    if not isinstance(body, str):
        body = json.dumps(body)
    return harness.http("POST", server.url(path), body, headers)


class HttpE2eTest(harness.ServerTest):
    SERVER_ARGS = ("--max-message-bytes", "4096")

    def assertError(self, result, status, code, *substrings, field=None):
        got_status, body, headers = result
        self.assertEqual(got_status, status, body)
        self.assertTrue(headers.get("Content-Type", "").startswith("application/json"), headers)
        err = json.loads(body)
        # Every error body has the same three members (docs/service.md, "Errors").
        self.assertEqual(list(err), ["code", "message", "field"])
        self.assertEqual(err["code"], code)
        if field is not None:
            self.assertEqual(err["field"], field, body)
        for s in substrings:
            self.assertIn(s, err["message"])

    def test_strategy_success(self):
        status, body, _ = post(self.server, "/v1/strategy", harness.strategy_request(6))
        self.assertEqual(status, 200, body)
        r = json.loads(body)
        self.assertEqual(r["algorithm_used"], "ALGORITHM_EXACT")
        self.assertEqual(len(r["speeds"]), 6)
        self.assertIn("compute_seconds", r)
        self.assertAlmostEqual(r["intercepts"][-1]["time"], r["total_time"], delta=1e-9)

    def test_intercept_time_success(self):
        status, body, _ = post(self.server, "/v1/intercept-time", {
            "pursuer": {"x": 0, "y": 0}, "evaders": [{"x": 3, "y": 4}], "speeds": [0.5]})
        self.assertEqual(status, 200, body)
        self.assertAlmostEqual(json.loads(body)["total_time"], 14.0, delta=1e-12)

    def test_upper_bound_and_capture_tour_success(self):
        status, body, _ = post(self.server, "/v1/upper-bound", {
            "n": 30, "u_min": 0.2, "u_max": 0.6, "area": 50, "delta_x": 1, "delta_y": 2})
        self.assertEqual(status, 200, body)
        self.assertGreater(json.loads(body)["bound"], 0)
        d = harness.strategy_request(6)
        status, body, _ = post(self.server, "/v1/capture-tour", {
            "pursuer": d["pursuer"], "evaders": d["evaders"], "u_min": 0.2, "u_max": 0.6,
            "fast": [True, False, True, False, True, False]})
        self.assertEqual(status, 200, body)
        self.assertEqual(sorted(json.loads(body)["order"]), list(range(6)))

    def test_malformed_body_is_400(self):
        self.assertError(post(self.server, "/v1/strategy", '{"evaders": [}'), 400,
                         "INVALID_ARGUMENT", "ComputeStrategyRequest", field="")
        self.assertError(post(self.server, "/v1/strategy", ""), 400, "INVALID_ARGUMENT")

    def test_unknown_field_and_bad_value_are_400(self):
        self.assertError(post(self.server, "/v1/upper-bound", {"n": 5, "nope": 1}), 400,
                         "INVALID_ARGUMENT", "nope")
        bad = harness.strategy_request(3)
        bad["u_max"] = 1.2
        self.assertError(post(self.server, "/v1/strategy", bad), 400, "INVALID_ARGUMENT",
                         "u_max", field="u_max")
        bad = harness.strategy_request(3)
        bad["evaders"][2]["y"] = "NaN"
        self.assertError(post(self.server, "/v1/strategy", bad), 400, "INVALID_ARGUMENT",
                         "evaders[2].y must be finite", field="evaders[2].y")

    def test_body_over_max_message_bytes_is_413(self):
        big = json.dumps(harness.strategy_request(200))
        self.assertGreater(len(big), 4096)
        self.assertError(post(self.server, "/v1/strategy", big), 413, "RESOURCE_EXHAUSTED",
                         "4096")

    def test_limit_is_413(self):
        self.assertError(post(self.server, "/v1/strategy",
                              harness.strategy_request(25, "ALGORITHM_EXHAUSTIVE")),
                         413, "RESOURCE_EXHAUSTED", "24", field="evaders")

    def test_deadline_is_504(self):
        self.assertError(post(self.server, "/v1/strategy",
                              harness.strategy_request(24, "ALGORITHM_EXHAUSTIVE"),
                              {"X-Request-Timeout-Ms": "50"}),
                         504, "DEADLINE_EXCEEDED", "50 ms", field="")

    def test_bad_timeout_header_is_400(self):
        self.assertError(post(self.server, "/v1/upper-bound", {"n": 5},
                              {"X-Request-Timeout-Ms": "soon"}),
                         400, "INVALID_ARGUMENT", "X-Request-Timeout-Ms")

    def test_unknown_path_is_404_and_wrong_method_405(self):
        self.assertError(post(self.server, "/v2/strategy", "{}"), 404, "NOT_FOUND")
        result = harness.http("GET", self.server.url("/v1/strategy"))
        self.assertError(result, 405, "UNIMPLEMENTED")
        self.assertEqual(result[2].get("Allow"), "POST")

    def test_health_and_ready(self):
        for path in ["/healthz", "/readyz"]:
            status, body, _ = harness.http("GET", self.server.url(path))
            self.assertEqual(status, 200, path)
            self.assertEqual(json.loads(body)["status"], "SERVING")

    def test_metrics_move_by_exactly_the_requests_sent(self):
        before = harness.scrape(self.server)
        ok_http, bad_http, ok_grpc, deadline_grpc = 5, 3, 4, 2
        for i in range(ok_http):
            status, body, _ = post(self.server, "/v1/strategy",
                                   harness.strategy_request(4 + i, "ALGORITHM_GREEDY", seed=i))
            self.assertEqual(status, 200, body)
        for _ in range(bad_http):
            self.assertEqual(post(self.server, "/v1/strategy", "{oops")[0], 400)
        with grpc.insecure_channel(self.server.grpc_target()) as channel:
            stub = STUBS["evasion_pb2_grpc"].EvasionServiceStub(channel)
            for _ in range(ok_grpc):
                stub.InterceptTime(pb.InterceptTimeRequest(
                    pursuer=pb.Point(), evaders=[pb.Point(x=1, y=2)], speeds=[0.5]), timeout=10)
            req = harness.strategy_request(24, "ALGORITHM_EXHAUSTIVE")
            for _ in range(deadline_grpc):
                with self.assertRaises(grpc.RpcError):
                    stub.ComputeStrategy(pb.ComputeStrategyRequest(
                        pursuer=pb.Point(), evaders=[pb.Point(**e) for e in req["evaders"]],
                        u_min=0.2, u_max=0.6, algorithm=pb.ALGORITHM_EXHAUSTIVE), timeout=0.05)

        scraped = {}

        def delta(name, **labels):
            return (harness.metric(scraped["after"], name, **labels) -
                    harness.metric(before, name, **labels))

        # The server records a timed-out call when its computation stops, just after the
        # client has seen DEADLINE_EXCEEDED.
        def settled():
            scraped["after"] = harness.scrape(self.server)
            return delta("evasion_requests_total", method="ComputeStrategy",
                         code="DEADLINE_EXCEEDED", transport="grpc") == deadline_grpc
        self.assertTrue(harness.wait_for(settled))
        self.assertEqual(delta("evasion_requests_total", method="ComputeStrategy", code="OK",
                               transport="http"), ok_http)
        self.assertEqual(delta("evasion_requests_total", method="ComputeStrategy",
                               code="INVALID_ARGUMENT", transport="http"), bad_http)
        self.assertEqual(delta("evasion_requests_total", method="InterceptTime", code="OK",
                               transport="grpc"), ok_grpc)
        self.assertEqual(delta("evasion_request_duration_seconds_count",
                               method="ComputeStrategy", algorithm="GREEDY"), ok_http)
        self.assertEqual(delta("evasion_request_duration_seconds_count",
                               method="InterceptTime"), ok_grpc)
        # Evaders: the GREEDY requests had 4..8 evaders, the InterceptTime ones 1 each.
        self.assertEqual(delta("evasion_request_evaders_count", method="InterceptTime"), ok_grpc)
        self.assertEqual(delta("evasion_request_evaders_sum", method="InterceptTime"), ok_grpc)
        after = scraped["after"]
        self.assertEqual(harness.metric(after, "evasion_requests_in_flight"), 0)
        info = [ls for (n, ls) in after if n == "evasion_build_info"]
        self.assertEqual(len(info), 1)
        self.assertEqual(dict(info[0])["version"], "0.1.0")
        self.assertNotEqual(dict(info[0])["revision"], "")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
