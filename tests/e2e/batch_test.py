#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""ComputeStrategyBatch through the real evasion-server binary (docs/service.md, "Batch
stream"): the gRPC stream (Python grpcio) answers 1,000 items in order, each the same as
the unary call; a bad item in the middle is an error item (code, message, BadRequest field,
the same as the unary call's) and the stream goes on; the item past --batch-max-items ends
the call with RESOURCE_EXHAUSTED; the deadline and cancellation end it; a client that
sends 10^4 items and reads none is held back (read-ahead bounded, server RSS bounded); the
items are counted in /metrics. HTTP POST /v1/strategy:batch as a JSON array and as ndjson,
with its whole-request errors (400 framing, 413 count and body). The CLI's
`strategy --input FILE.ndjson --server`, and its bad file (exit 2 naming the line)."""

import json
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import grpc

import harness
from rss_guard import RssGuard, rss_bytes

pb, pb_grpc, status_pb, details_pb = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "status_pb2", "error_details_pb2")
CLI = harness.CLI

MAX_ITEMS = 12000
READ_AHEAD = 4
MIB = 1 << 20


def scenario(i, n=None):
    """A small seeded scenario; every 7th uses SEQ_GREC (a worker), the rest EXACT."""
    d = harness.strategy_request(n if n is not None else 1 + i % 6, seed=i)
    if i % 7 == 3:
        d["algorithm"] = "ALGORITHM_SEQ_GREC"
    return d


def to_request(d):
    return pb.ComputeStrategyRequest(
        pursuer=pb.Point(**d["pursuer"]), evaders=[pb.Point(**e) for e in d["evaders"]],
        u_min=d["u_min"], u_max=d["u_max"], algorithm=d["algorithm"])


def bad_request():
    """u_min above u_max: INVALID_ARGUMENT naming a speed field."""
    d = harness.strategy_request(3, seed=99)
    d["u_min"] = 0.9
    return d


def timeless(x):
    """A response (message, JSON dict or item line) without compute_seconds, the one field
    that differs between two runs of the same scenario."""
    if isinstance(x, dict):
        return {k: timeless(v) for k, v in x.items() if k != "compute_seconds"}
    if isinstance(x, list):
        return [timeless(v) for v in x]
    if isinstance(x, pb.ComputeStrategyResponse):
        y = pb.ComputeStrategyResponse()
        y.CopyFrom(x)
        y.compute_seconds = 0
        return y
    return x


def field_of(status):
    for detail in status.details:
        bad = details_pb.BadRequest()
        if detail.Unpack(bad) and bad.field_violations:
            return bad.field_violations[0].field
    return ""


class BatchE2eTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = harness.Server("--workers", "2", "--batch-read-ahead", str(READ_AHEAD),
                                    "--batch-max-items", str(MAX_ITEMS),
                                    "--max-message-bytes", str(MIB)).__enter__()
        cls.channel = grpc.insecure_channel(cls.server.grpc_target())
        grpc.channel_ready_future(cls.channel).result(timeout=20)
        cls.stub = pb_grpc.EvasionServiceStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.server.__exit__(None, None, None)
        assert cls.server.proc.returncode == 0, cls.server.read_log()

    def unary_error(self, d):
        with self.assertRaises(grpc.RpcError) as caught:
            self.stub.ComputeStrategy(to_request(d), timeout=10)
        e = caught.exception
        rich = status_pb.Status()
        for key, value in e.trailing_metadata():
            if key == "grpc-status-details-bin":
                rich.ParseFromString(value)
        return e.code().value[0], e.details(), field_of(rich)

    def test_items_in_order_with_an_error_item_in_the_middle(self):
        before = harness.scrape(self.server)
        n, bad_at = 1000, 500
        dicts = [bad_request() if i == bad_at else scenario(i) for i in range(n)]
        items = list(self.stub.ComputeStrategyBatch((to_request(d) for d in dicts), timeout=60))
        self.assertEqual([it.index for it in items], list(range(n)))
        for i, it in enumerate(items):
            if i == bad_at:
                self.assertEqual(it.WhichOneof("outcome"), "error")
                code, message, field = self.unary_error(dicts[i])
                self.assertEqual(it.error.code, code)  # INVALID_ARGUMENT
                self.assertEqual(it.error.code, grpc.StatusCode.INVALID_ARGUMENT.value[0])
                self.assertEqual(it.error.message, message)
                self.assertEqual(field_of(it.error), field)
                self.assertIn(field, ("u_min", "u_max"))
                continue
            self.assertEqual(it.WhichOneof("outcome"), "result", it.error.message)
            if i % 50 == 0 or i % 7 == 3 and i < 100:
                # The other way: the same scenario as a unary call.
                unary = self.stub.ComputeStrategy(to_request(dicts[i]), timeout=10)
                self.assertEqual(timeless(it.result), timeless(unary), i)
        after = harness.scrape(self.server)
        items_ok = harness.metric(after, "evasion_batch_items_total", transport="grpc", code="OK") - \
            harness.metric(before, "evasion_batch_items_total", transport="grpc", code="OK")
        items_bad = harness.metric(after, "evasion_batch_items_total", transport="grpc",
                                   code="INVALID_ARGUMENT") - \
            harness.metric(before, "evasion_batch_items_total", transport="grpc",
                           code="INVALID_ARGUMENT")
        self.assertEqual((items_ok, items_bad), (n - 1, 1))
        calls = harness.metric(after, "evasion_requests_total", method="ComputeStrategyBatch",
                               transport="grpc", code="OK") - \
            harness.metric(before, "evasion_requests_total", method="ComputeStrategyBatch",
                           transport="grpc", code="OK")
        self.assertEqual(calls, 1)

    def test_the_item_past_the_limit_ends_the_call(self):
        received = []
        with self.assertRaises(grpc.RpcError) as caught:
            for it in self.stub.ComputeStrategyBatch(
                    (to_request(scenario(i, n=1)) for i in range(MAX_ITEMS + 100)), timeout=60):
                received.append(it.index)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
        self.assertIn("--batch-max-items", caught.exception.details())
        self.assertEqual(received, list(range(MAX_ITEMS)))  # every item before it, in order

    def test_the_deadline_ends_the_call(self):
        def slow():
            for i in range(100):
                yield to_request(scenario(i))
                time.sleep(0.05)

        received = []
        t0 = time.monotonic()
        with self.assertRaises(grpc.RpcError) as caught:
            for it in self.stub.ComputeStrategyBatch(slow(), timeout=0.6):
                received.append(it.index)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.DEADLINE_EXCEEDED)
        self.assertLess(time.monotonic() - t0, 5.0)
        self.assertGreater(len(received), 0)
        self.assertEqual(received, list(range(len(received))))
        self.assertTrue(harness.wait_for(lambda: any(
            e.get("method") == "ComputeStrategyBatch" and e.get("status") == "DEADLINE_EXCEEDED"
            for e in self.server.events()), timeout=10), "no DEADLINE_EXCEEDED batch log line")

    def test_cancellation_ends_the_call(self):
        stop = threading.Event()

        def endless():
            i = 0
            while not stop.is_set() and i < 100000:
                yield to_request(scenario(i))
                i += 1

        call = self.stub.ComputeStrategyBatch(endless(), timeout=60)
        got = [next(call).index for _ in range(5)]
        self.assertEqual(got, [0, 1, 2, 3, 4])
        call.cancel()
        stop.set()
        self.assertEqual(call.code(), grpc.StatusCode.CANCELLED)
        self.assertTrue(harness.wait_for(lambda: any(
            e.get("method") == "ComputeStrategyBatch" and e.get("status") == "CANCELLED"
            for e in self.server.events()), timeout=10), "no CANCELLED batch log line")
        self.assertTrue(harness.wait_for(lambda: harness.metric(
            harness.scrape(self.server), "evasion_requests_in_flight", transport="grpc") == 0,
            timeout=10))

    def test_a_client_that_reads_nothing_is_held_back(self):
        # 10^4 items of 100 evaders (about 2 KB each, 20 MB in all), none read: the server
        # holds READ_AHEAD of them and HTTP/2 flow control stops the rest at the client.
        total = 10000
        sent = [0]
        payload = to_request(scenario(1, n=100))

        def items():
            for _ in range(total):
                sent[0] += 1
                yield payload

        base = rss_bytes(self.server.proc.pid)
        with RssGuard(self.server.proc, base + 512 * MIB) as guard:
            call = self.stub.ComputeStrategyBatch(items(), timeout=120)
            # Wait (at most 20 s) until the sender has stood still for a whole second.
            first, held, end = -1, 0, time.monotonic() + 20
            while time.monotonic() < end:
                first = sent[0]
                time.sleep(1.0)
                held = sent[0]
                if held == first:
                    break
            grown = rss_bytes(self.server.proc.pid) - base
            print(f"[batch] unread stream: {held} of {total} items left the client, "
                  f"server RSS +{grown / MIB:.1f} MiB", file=sys.stderr)
            self.assertEqual(held, first, "the client kept sending while nothing was read")
            self.assertLess(held, total // 2, f"{held} of {total} items left the client")
            self.assertLess(grown, 64 * MIB, f"server RSS grew {grown} bytes")
            # Reading resumes the stream: every item, in order.
            indices = [it.index for it in call]
            self.assertEqual(indices, list(range(total)))
        self.assertIsNone(guard.tripped)

    def test_http_json_array_and_ndjson(self):
        dicts = [scenario(i) for i in range(40)]
        dicts[17] = bad_request()
        status, body, headers = harness.http("POST", self.server.url("/v1/strategy:batch"),
                                             json.dumps(dicts))
        self.assertEqual(status, 200, body)
        self.assertTrue(headers["Content-Type"].startswith("application/json"))
        items = json.loads(body)
        self.assertEqual([it["index"] for it in items], [str(i) for i in range(40)])
        _, unary_bad, _ = harness.http("POST", self.server.url("/v1/strategy"),
                                       json.dumps(dicts[17]))
        self.assertEqual(items[17], {"index": "17", "error": json.loads(unary_bad)})
        self.assertIn(items[17]["error"]["field"], ("u_min", "u_max"))
        for i in (0, 3, 39):
            _, unary, _ = harness.http("POST", self.server.url("/v1/strategy"),
                                       json.dumps(dicts[i]))
            self.assertEqual(timeless(items[i]["result"]), timeless(json.loads(unary)))
        # ndjson in, ndjson out; blank lines are skipped, a bad line is its item's error.
        text = "\n".join(json.dumps(d) for d in dicts[:5]) + "\n\n{\"u_max\": \n"
        status, body, headers = harness.http("POST", self.server.url("/v1/strategy:batch"),
                                             text, {"Content-Type": "application/x-ndjson"})
        self.assertEqual(status, 200, body)
        self.assertEqual(headers["Content-Type"], "application/x-ndjson")
        lines = [json.loads(line) for line in body.splitlines()]
        self.assertEqual([it["index"] for it in lines], [str(i) for i in range(6)])
        self.assertEqual(timeless(lines[:5]), timeless(items[:5]))
        self.assertEqual(lines[5]["error"]["code"], "INVALID_ARGUMENT")
        self.assertIn("line 7", lines[5]["error"]["message"])

    def test_http_whole_request_errors(self):
        url = self.server.url("/v1/strategy:batch")
        for bad in ["{}", "[{}, ", "[{}] tail", "[{\"a\": \"b}]"]:
            status, body, _ = harness.http("POST", url, bad)
            self.assertEqual(status, 400, bad)
            err = json.loads(body)
            self.assertEqual(err["code"], "INVALID_ARGUMENT")
            self.assertIn("at byte", err["message"])
            self.assertEqual(err["field"], "")
        status, body, _ = harness.http("POST", url, "[" + ",".join(["{}"] * (MAX_ITEMS + 1)) + "]")
        self.assertEqual(status, 413, body)
        self.assertEqual(json.loads(body)["code"], "RESOURCE_EXHAUSTED")
        self.assertIn("--batch-max-items", json.loads(body)["message"])
        status, body, _ = harness.http("POST", url, "[" + " " * (MIB + 10) + "]")
        self.assertEqual(status, 413, body)
        self.assertEqual(json.loads(body)["code"], "RESOURCE_EXHAUSTED")
        status, body, _ = harness.http("POST", url, "[]")
        self.assertEqual((status, body), (200, "[]"))

    def test_cli_input_ndjson(self):
        dicts = [scenario(i) for i in range(30)]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "sweep.ndjson")
            with open(path, "w") as f:
                f.write("\n".join(json.dumps(d) for d in dicts) + "\n")
            remote = subprocess.run([CLI, "--server", self.server.grpc_target(), "strategy",
                                     "--input", path], capture_output=True, text=True,
                                    timeout=60)
            self.assertEqual(remote.returncode, 0, remote.stderr)
            lines = [json.loads(line) for line in remote.stdout.splitlines()]
            self.assertEqual([it["index"] for it in lines], [str(i) for i in range(30)])
            # The other way: the same file in-process, and the HTTP batch.
            local = subprocess.run([CLI, "strategy", "--input", path], capture_output=True,
                                   text=True, timeout=60)
            self.assertEqual(local.returncode, 0, local.stderr)
            self.assertEqual(timeless([json.loads(line) for line in local.stdout.splitlines()]),
                             timeless(lines))
            _, body, _ = harness.http("POST", self.server.url("/v1/strategy:batch"),
                                      json.dumps(dicts))
            self.assertEqual(timeless(lines), timeless(json.loads(body)))
            # A bad item is its error line; the exit status is its code's (2).
            with open(path, "a") as f:
                f.write(json.dumps(bad_request()) + "\n")
            mixed = subprocess.run([CLI, "--server", self.server.grpc_target(), "strategy",
                                    "--input", path], capture_output=True, text=True, timeout=60)
            self.assertEqual(mixed.returncode, 2)
            self.assertEqual(len(mixed.stdout.splitlines()), 31)
            self.assertEqual(json.loads(mixed.stdout.splitlines()[30])["error"]["code"],
                             "INVALID_ARGUMENT")
            self.assertEqual(len(mixed.stderr.strip().splitlines()), 1, mixed.stderr)
            self.assertIn("1 of 31 items failed; the first, line 31", mixed.stderr)
            # A line that is no request: exit 2, one line naming it, nothing sent.
            with open(path, "a") as f:
                f.write("{\"u_max\": oops}\n")
            bad = subprocess.run([CLI, "--server", self.server.grpc_target(), "strategy",
                                  "--input", path], capture_output=True, text=True, timeout=60)
            self.assertEqual(bad.returncode, 2)
            self.assertEqual(bad.stdout, "")
            self.assertEqual(len(bad.stderr.strip().splitlines()), 1, bad.stderr)
            self.assertIn("line 32", bad.stderr)


if __name__ == "__main__":
    unittest.main()
