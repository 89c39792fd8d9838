#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The protocol cases real clients meet, against the real evasion-server binary, with Python
grpcio (raw bytes through identity serializers, and generated stubs) and urllib as clients:

- bytes that are no valid request message answer INVALID_ARGUMENT naming the message type,
  on every method, counted in evasion_requests_total and logged; valid bytes on the same
  raw path answer what the generated stubs parse;
- every error about one field carries that field: a google.rpc.BadRequest detail over
  gRPC, "field" in the HTTP body (curve_points, PlanCapture's method, EXACT planning over
  its evader limit, the response-size refusals, a JSON value of the wrong type);
- the metrics' algorithm labels after good and bad calls are never "", UNKNOWN or an enum
  name with its prefix, every method is counted, and docs/service.md's label table lists
  every method of the service.
"""

import json
import os
import re
import unittest

import grpc

import harness
from rss_guard import RssGuard

pb, pb_grpc, status_pb, details_pb = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "status_pb2", "error_details_pb2")
RSS_BOUND = 1 << 30

P = pb.Point
E3 = [P(x=1, y=2), P(x=-2, y=3.5), P(x=3, y=-1)]
# One small valid request per method, as (request, HTTP path).
VALID = {
    "ComputeStrategy": (pb.ComputeStrategyRequest(pursuer=P(), evaders=E3, u_min=0.2, u_max=0.6),
                        "/v1/strategy"),
    "InterceptTime": (pb.InterceptTimeRequest(pursuer=P(), evaders=E3, speeds=[0.3, 0.5, 0.4],
                                              include_intercepts=True), "/v1/intercept-time"),
    "UpperBound": (pb.UpperBoundRequest(n=12, u_min=0.2, u_max=0.6, area=100, delta_x=1,
                                        delta_y=1), "/v1/upper-bound"),
    "CaptureTour": (pb.CaptureTourRequest(pursuer=P(), evaders=E3, u_min=0.2, u_max=0.6,
                                          fast=[True, False, True]), "/v1/capture-tour"),
    "PlanCapture": (pb.PlanCaptureRequest(pursuers=[P()], evaders=E3, u_min=0.2, u_max=0.6),
                    "/v1/plan"),
}
RESPONSES = {"ComputeStrategy": pb.ComputeStrategyResponse,
             "InterceptTime": pb.InterceptTimeResponse, "UpperBound": pb.UpperBoundResponse,
             "CaptureTour": pb.CaptureTourResponse, "PlanCapture": pb.PlanCaptureResponse}
# Field 1, length-delimited, says 5 bytes follow but only 1 does: no message of any type.
MALFORMED = b"\x0a\x05\x01"


def bad_request_fields(error):
    """The field paths of the google.rpc.BadRequest detail of a grpc.RpcError."""
    for key, value in error.trailing_metadata() or ():
        if key == "grpc-status-details-bin":
            st = status_pb.Status.FromString(value)
            fields = []
            for d in st.details:
                br = details_pb.BadRequest()
                if d.Unpack(br):
                    fields += [v.field for v in br.field_violations]
            return fields
    return []


def without_timings(message):
    """`message` with every *_seconds field (measured, so different per call) cleared."""
    for field, value in message.ListFields():
        if field.name.endswith("_seconds"):
            message.ClearField(field.name)
        elif field.message_type is not None:
            items = value if field.label == field.LABEL_REPEATED else [value]
            for item in items:
                without_timings(item)
    return message


def evaders(n):
    return [P(x=1 + (i % 97) * 0.5, y=-3 + (i // 97) * 0.25) for i in range(n)]


def to_json(message):
    from google.protobuf import json_format
    return json_format.MessageToJson(message, preserving_proto_field_name=True)


# Each one-field error: (name, method, request, expected gRPC code, expected field).
FIELD_CASES = [
    ("curve_points 1", "UpperBound",
     pb.UpperBoundRequest(n=12, u_min=0.2, u_max=0.6, area=100, include_curve=True,
                          curve_points=1), grpc.StatusCode.INVALID_ARGUMENT, "curve_points"),
    ("curve_points without include_curve", "UpperBound",
     pb.UpperBoundRequest(n=12, u_min=0.2, u_max=0.6, area=100, curve_points=10),
     grpc.StatusCode.INVALID_ARGUMENT, "curve_points"),
    ("plan method 5", "PlanCapture",
     pb.PlanCaptureRequest(pursuers=[P()], evaders=E3, u_min=0.2, u_max=0.6, method=5),
     grpc.StatusCode.INVALID_ARGUMENT, "method"),
    ("plan EXACT with 20 evaders", "PlanCapture",
     pb.PlanCaptureRequest(pursuers=[P()], evaders=evaders(20), u_min=0.2, u_max=0.6,
                           method=pb.PLAN_METHOD_EXACT),
     grpc.StatusCode.RESOURCE_EXHAUSTED, "evaders"),
    ("plan EXACT with 20 evaders, two pursuers", "PlanCapture",
     pb.PlanCaptureRequest(pursuers=[P(), P(x=5)], evaders=evaders(20), u_min=0.2,
                           u_max=0.6, method=pb.PLAN_METHOD_EXACT),
     grpc.StatusCode.RESOURCE_EXHAUSTED, "evaders"),
    ("70,000 evaders with intercepts", "ComputeStrategy",
     pb.ComputeStrategyRequest(pursuer=P(), evaders=evaders(70000), u_min=0.2, u_max=0.6,
                               include_intercepts=True),
     grpc.StatusCode.RESOURCE_EXHAUSTED, "evaders"),
    ("UpperBound n 1e7 with include_curve", "UpperBound",
     pb.UpperBoundRequest(n=10_000_000, u_min=0.2, u_max=0.6, area=100, include_curve=True),
     grpc.StatusCode.RESOURCE_EXHAUSTED, "include_curve"),
    ("algorithm 99", "ComputeStrategy",
     pb.ComputeStrategyRequest(pursuer=P(), evaders=E3, u_min=0.2, u_max=0.6, algorithm=99),
     grpc.StatusCode.INVALID_ARGUMENT, "algorithm"),
]
HTTP_CODES = {grpc.StatusCode.INVALID_ARGUMENT: 400, grpc.StatusCode.RESOURCE_EXHAUSTED: 413}


class ProtocolTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = harness.Server().__enter__()
        cls.guard = RssGuard(cls.server.proc, RSS_BOUND).__enter__()
        opts = [("grpc.max_send_message_length", 8 << 20)]
        cls.channel = grpc.insecure_channel(cls.server.grpc_target(), options=opts)
        cls.stub = pb_grpc.EvasionServiceStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.guard.__exit__(None, None, None)
        cls.server.__exit__(None, None, None)
        assert cls.guard.tripped is None, cls.guard.tripped
        assert cls.server.proc.returncode == 0, cls.server.read_log()

    def raw(self, method):
        return self.channel.unary_unary(f"/evasion.v1.EvasionService/{method}",
                                        request_serializer=None, response_deserializer=None)

    def test_malformed_bytes_answer_invalid_argument_naming_the_type_on_every_method(self):
        for method in VALID:
            with self.subTest(method=method):
                before = harness.metric(harness.scrape(self.server), "evasion_requests_total",
                                        method=method, code="INVALID_ARGUMENT",
                                        transport="grpc")
                with self.assertRaises(grpc.RpcError) as e:
                    self.raw(method)(MALFORMED, timeout=10)
                self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
                want = f"evasion.v1.{method}Request"
                self.assertIn(f"is not a valid {want}", e.exception.details())
                after = harness.metric(harness.scrape(self.server), "evasion_requests_total",
                                       method=method, code="INVALID_ARGUMENT", transport="grpc")
                self.assertEqual(after - before, 1)
                logged = [ev for ev in self.server.events()
                          if ev.get("event") == "request" and ev.get("method") == method
                          and ev.get("status") == "INVALID_ARGUMENT"
                          and want in ev.get("message", "")]
                self.assertTrue(logged, self.server.read_log()[-2000:])

    def test_valid_bytes_on_the_raw_path_answer_the_generated_messages(self):
        for method, (request, _) in VALID.items():
            with self.subTest(method=method):
                raw = self.raw(method)(request.SerializeToString(), timeout=10)
                typed = getattr(self.stub, method)(request, timeout=10)
                parsed = RESPONSES[method].FromString(raw)
                self.assertEqual(without_timings(parsed), without_timings(typed))
        # Empty bytes are the all-defaults message: the handler's own validation answers.
        with self.assertRaises(grpc.RpcError) as e:
            self.raw("ComputeStrategy")(b"", timeout=10)
        self.assertEqual(e.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertNotIn("not a valid", e.exception.details())

    def test_every_one_field_error_carries_its_field_over_grpc_and_http(self):
        for name, method, request, code, field in FIELD_CASES:
            with self.subTest(case=name, transport="grpc"):
                with self.assertRaises(grpc.RpcError) as e:
                    getattr(self.stub, method)(request, timeout=30)
                self.assertEqual(e.exception.code(), code, e.exception.details())
                self.assertEqual(bad_request_fields(e.exception), [field],
                                 e.exception.details())
                self.assertIn(field, e.exception.details())
            with self.subTest(case=name, transport="http"):
                path = VALID[method][1]
                status, text, _ = harness.http("POST", self.server.url(path), to_json(request))
                body = json.loads(text)
                self.assertEqual(status, HTTP_CODES[code], text[:300])
                self.assertEqual(body["code"], code.name)
                self.assertEqual(body["field"], field, text[:300])

    def test_a_json_value_of_the_wrong_type_names_its_field(self):
        body = ('{"pursuer": {"x": 0, "y": 0}, "evaders": [{"x": 1, "y": "north"}], '
                '"u_min": 0.2, "u_max": 0.6}')
        status, text, _ = harness.http("POST", self.server.url("/v1/strategy"), body)
        self.assertEqual(status, 400, text)
        self.assertEqual(json.loads(text)["field"], "evaders[0].y", text)

    def test_metric_labels_are_never_empty_unknown_or_prefixed(self):
        calls = [(m, r) for m, (r, _) in VALID.items()] + [(m, r) for _, m, r, _, _ in FIELD_CASES]
        calls += [("PlanCapture", pb.PlanCaptureRequest(pursuers=[P()], evaders=E3, u_min=0.2,
                                                         u_max=0.6, method=pb.PLAN_METHOD_EXACT)),
                  ("PlanCapture", pb.PlanCaptureRequest(pursuers=[P()], evaders=evaders(30),
                                                         u_min=0.2, u_max=0.6)),
                  ("PlanCapture", pb.PlanCaptureRequest(u_min=2)),  # AUTO, refused
                  ("ComputeStrategy", pb.ComputeStrategyRequest(
                      pursuer=P(), evaders=E3, u_min=0.2, u_max=0.6,
                      algorithm=pb.ALGORITHM_GREEDY)),
                  ("ComputeStrategy", pb.ComputeStrategyRequest(u_min=3))]
        for method, request in calls:
            try:
                getattr(self.stub, method)(request, timeout=30)
            except grpc.RpcError:
                pass
            harness.http("POST", self.server.url(VALID[method][1]), to_json(request))
        for method in VALID:
            try:
                self.raw(method)(MALFORMED, timeout=10)
            except grpc.RpcError:
                pass
        # The batch stream, one call each way (its items count as ComputeStrategy).
        good, bad = VALID["ComputeStrategy"][0], pb.ComputeStrategyRequest(u_min=3)
        self.assertEqual(len(list(self.stub.ComputeStrategyBatch(iter([good, bad]),
                                                                 timeout=30))), 2)
        harness.http("POST", self.server.url("/v1/strategy:batch"), f"[{to_json(good)}]")
        samples = harness.scrape(self.server)
        algorithms = {dict(ls).get("algorithm") for (n, ls) in samples
                      if n.startswith("evasion_request_duration_seconds")}
        algorithms.discard(None)
        self.assertTrue(algorithms)
        allowed = {"EXACT", "SEQ_GREC", "GREEDY", "RANDOM_SAMPLING", "EXHAUSTIVE",
                   "HEURISTIC", "AUTO", "INVALID", "NONE"}
        self.assertLessEqual(algorithms, allowed)
        for label in ("EXACT", "GREEDY", "HEURISTIC", "AUTO", "INVALID", "NONE"):
            self.assertIn(label, algorithms)
        for (n, ls) in samples:
            for k, v in ls:
                self.assertNotIn(v, ("", "UNKNOWN", "PLAN_METHOD_UNSPECIFIED"), (n, k))
                self.assertFalse(v.startswith(("PLAN_METHOD_", "ALGORITHM_")), (n, k, v))
        service = pb.DESCRIPTOR.services_by_name["EvasionService"]
        for m in service.methods:
            self.assertGreater(harness.metric(samples, "evasion_requests_total", method=m.name),
                               0, m.name)

    def test_the_docs_label_table_lists_every_method_and_algorithm_label(self):
        with open(os.path.join(harness.REPO, "docs", "service.md")) as f:
            doc = f.read()
        section = doc[doc.index("## Metrics"):doc.index("## Logs")]
        labels = re.search(r"Method labels are[^\n]*\n(?:[^\n]+\n)*", section).group(0)
        for m in pb.DESCRIPTOR.services_by_name["EvasionService"].methods:
            self.assertIn(f"`{m.name}`", labels, m.name)
        for label in ("HEURISTIC", "AUTO", "INVALID", "NONE"):
            self.assertIn(f"`{label}`", section, label)


if __name__ == "__main__":
    unittest.main(verbosity=2)
