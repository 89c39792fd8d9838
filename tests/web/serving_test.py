#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""GET / and the playground's files from the real evasion-server binary, without a
browser: the embedded bytes, content types, the Content-Security-Policy and nosniff, and
JSON 404/405 answers for every other path (so the page does not shadow the API)."""

import json
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tests", "e2e"))
import harness  # noqa: E402

FILES = {"/": ("index.html", "text/html"), "/index.html": ("index.html", "text/html"),
         "/playground.js": ("playground.js", "text/javascript"),
         "/playground.css": ("playground.css", "text/css"),
         "/favicon.svg": ("favicon.svg", "image/svg+xml")}


class WebServingTest(harness.ServerTest):

    def test_every_file_is_served_byte_for_byte_with_a_strict_policy(self):
        for path, (name, content_type) in FILES.items():
            status, body, headers = harness.http("GET", self.server.url(path))
            self.assertEqual(status, 200, path)
            with open(os.path.join(REPO, "web", name), encoding="utf-8") as f:
                self.assertEqual(body, f.read(), path)
            self.assertTrue(headers["Content-Type"].startswith(content_type), (path, headers))
            csp = headers["Content-Security-Policy"]
            for directive in ["default-src 'none'", "script-src 'self'", "style-src 'self'",
                              "connect-src 'self'", "frame-ancestors 'none'"]:
                self.assertIn(directive, csp, path)
            self.assertNotIn("unsafe", csp)
            self.assertEqual(headers["X-Content-Type-Options"], "nosniff", path)

    def test_a_query_string_serves_the_page(self):
        status, body, headers = harness.http("GET", self.server.url("/?example=1"))
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/html"))
        self.assertIn('data-role="total-time"', body)

    def test_other_paths_keep_their_json_answers(self):
        for path in ["/no-such-page", "/web/index.html", "/../CMakeLists.txt", "/assets.cmake"]:
            status, body, headers = harness.http("GET", self.server.url(path))
            self.assertEqual(status, 404, path)
            self.assertTrue(headers["Content-Type"].startswith("application/json"), path)
            self.assertEqual(json.loads(body)["code"], "NOT_FOUND", path)
        status, body, headers = harness.http("GET", self.server.url("/v1/strategy"))
        self.assertEqual(status, 405, body)
        self.assertEqual(headers.get("Allow"), "POST")
        status, body, _ = harness.http("GET", self.server.url("/healthz"))
        self.assertEqual((status, json.loads(body)["status"]), (200, "SERVING"))
        status, body, headers = harness.http("POST", self.server.url("/"), "{}")
        self.assertEqual(status, 405, body)
        self.assertEqual(headers.get("Allow"), "GET")
        self.assertEqual(json.loads(body)["code"], "UNIMPLEMENTED")


if __name__ == "__main__":
    unittest.main(verbosity=2)
