#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""GET /v1/openapi.json against the real evasion-server binary: the served description is
docs/openapi.json; every path and method in it answers 200 to a small valid request whose
body uses only the schema's property names (with the schema's types and enum values), and
whose response uses only the response schema's names; the server advertises no /v1 route
the schema lacks; the description needs no token while the API does, and it declares
bearer security on exactly the operations that need a token."""

import json
import os
import sys
import tempfile
import unittest

import harness

# One small valid body per operationId. A path added to the schema without a sample here
# fails test_every_path_and_method_answers (so the new route gets exercised).
P = {"x": 0.0, "y": 0.0}
E = [{"x": 1.0, "y": 2.0}, {"x": -2.0, "y": 3.5}, {"x": 3.0, "y": -1.0}]
SAMPLES = {
    "ComputeStrategy": {"pursuer": P, "evaders": E, "u_min": 0.2, "u_max": 0.6,
                        "algorithm": "ALGORITHM_SEQ_GREC", "pursuit": "PURSUIT_MANHATTAN",
                        "seq_grec_max_passes": 2, "include_intercepts": True},
    "InterceptTime": {"pursuer": P, "evaders": E, "speeds": [0.3, 0.5, 0.4],
                      "include_intercepts": True},
    "UpperBound": {"n": 12, "u_min": 0.2, "u_max": 0.6, "area": 100.0, "delta_x": 1.0,
                   "delta_y": 1.0, "include_curve": True},
    "CaptureTour": {"pursuer": P, "evaders": E, "u_min": 0.2, "u_max": 0.6,
                    "fast": [True, False, True], "include_intercepts": True},
    "PlanCapture": {"pursuers": [P, {"x": 5.0, "y": 0.0}], "evaders": E, "u_min": 0.2,
                    "u_max": 0.6, "seed": "3"},
}
# A streaming operation (ComputeStrategyBatch, "(streaming inputs)" on its body): over HTTP
# the body is a JSON array of its schema's objects, the answer an array of its items.
SAMPLES["ComputeStrategyBatch"] = SAMPLES["ComputeStrategy"]

TYPES = {"number": (int, float), "integer": (int,), "boolean": (bool,), "string": (str,)}


class Schema:
    def __init__(self, doc):
        self.doc = doc

    def resolve(self, s):
        while "$ref" in s:
            ref = s["$ref"]
            assert ref.startswith("#/definitions/"), ref
            s = self.doc["definitions"][ref[len("#/definitions/"):]]
        return s

    def check(self, value, schema, where):
        """Fails unless `value` is an instance of `schema` (names, types, enum values)."""
        s = self.resolve(schema)
        kind = s.get("type", "object")
        if kind == "object":
            assert isinstance(value, dict), f"{where}: {value!r} is not an object"
            props = s.get("properties", {})
            for k, v in value.items():
                assert k in props, f"{where}: {k!r} is not a property of the schema ({sorted(props)})"
                self.check(v, props[k], f"{where}.{k}")
        elif kind == "array":
            assert isinstance(value, list), f"{where}: {value!r} is not an array"
            for i, v in enumerate(value):
                self.check(v, s["items"], f"{where}[{i}]")
        else:
            ok = TYPES[kind]
            if kind == "integer" or (kind == "number" and isinstance(value, bool)):
                assert not isinstance(value, bool), f"{where}: {value!r} is not {kind}"
            assert isinstance(value, ok), f"{where}: {value!r} is not {kind}"
            if "enum" in s:
                assert value in s["enum"], f"{where}: {value!r} not in {s['enum']}"
            if s.get("format") in ("int64", "uint64") and kind == "string":
                assert value.lstrip("-").isdigit(), f"{where}: {value!r} is not a 64-bit integer"


class OpenApiE2eTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="evasion-openapi-")
        cls.token_file = os.path.join(cls.dir, "tokens")
        with open(cls.token_file, "w") as f:
            f.write("tok-openapi-0123456789\n")
        cls.server = harness.Server().__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        assert cls.server.proc.returncode == 0, cls.server.read_log()

    def fetch(self, server=None):
        status, body, headers = harness.http("GET", (server or self.server).url("/v1/openapi.json"))
        self.assertEqual(status, 200, body)
        self.assertEqual(headers.get("Content-Type"), "application/json", headers)
        return body

    def test_the_served_description_is_the_committed_one(self):
        with open(os.path.join(harness.REPO, "docs", "openapi.json")) as f:
            self.assertEqual(self.fetch(), f.read())
        doc = json.loads(self.fetch())
        self.assertEqual(doc["swagger"], "2.0")

    def test_every_path_and_method_answers(self):
        doc = json.loads(self.fetch())
        schema = Schema(doc)
        seen = set()
        for path, item in doc["paths"].items():
            for method, op in item.items():
                name = op["operationId"]
                with self.subTest(path=path, method=method, operation=name):
                    self.assertIn(name, SAMPLES, f"no sample request for {name} ({path})")
                    seen.add(name)
                    body_params = [p for p in op["parameters"] if p["in"] == "body"]
                    self.assertEqual(len(body_params), 1, op["parameters"])
                    request = SAMPLES[name]
                    schema.check(request, body_params[0]["schema"], name + " request")
                    streaming = "(streaming inputs)" in body_params[0].get("description", "")
                    status, text, _ = harness.http(method.upper(), self.server.url(path),
                                                   json.dumps([request] if streaming
                                                              else request))
                    self.assertEqual(status, 200, f"{method.upper()} {path}: {text}")
                    answers = json.loads(text) if streaming else [json.loads(text)]
                    self.assertEqual(len(answers), 1, text)
                    schema.check(answers[0], op["responses"]["200"]["schema"],
                                 name + " response")
        self.assertEqual(seen, set(SAMPLES), "a sample for an operation the schema lacks")

    def test_a_property_the_schema_lacks_is_refused_as_described(self):
        # The check above means something: the server rejects names outside the schema,
        # with a status and a body that the description declares.
        doc = json.loads(self.fetch())
        schema = Schema(doc)
        responses = doc["paths"]["/v1/intercept-time"]["post"]["responses"]
        for body, field in ((dict(SAMPLES["InterceptTime"], not_in_schema=1), ""),
                            (dict(SAMPLES["InterceptTime"], speeds=[0.3, 0.5, 1.5]),
                             "speeds[2]")):
            status, text, _ = harness.http("POST", self.server.url("/v1/intercept-time"),
                                           json.dumps(body))
            self.assertEqual(status, 400, text)
            self.assertIn(str(status), responses)
            schema.check(json.loads(text), responses[str(status)]["schema"], "error")
            self.assertEqual(json.loads(text)["field"], field, text)

    def test_the_server_lists_no_v1_route_the_schema_lacks(self):
        # The 404 answer lists every path the server has (the route table, in order).
        doc = json.loads(self.fetch())
        status, text, _ = harness.http("GET", self.server.url("/v1/no-such-route"))
        self.assertEqual(status, 404, text)
        listed = json.loads(text)["message"].split("; see ", 1)[1].split(", ")
        v1 = {p for p in listed if p.startswith("/v1/")}
        self.assertEqual(v1, set(doc["paths"]) | {"/v1/openapi.json"})

    def test_only_get_and_no_token_needed(self):
        status, text, headers = harness.http("POST", self.server.url("/v1/openapi.json"), "{}")
        self.assertEqual(status, 405, text)
        self.assertEqual(headers.get("Allow"), "GET")
        with harness.Server("--auth-token-file", self.token_file) as secured:
            self.assertEqual(self.fetch(secured), self.fetch())
            status, text, _ = harness.http("POST", secured.url("/v1/intercept-time"),
                                           json.dumps(SAMPLES["InterceptTime"]))
            self.assertEqual(status, 401, text)
            doc = json.loads(self.fetch(secured))
            Schema(doc).check(json.loads(text), doc["paths"]["/v1/intercept-time"]["post"]
                              ["responses"]["401"]["schema"], "401")
            status, text, _ = harness.http(
                "POST", secured.url("/v1/intercept-time"), json.dumps(SAMPLES["InterceptTime"]),
                {"Authorization": "Bearer tok-openapi-0123456789",
                 "Content-Type": "application/json"})
            self.assertEqual(status, 200, text)

    def test_bearer_security_is_declared_on_every_operation_that_needs_a_token(self):
        doc = json.loads(self.fetch())
        self.assertEqual(doc["securityDefinitions"],
                         {"bearer": {"type": "apiKey", "in": "header", "name": "Authorization",
                                     "description": doc["securityDefinitions"]["bearer"]
                                     .get("description", "")}})
        self.assertIn("Bearer", doc["securityDefinitions"]["bearer"]["description"])
        # No document-wide requirement: a route that needs no token declares none.
        self.assertNotIn("security", doc)
        with harness.Server("--auth-token-file", self.token_file) as secured:
            for path, item in doc["paths"].items():
                for method, op in item.items():
                    with self.subTest(path=path, method=method):
                        # The declaration says what the server does: no token, 401.
                        status, text, _ = harness.http(method.upper(), secured.url(path),
                                                       json.dumps(SAMPLES[op["operationId"]]))
                        self.assertEqual(status, 401, text)
                        self.assertEqual(op.get("security"), [{"bearer": []}], op)
            # The routes outside the description need none.
            for path in ("/healthz", "/readyz", "/v1/openapi.json", "/"):
                status, text, _ = harness.http("GET", secured.url(path))
                self.assertEqual(status, 200, f"{path}: {text[:200]}")
                self.assertNotIn(path, doc["paths"])


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
