#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""PlanCapture through the real evasion-server binary: gRPC (Python grpcio) and HTTP/JSON
(POST /v1/plan), success in both modes, and the error statuses: INVALID_ARGUMENT naming
the field (gRPC) / 400 (HTTP), RESOURCE_EXHAUSTED over a limit (gRPC) / 413 (HTTP), and
the server's --max-plan-* flags reaching the limits."""

import itertools
import json
import random
import unittest

import grpc

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]


def plan_dict(n, k, seed=1, speeds=False):
    rng = random.Random(seed)
    d = {"pursuers": [{"x": rng.uniform(-10, 10), "y": rng.uniform(-10, 10)} for _ in range(k)],
         "evaders": [{"x": rng.uniform(-10, 10), "y": rng.uniform(-10, 10)} for _ in range(n)],
         "u_min": 0.2, "u_max": 0.5}
    if speeds:
        d["speeds"] = [rng.uniform(0.2, 0.5) for _ in range(n)]
    return d


def plan_request(d, **kw):
    return pb.PlanCaptureRequest(
        pursuers=[pb.Point(**p) for p in d["pursuers"]],
        evaders=[pb.Point(**e) for e in d["evaders"]], u_min=d["u_min"], u_max=d["u_max"],
        speeds=d.get("speeds", []), **kw)


class PlanE2eTest(harness.GrpcServerTest):
    SERVER_ARGS = ("--max-plan-exact-evaders", "8", "--max-plan-pursuers", "3")

    def worst_case_time(self, pursuer, evaders, order):
        """An order's worst case, by the ComputeStrategy RPC (an independent path)."""
        if not order:
            return 0.0
        r = self.stub.ComputeStrategy(pb.ComputeStrategyRequest(
            pursuer=pb.Point(**pursuer), evaders=[pb.Point(**evaders[i]) for i in order],
            u_min=0.2, u_max=0.5), timeout=10)
        return r.total_time

    def test_grpc_exact_beats_every_order_of_one_pursuer(self):
        d = plan_dict(5, 1, seed=3)
        r = self.stub.PlanCapture(plan_request(d), timeout=30)
        self.assertEqual(r.method_used, pb.PLAN_METHOD_EXACT)
        self.assertTrue(r.proven_optimal)
        self.assertEqual(len(r.plans), 1)
        self.assertEqual(sorted(r.plans[0].order), list(range(5)))
        best = min(self.worst_case_time(d["pursuers"][0], d["evaders"], list(p))
                   for p in itertools.permutations(range(5)))
        self.assertAlmostEqual(r.makespan, best, delta=1e-9 * best)
        self.assertAlmostEqual(r.lower_bound, r.makespan, delta=1e-12 * best)
        self.assertAlmostEqual(r.plans[0].intercepts[-1].time, r.makespan, delta=1e-9 * best)

    def test_grpc_two_pursuers_and_known_speeds(self):
        d = plan_dict(7, 2, seed=4, speeds=True)
        r = self.stub.PlanCapture(plan_request(d, method=pb.PLAN_METHOD_EXACT), timeout=30)
        self.assertEqual(len(r.plans), 2)
        self.assertEqual(sorted(i for p in r.plans for i in p.order), list(range(7)))
        self.assertAlmostEqual(r.makespan, max(p.total_time for p in r.plans), delta=1e-12)
        for p in r.plans:
            self.assertEqual(list(p.speeds), [d["speeds"][i] for i in p.order])
        self.assertGreaterEqual(r.worst_case_makespan, r.makespan)
        self.assertAlmostEqual(r.worst_case_ratio, r.worst_case_makespan / r.makespan,
                               delta=1e-12)

    def test_grpc_heuristic_is_deterministic_for_a_seed(self):
        d = plan_dict(40, 2, seed=5)
        a = self.stub.PlanCapture(plan_request(d, seed=9), timeout=60)
        b = self.stub.PlanCapture(plan_request(d, seed=9), timeout=60)
        self.assertEqual(a.method_used, pb.PLAN_METHOD_HEURISTIC)  # 40 > --max-plan-exact-evaders
        self.assertEqual([list(p.order) for p in a.plans], [list(p.order) for p in b.plans])
        self.assertLessEqual(a.lower_bound, a.makespan)

    def test_grpc_errors(self):
        d = plan_dict(4, 1)
        d["pursuers"] = []
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.PlanCapture(plan_request(d), timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("pursuers", e.exception.details())
        d = plan_dict(4, 1)
        d["speeds"] = [0.3, 0.3]
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.PlanCapture(plan_request(d), timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("speeds", e.exception.details())
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.PlanCapture(plan_request(plan_dict(9, 1), method=pb.PLAN_METHOD_EXACT),
                                  timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
        self.assertIn("at most 8 evaders", e.exception.details())
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.PlanCapture(plan_request(plan_dict(4, 4)), timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
        self.assertIn("pursuers: 4 exceeds the limit of 3", e.exception.details())

    def test_http_plan(self):
        d = plan_dict(6, 2, seed=6)
        status, body, _ = harness.http("POST", self.server.url("/v1/plan"), json.dumps(d))
        self.assertEqual(status, 200, body)
        r = json.loads(body)
        g = self.stub.PlanCapture(plan_request(d), timeout=30)
        self.assertAlmostEqual(r["makespan"], g.makespan, delta=1e-9 * g.makespan)
        self.assertEqual(r["methodUsed"] if "methodUsed" in r else r["method_used"],
                         "PLAN_METHOD_EXACT")
        self.assertEqual(len(r["plans"]), 2)

    def test_http_errors(self):
        d = plan_dict(4, 1)
        d["speeds"] = [0.3]
        status, body, _ = harness.http("POST", self.server.url("/v1/plan"), json.dumps(d))
        self.assertEqual(status, 400, body)
        err = json.loads(body)
        self.assertEqual(err["code"], "INVALID_ARGUMENT")
        self.assertIn("speeds", err["message"])
        d = plan_dict(9, 1)
        d["method"] = "PLAN_METHOD_EXACT"
        status, body, _ = harness.http("POST", self.server.url("/v1/plan"), json.dumps(d))
        self.assertEqual(status, 413, body)
        self.assertEqual(json.loads(body)["code"], "RESOURCE_EXHAUSTED")


if __name__ == "__main__":
    unittest.main()
