#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Health.Watch and shutdown against the real evasion-server binary, with Python grpcio as
the client: on SIGTERM every open Watch stream (on "" and on evasion.v1.EvasionService)
receives NOT_SERVING and then ends with OK, and the server exits in under 2 s although the
streams were open and --drain-seconds is 10; a Watch opened while the server runs sees
SERVING first, and one on an unknown name SERVICE_UNKNOWN (the stream stays open)."""

import queue
import signal
import threading
import time
import unittest

import grpc

import harness
from rss_guard import RssGuard

health_pb, health_grpc = harness.stub_modules("health_pb2", "health_pb2_grpc")
SERVICE = "evasion.v1.EvasionService"
ST = health_pb.HealthCheckResponse


def watch_into(stub, service, out):
    """Reads a Watch stream on `service` into `out` as ("status", n) items, then ("end", code)."""
    def run():
        call = stub.Watch(health_pb.HealthCheckRequest(service=service), timeout=20)
        try:
            for r in call:
                out.put(("status", r.status))
            out.put(("end", call.code()))
        except grpc.RpcError as e:
            out.put(("end", e.code()))
    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


def take(q, timeout=5):
    return q.get(timeout=timeout)


class HealthWatchTest(unittest.TestCase):
    def test_sigterm_sends_not_serving_to_every_watch_then_ends_it_and_exits_fast(self):
        with harness.Server("--drain-seconds", "10") as server, \
                RssGuard(server.proc, 1 << 30) as guard:
            channel = grpc.insecure_channel(server.grpc_target())
            stub = health_grpc.HealthStub(channel)
            streams = {name: queue.Queue() for name in ("", SERVICE, "no.such.Service")}
            threads = [watch_into(stub, name, q) for name, q in streams.items()]
            self.assertEqual(take(streams[""]), ("status", ST.SERVING))
            self.assertEqual(take(streams[SERVICE]), ("status", ST.SERVING))
            self.assertEqual(take(streams["no.such.Service"]), ("status", ST.SERVICE_UNKNOWN))
            time.sleep(0.3)  # the streams are idle now
            started = time.monotonic()
            server.proc.send_signal(signal.SIGTERM)
            for name in ("", SERVICE):
                self.assertEqual(take(streams[name]), ("status", ST.NOT_SERVING), name)
                self.assertEqual(take(streams[name]), ("end", grpc.StatusCode.OK), name)
            # A name never set stays SERVICE_UNKNOWN (said once more); its stream ends too.
            self.assertEqual(take(streams["no.such.Service"]), ("status", ST.SERVICE_UNKNOWN))
            self.assertEqual(take(streams["no.such.Service"]), ("end", grpc.StatusCode.OK))
            server.proc.wait(timeout=10)
            elapsed = time.monotonic() - started
            print(f"exit {elapsed:.2f} s after SIGTERM with 3 Watch streams open")
            self.assertLess(elapsed, 2.0)
            self.assertEqual(server.proc.returncode, 0)
            for t in threads:
                t.join(timeout=5)
            channel.close()
            stopped = server.find_event("stopped")
            self.assertIsNotNone(stopped, server.read_log())
            self.assertIsNone(server.find_event("drain_deadline_passed"), server.read_log())
        self.assertIsNone(guard.tripped, guard.tripped)

    def test_check_answers_and_unknown_names_are_not_found(self):
        with harness.Server() as server, RssGuard(server.proc, 1 << 30) as guard:
            with grpc.insecure_channel(server.grpc_target()) as channel:
                stub = health_grpc.HealthStub(channel)
                for name in ("", SERVICE):
                    r = stub.Check(health_pb.HealthCheckRequest(service=name), timeout=5)
                    self.assertEqual(r.status, ST.SERVING)
                with self.assertRaises(grpc.RpcError) as e:
                    stub.Check(health_pb.HealthCheckRequest(service="no.such.Service"), timeout=5)
                self.assertEqual(e.exception.code(), grpc.StatusCode.NOT_FOUND)
                self.assertIn("no.such.Service", e.exception.details())
        self.assertIsNone(guard.tripped, guard.tripped)


if __name__ == "__main__":
    unittest.main(verbosity=2)
