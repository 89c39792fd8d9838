# SPDX-License-Identifier: Apache-2.0
"""evasion_client against the real server: answers, errors with their field, numpy input,
TLS and tokens, the async client, the retry service config, and compute_many."""

import asyncio
import dataclasses
import json
import os
import random
import subprocess
from concurrent import futures

import grpc
import numpy as np
import pytest

import evasion_client as ec
from evasion_client import _proto
from evasion_client._proto import evasion as pb

from conftest import CLI, TOKEN

EVADERS = [(1.0, 2.0), (-1.0, 3.0), (2.5, 0.5), (-3.0, 1.25)]


def layout(n, seed):
    rnd = random.Random(seed)
    return [(rnd.uniform(-10, 10), rnd.uniform(-10, 10)) for _ in range(n)]


def same(a, b):
    """Equal answers but for the server-side time they took."""
    return dataclasses.replace(a, compute_seconds=0.0) == dataclasses.replace(
        b, compute_seconds=0.0)


def cli(subcommand, request, *args):
    """The CLI's JSON answer for a request (dict in proto3 JSON), in-process or --server."""
    out = subprocess.run([CLI, *args, subcommand, "--input", "-"], input=json.dumps(request),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def as_json_points(points):
    return [{"x": x, "y": y} for x, y in points]


# --- answers equal the CLI's ------------------------------------------------------------

@pytest.mark.parametrize("algorithm", ["EXACT", "SEQ_GREC", "GREEDY", "RANDOM_SAMPLING"])
def test_compute_strategy_equals_the_cli_in_process(target, algorithm):
    evaders = layout(7, seed=3)
    request = {"pursuer": {"x": 0.5, "y": -1}, "evaders": as_json_points(evaders),
               "u_min": 0.2, "u_max": 0.6, "algorithm": f"ALGORITHM_{algorithm}", "seed": "5"}
    want = cli("strategy", request)
    with ec.Client(target) as c:
        got = c.compute_strategy(evaders, 0.2, 0.6, pursuer=(0.5, -1), algorithm=algorithm,
                                 seed=5)
    assert list(got.speeds) == want["speeds"]
    assert got.total_time == want["total_time"]
    assert got.algorithm_used.wire() == want["algorithm_used"]
    assert got.proven_optimal == want.get("proven_optimal", False)
    assert [(i.point, i.evader_index) for i in got.intercepts] == [
        ((w["point"]["x"], w["point"]["y"]), w.get("evader_index", 0))
        for w in want["intercepts"]]
    assert isinstance(got, ec.StrategyResult) and isinstance(got.speeds, tuple)
    with pytest.raises(Exception):
        got.total_time = 0.0  # frozen


def test_intercept_time_at_the_strategy_speeds_gives_its_total_time(target):
    """Two computations of one number: ComputeStrategy's total time, and InterceptTime's
    simulation of the schedule at the speeds it chose."""
    evaders = layout(9, seed=11)
    with ec.Client(target) as c:
        s = c.compute_strategy(evaders, 0.25, 0.7)
        t = c.intercept_time(evaders, s.speeds, u_min=0.25, u_max=0.7)
    assert t.total_time == pytest.approx(s.total_time, rel=1e-12)
    assert len(t.intercepts) == 9
    assert t.intercepts[-1].time == pytest.approx(t.total_time, rel=1e-12)


def test_upper_bound_capture_tour_and_plan_equal_the_cli(target):
    with ec.Client(target) as c:
        ub = c.upper_bound(200, 0.2, 0.6, 100.0, delta_x=1.0, delta_y=2.0, n_max=50,
                           include_curve=True, curve_points=5)
        evaders = layout(8, seed=2)
        fast = [i % 2 == 0 for i in range(8)]
        tour = c.capture_tour(evaders, 0.2, 0.6, fast)
        plan = c.plan_capture([(0, 0), (5, 0)], evaders, 0.2, 0.6, method="heuristic", seed=1)
    want = cli("upper-bound", {"n": 200, "u_min": 0.2, "u_max": 0.6, "area": 100,
                               "delta_x": 1, "delta_y": 2, "n_max": 50, "include_curve": True,
                               "curve_points": 5})
    assert ub.bound == want["bound"] and ub.n_max_star == want["n_max_star"]
    assert ub.at_n_max is not None and ub.at_n_max.n_max == 50
    assert ub.at_n_max.total == want["at_n_max"]["total"]
    assert [p.n_max for p in ub.curve] == [w.get("n_max", 0) for w in want["curve"]]
    assert ub.bound == ub.at_star.total
    want = cli("capture-tour", {"evaders": as_json_points(evaders), "u_min": 0.2,
                                "u_max": 0.6, "fast": fast})
    assert list(tour.order) == want["order"] and tour.total_time == want["total_time"]
    assert tour.total_time == pytest.approx(tour.t_fast + tour.t_transition + tour.t_slow)
    assert tour.simulated_total_time == pytest.approx(tour.total_time, rel=1e-9)
    want = cli("plan", {"pursuers": as_json_points([(0, 0), (5, 0)]),
                        "evaders": as_json_points(evaders), "u_min": 0.2, "u_max": 0.6,
                        "method": "PLAN_METHOD_HEURISTIC", "seed": "1"})
    assert plan.makespan == want["makespan"]
    assert plan.method_used is ec.PlanMethod.HEURISTIC
    assert plan.makespan == max(p.total_time for p in plan.plans)
    assert sorted(i for p in plan.plans for i in p.order) == list(range(8))


def test_health_is_serving(target):
    with ec.Client(target) as c:
        assert c.health() == "SERVING"


# --- plain Python values and numpy in -----------------------------------------------------

def test_numpy_points_and_speeds_give_the_same_answer_as_tuples(target):
    evaders = layout(6, seed=8)
    arr = np.array(evaders, dtype=np.float64)
    with ec.Client(target) as c:
        a = c.compute_strategy(evaders, 0.2, 0.6, algorithm=ec.Algorithm.SEQ_GREC)
        b = c.compute_strategy(arr, np.float64(0.2), np.float64(0.6), algorithm="seq-grec",
                               pursuer=np.zeros(2))
        t = c.intercept_time(arr, np.array(a.speeds))
    assert same(a, b)
    assert t.total_time == pytest.approx(a.total_time, rel=1e-12)


@pytest.mark.parametrize("evaders, field", [
    (np.zeros((3, 3)), "evaders"),
    ([(1, 2), (3,)], "evaders[1]"),
    ([(1, 2), ("a", 3)], "evaders[1].x"),
    ("12", "evaders"),
])
def test_input_that_is_not_points_is_refused_before_sending(evaders, field):
    c = ec.Client("127.0.0.1:1")  # nothing listens: a call would fail UNAVAILABLE
    with pytest.raises(ec.InvalidArgument) as e:
        c.compute_strategy(evaders, 0.2, 0.6)
    assert e.value.field == field and isinstance(e.value, ValueError)
    with pytest.raises(ec.InvalidArgument) as e:
        c.compute_strategy([(1, 2)], 0.2, 0.6, algorithm="FASTEST")
    assert e.value.field == "algorithm" and "SEQ_GREC" in e.value.message
    c.close()


def test_capture_tour_time_limit_is_sent_and_checked_by_the_server(target):
    evaders = layout(8, seed=3)
    fast = [i % 3 == 0 for i in range(8)]
    with ec.Client(target) as c:
        budgeted = c.capture_tour(evaders, 0.2, 0.6, fast, time_limit_seconds=2.0)
        with pytest.raises(ec.InvalidArgument) as e:
            c.capture_tour(evaders, 0.2, 0.6, fast, time_limit_seconds=-1.0)
    assert e.value.field == "time_limit_seconds"
    assert "time_limit_seconds must be in [0, 86400] (got -1)" in e.value.message
    # 8 evaders: both groups are small enough for the exact solver, which ignores the
    # budget, so the tour is the CLI's without one.
    want = cli("capture-tour", {"evaders": as_json_points(evaders), "u_min": 0.2,
                                "u_max": 0.6, "fast": fast})
    assert list(budgeted.order) == want["order"]
    assert budgeted.total_time == want["total_time"]


# --- errors carry the code, the message and the field -------------------------------------

def test_u_max_over_one_is_invalid_argument_naming_u_max(target):
    with ec.Client(target) as c:
        with pytest.raises(ec.InvalidArgument) as e:
            c.compute_strategy([(1, 2)], 0.2, 1.2)
    err = e.value
    assert err.code == grpc.StatusCode.INVALID_ARGUMENT
    assert err.field == "u_max"
    assert err.message == "u_max must be < 1 (got 1.2)"
    assert str(err) == "INVALID_ARGUMENT: u_max must be < 1 (got 1.2) (field u_max)"
    assert isinstance(err.__cause__, grpc.RpcError)


def test_a_field_inside_a_list_is_named_with_its_index(target):
    with ec.Client(target) as c:
        with pytest.raises(ec.InvalidArgument) as e:
            c.intercept_time([(1, 2), (2, 3)], [0.5, 1.5])
    assert e.value.field == "speeds[1]", e.value


def test_no_server_is_unavailable_after_the_retries():
    with ec.Client("127.0.0.1:1", timeout=10) as c:
        with pytest.raises(ec.Unavailable) as e:
            c.health()
    assert e.value.code == grpc.StatusCode.UNAVAILABLE and e.value.field == ""


def test_a_deadline_too_short_for_the_work_is_deadline_exceeded(target):
    evaders = layout(2000, seed=4)
    with ec.Client(target) as c:
        with pytest.raises(ec.DeadlineExceeded):
            c.compute_strategy(evaders, 0.2, 0.6, algorithm="RANDOM_SAMPLING", delta=0.001,
                               timeout=0.001)


# --- TLS and the bearer token -------------------------------------------------------------

def test_tls_with_the_right_token_succeeds_as_plaintext_does(target, tls_server, pki):
    ca = os.path.join(pki, "ca.pem")
    with ec.Client(f"localhost:{tls_server.grpc_port}", token=TOKEN, tls=ca) as c:
        got = c.compute_strategy(EVADERS, 0.2, 0.6)
    with ec.Client(target) as c:
        assert same(got, c.compute_strategy(EVADERS, 0.2, 0.6))
    with open(ca, "rb") as f:
        pem = f.read()
    with ec.Client(f"127.0.0.1:{tls_server.grpc_port}", token=TOKEN,
                   tls=ec.TLS(root_certificates=pem)) as c:
        assert c.compute_strategy(EVADERS, 0.2, 0.6).speeds == got.speeds
        assert c.health() == "SERVING"


@pytest.mark.parametrize("token", [None, "tok-wrong-0000000000"])
def test_a_missing_or_wrong_token_is_unauthenticated(tls_server, pki, token):
    with ec.Client(f"localhost:{tls_server.grpc_port}", token=token,
                   tls=os.path.join(pki, "ca.pem")) as c:
        with pytest.raises(ec.Unauthenticated) as e:
            c.compute_strategy(EVADERS, 0.2, 0.6)
    assert e.value.code == grpc.StatusCode.UNAUTHENTICATED


def test_a_server_from_another_ca_is_not_trusted(tls_server, pki):
    with ec.Client(f"localhost:{tls_server.grpc_port}", token=TOKEN, timeout=5,
                   tls=os.path.join(pki, "ca2.pem")) as c:
        with pytest.raises(ec.Unavailable):
            c.compute_strategy(EVADERS, 0.2, 0.6)


def test_mutual_tls_with_a_client_certificate(mtls_server, pki):
    p = lambda n: os.path.join(pki, n)  # noqa: E731
    tls = ec.TLS(root_certificates=p("ca.pem"), certificate_chain=p("client.pem"),
                 private_key=p("client.key"))
    with ec.Client(f"localhost:{mtls_server.grpc_port}", tls=tls) as c:
        assert len(c.compute_strategy(EVADERS, 0.2, 0.6).speeds) == 4
    with ec.Client(f"localhost:{mtls_server.grpc_port}", tls=p("ca.pem"), timeout=5) as c:
        with pytest.raises(ec.Unavailable):  # no client certificate: the handshake fails
            c.compute_strategy(EVADERS, 0.2, 0.6)


def test_tls_files_that_cannot_be_read_name_themselves():
    with pytest.raises(ValueError, match="root_certificates"):
        ec.Client("localhost:1", tls="/nonexistent/ca.pem")


# --- the retry service config -------------------------------------------------------------

def test_the_channel_has_the_retry_service_config():
    c = ec.Client("127.0.0.1:1")
    options = dict(c.channel_options)
    assert options["grpc.enable_retries"] == 1
    config = json.loads(options["grpc.service_config"])
    policy = config["methodConfig"][0]["retryPolicy"]
    assert policy["retryableStatusCodes"] == ["UNAVAILABLE"]
    assert policy["maxAttempts"] == 5 and policy["initialBackoff"] == "0.1s"
    names = [n["service"] for n in config["methodConfig"][0]["name"]]
    assert names == ["evasion.v1.EvasionService", "grpc.health.v1.Health"]
    c.close()


def add_servicer(servicer, server, service="evasion.v1.EvasionService"):
    """Serves the methods of `service` that `servicer` defines (gRPC answers UNIMPLEMENTED
    for the others), with the schema's message classes."""
    handlers = {}
    for name, kind, request, response in _proto.methods(service):
        if hasattr(servicer, name):
            handlers[name] = getattr(grpc, f"{kind}_rpc_method_handler")(
                getattr(servicer, name), request_deserializer=request.FromString,
                response_serializer=response.SerializeToString)
    server.add_generic_rpc_handlers((grpc.method_handlers_generic_handler(service, handlers),))


class _Flaky:
    """Answers UNAVAILABLE `failures` times, then a fixed answer; INVALID_ARGUMENT for
    u_max >= 1 (never retried). Counts the attempts it sees."""

    def __init__(self, failures):
        self.failures = failures
        self.attempts = 0

    def ComputeStrategy(self, request, context):
        self.attempts += 1
        if request.u_max >= 1:
            context.abort(grpc.StatusCode.INVALID_ARGUMENT, "u_max must be < 1")
        if self.attempts <= self.failures:
            context.abort(grpc.StatusCode.UNAVAILABLE, "shed")
        return pb.ComputeStrategyResponse(speeds=[0.5], total_time=2.0)


@pytest.mark.parametrize("make", [ec.Client, ec.AsyncClient])
def test_unavailable_is_retried_with_backoff_and_other_codes_are_not(make):
    """The retry policy at work, against a stand-in grpcio server (the real one cannot be
    made to shed a given call): 3 UNAVAILABLE then OK is one successful call of 4
    attempts; INVALID_ARGUMENT is one attempt."""
    flaky = _Flaky(failures=3)
    server = grpc.server(futures.ThreadPoolExecutor(max_workers=2))
    add_servicer(flaky, server)
    port = server.add_insecure_port("127.0.0.1:0")
    server.start()
    try:
        async def run_async():
            async with make(f"127.0.0.1:{port}", timeout=10) as c:
                r = await c.compute_strategy([(1, 2)], 0.2, 0.6)
                with pytest.raises(ec.InvalidArgument):
                    await c.compute_strategy([(1, 2)], 0.2, 1.5)
                return r

        if make is ec.AsyncClient:
            result = asyncio.run(run_async())
        else:
            with make(f"127.0.0.1:{port}", timeout=10) as c:
                result = c.compute_strategy([(1, 2)], 0.2, 0.6)
                with pytest.raises(ec.InvalidArgument):
                    c.compute_strategy([(1, 2)], 0.2, 1.5)
        assert result.speeds == (0.5,) and result.total_time == 2.0
        assert flaky.attempts == 4 + 1
        flaky.attempts, flaky.failures = 0, 5  # more than maxAttempts: UNAVAILABLE surfaces
        with ec.Client(f"127.0.0.1:{port}", timeout=10) as c:
            with pytest.raises(ec.Unavailable):
                c.compute_strategy([(1, 2)], 0.2, 0.6)
        assert flaky.attempts == 5
    finally:
        server.stop(None)


# --- the async client ---------------------------------------------------------------------

def test_the_async_client_answers_as_the_blocking_one(target):
    evaders = layout(10, seed=21)
    with ec.Client(target) as c:
        want = c.compute_strategy(evaders, 0.2, 0.6, algorithm="SEQ_GREC")
        want_ub = c.upper_bound(50, 0.2, 0.6, 10.0)

    async def main():
        async with ec.AsyncClient(target) as c:
            got = await asyncio.gather(
                *[c.compute_strategy(evaders, 0.2, 0.6, algorithm="SEQ_GREC")
                  for _ in range(8)])
            ub = await c.upper_bound(50, 0.2, 0.6, 10.0)
            health = await c.health()
            with pytest.raises(ec.InvalidArgument) as e:
                await c.compute_strategy([(1, 2)], 0.2, 1.2)
            return got, ub, health, e.value

    got, ub, health, err = asyncio.run(main())
    assert all(g.speeds == want.speeds and g.total_time == want.total_time for g in got)
    assert ub.bound == want_ub.bound and health == "SERVING"
    assert err.field == "u_max"
