#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""gRPC keepalive policy against the real evasion-server binary: a client that pings every
10 s (Kubernetes' common advice), idle for 60 s, is never sent GOAWAY "too_many_pings"; its
connection stays READY and serves the next call. Takes about 65 s (bounded)."""

import threading
import time
import unittest

import grpc

import harness

STUBS = harness.load_stubs()
pb = STUBS["evasion_pb2"]

IDLE_SECONDS = 60


class KeepaliveTest(unittest.TestCase):
    def test_client_pinging_every_10s_keeps_its_connection_for_60s_idle(self):
        with harness.Server() as server:
            options = [("grpc.keepalive_time_ms", 10_000),
                       # The policy under test is the 10 s ping interval. The ack timeout
                       # is generous so that a loaded machine (a ping not acknowledged
                       # within 5 s while other jobs hold both cores) does not close the
                       # connection, which would look like a GOAWAY here.
                       ("grpc.keepalive_timeout_ms", 30_000),
                       ("grpc.keepalive_permit_without_calls", 1),
                       ("grpc.http2.max_pings_without_data", 0),
                       ("grpc.use_local_subchannel_pool", 1)]
            channel = grpc.insecure_channel(server.grpc_target(), options=options)
            states = []
            lock = threading.Lock()

            def seen(state):
                with lock:
                    states.append((time.monotonic(), state))

            stub = STUBS["evasion_pb2_grpc"].EvasionServiceStub(channel)
            request = pb.InterceptTimeRequest(pursuer=pb.Point(), evaders=[pb.Point(x=3, y=4)],
                                              speeds=[0.5])
            self.assertAlmostEqual(stub.InterceptTime(request, timeout=10).total_time, 14.0)
            # Subscribed once the call has made the channel READY: grpc delivers the state
            # at subscription (READY) on a thread of its own, possibly late; it once came
            # after the call when subscribed before it (the initial IDLE), which looked like
            # a change. Wait for that first report, then watch the idle minute.
            channel.subscribe(seen, try_to_connect=False)
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                with lock:
                    if states:
                        break
                time.sleep(0.05)
            time.sleep(IDLE_SECONDS)
            # A GOAWAY (too_many_pings) takes the channel out of READY (to IDLE, then
            # CONNECTING): any report other than READY.
            def left_ready():
                with lock:
                    seq = [s for _, s in states]
                if not seq:
                    return ["no state reported"]
                return [s for s in seq if s != grpc.ChannelConnectivity.READY]
            after = left_ready()
            self.assertEqual(after, [], f"connectivity changed while idle: {after}")
            self.assertAlmostEqual(stub.InterceptTime(request, timeout=10).total_time, 14.0)
            self.assertEqual(left_ready(), [])
            channel.unsubscribe(seen)
            channel.close()


if __name__ == "__main__":
    unittest.main(verbosity=2)
