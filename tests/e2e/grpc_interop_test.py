#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Interop test: an independent client (Python grpcio, stubs generated from proto/ at test
time) against the real evasion-server binary: all four RPCs, error codes, deadlines,
grpc.health.v1 Check and reflection's ListServices / FileContainingSymbol."""

import math
import sys
import unittest

import grpc
from google.protobuf import descriptor_pb2

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]
SERVICE = "evasion.v1.EvasionService"


class GrpcInteropTest(harness.GrpcServerTest):
    SERVER_LOG_FORMAT = "text"

    def strategy(self, n, algorithm):
        d = harness.strategy_request(n, algorithm)
        return pb.ComputeStrategyRequest(
            pursuer=pb.Point(x=0, y=0), evaders=[pb.Point(**e) for e in d["evaders"]],
            u_min=0.2, u_max=0.6, algorithm=pb.Algorithm.Value(algorithm))

    def test_compute_strategy_every_algorithm(self):
        totals = {}
        for algorithm in ["ALGORITHM_EXACT", "ALGORITHM_SEQ_GREC", "ALGORITHM_GREEDY",
                          "ALGORITHM_RANDOM_SAMPLING", "ALGORITHM_EXHAUSTIVE"]:
            r = self.stub.ComputeStrategy(self.strategy(10, algorithm), timeout=30)
            self.assertEqual(pb.Algorithm.Name(r.algorithm_used), algorithm)
            self.assertEqual(len(r.speeds), 10)
            self.assertEqual(len(r.intercepts), 10)
            self.assertGreaterEqual(r.compute_seconds, 0.0)
            for v in r.speeds:
                self.assertTrue(0.2 - 1e-12 <= v <= 0.6 + 1e-12, v)
            self.assertAlmostEqual(r.intercepts[-1].time, r.total_time, delta=1e-9)
            totals[algorithm] = r.total_time
        # EXACT and EXHAUSTIVE are both optimal under Manhattan pursuit; no heuristic beats them.
        self.assertAlmostEqual(totals["ALGORITHM_EXACT"], totals["ALGORITHM_EXHAUSTIVE"],
                               delta=1e-9 * totals["ALGORITHM_EXACT"])
        for a in ["ALGORITHM_SEQ_GREC", "ALGORITHM_GREEDY", "ALGORITHM_RANDOM_SAMPLING"]:
            self.assertLessEqual(totals[a], totals["ALGORITHM_EXACT"] * (1 + 1e-12), a)

    def test_intercept_time_single_evader_closed_form(self):
        # X leg 3, then the evader is 4 + 1.5 above and closes at 1 - 0.5: 3 + 11 = 14.
        r = self.stub.InterceptTime(pb.InterceptTimeRequest(
            pursuer=pb.Point(x=0, y=0), evaders=[pb.Point(x=3, y=4)], speeds=[0.5]), timeout=10)
        self.assertAlmostEqual(r.total_time, 14.0, delta=1e-12)
        self.assertAlmostEqual(r.intercepts[0].point.y, 11.0, delta=1e-12)

    def test_upper_bound(self):
        r = self.stub.UpperBound(pb.UpperBoundRequest(
            n=40, u_min=0.2, u_max=0.6, area=100, delta_x=1, delta_y=1, include_curve=True),
            timeout=10)
        self.assertEqual(len(r.curve), 41)
        self.assertTrue(math.isfinite(r.bound) and r.bound > 0)
        self.assertGreaterEqual(r.bound_argmax, r.bound * (1 - 1e-12))
        self.assertAlmostEqual(max(p.total for p in r.curve), r.bound_argmax,
                               delta=1e-9 * r.bound_argmax)

    def test_capture_tour(self):
        d = harness.strategy_request(8)
        r = self.stub.CaptureTour(pb.CaptureTourRequest(
            pursuer=pb.Point(x=0, y=0), evaders=[pb.Point(**e) for e in d["evaders"]],
            u_min=0.2, u_max=0.6, fast=[i < 4 for i in range(8)]), timeout=30)
        self.assertEqual(sorted(r.order), list(range(8)))
        self.assertAlmostEqual(r.total_time, r.t_fast + r.t_transition + r.t_slow,
                               delta=1e-9 * r.total_time)
        self.assertGreaterEqual(r.compute_seconds, 0.0)

    def test_invalid_argument_names_the_field(self):
        req = self.strategy(3, "ALGORITHM_EXACT")
        req.u_max = 1.2
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.ComputeStrategy(req, timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("u_max", e.exception.details())
        # google.rpc.BadRequest in the grpc-status-details-bin trailer names the field.
        trailer = dict(e.exception.trailing_metadata())["grpc-status-details-bin"]
        status = STUBS["status_pb2"].Status.FromString(trailer)
        self.assertEqual(status.code, grpc.StatusCode.INVALID_ARGUMENT.value[0])
        bad = STUBS["error_details_pb2"].BadRequest()
        self.assertTrue(status.details[0].Unpack(bad))
        self.assertEqual([v.field for v in bad.field_violations], ["u_max"])

    def test_exhaustive_limit_is_resource_exhausted(self):
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.ComputeStrategy(self.strategy(25, "ALGORITHM_EXHAUSTIVE"), timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
        self.assertIn("24", e.exception.details())

    def test_deadline_exceeded(self):
        with self.assertRaises(grpc.RpcError) as e:
            self.stub.ComputeStrategy(self.strategy(24, "ALGORITHM_EXHAUSTIVE"), timeout=0.05)
        self.assertEqual(e.exception.code(), grpc.StatusCode.DEADLINE_EXCEEDED)

    def test_health_check(self):
        health = STUBS["health_pb2_grpc"].HealthStub(self.channel)
        hp = STUBS["health_pb2"]
        r = health.Check(hp.HealthCheckRequest(service=SERVICE), timeout=10)
        self.assertEqual(r.status, hp.HealthCheckResponse.SERVING)
        r = health.Check(hp.HealthCheckRequest(service=""), timeout=10)
        self.assertEqual(r.status, hp.HealthCheckResponse.SERVING)
        with self.assertRaises(grpc.RpcError) as e:
            health.Check(hp.HealthCheckRequest(service="no.such.Service"), timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.NOT_FOUND)

    def test_reflection_lists_services_and_serves_the_schema(self):
        rp = STUBS["reflection_pb2"]
        refl = STUBS["reflection_pb2_grpc"].ServerReflectionStub(self.channel)
        responses = list(refl.ServerReflectionInfo(iter([
            rp.ServerReflectionRequest(list_services=""),
            rp.ServerReflectionRequest(file_containing_symbol=SERVICE)]), timeout=10))
        names = {s.name for s in responses[0].list_services_response.service}
        self.assertIn(SERVICE, names)
        self.assertIn("grpc.health.v1.Health", names)
        self.assertIn("grpc.reflection.v1alpha.ServerReflection", names)
        files = [descriptor_pb2.FileDescriptorProto.FromString(b)
                 for b in responses[1].file_descriptor_response.file_descriptor_proto]
        evasion = [f for f in files if f.package == "evasion.v1"]
        self.assertEqual(len(evasion), 1)
        methods = {m.name for m in evasion[0].service[0].method}
        self.assertEqual(methods, {"ComputeStrategy", "InterceptTime", "UpperBound",
                                   "CaptureTour", "PlanCapture", "ComputeStrategyBatch"})

    def test_one_log_line_per_request(self):
        before = [e for e in self.server.events() if e.get("event") == "request"]
        self.stub.InterceptTime(pb.InterceptTimeRequest(
            pursuer=pb.Point(x=0, y=0), evaders=[pb.Point(x=1, y=1), pb.Point(x=2, y=2)],
            speeds=[0.3, 0.4]), timeout=10)
        self.assertTrue(harness.wait_for(lambda: len(
            [e for e in self.server.events() if e.get("event") == "request"]) == len(before) + 1))
        line = [e for e in self.server.events() if e.get("event") == "request"][-1]
        self.assertEqual(line["method"], "InterceptTime")
        self.assertEqual(line["transport"], "grpc")
        self.assertEqual(line["n"], "2")
        self.assertEqual(line["status"], "OK")
        self.assertIn("algorithm", line)
        self.assertGreaterEqual(float(line["latency_ms"]), 0.0)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
