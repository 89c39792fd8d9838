# SPDX-License-Identifier: Apache-2.0
"""The compose integration suite: runs in the `tests` service of deploy/compose.yaml, next
to three server replicas (DNS name `server`), the HAProxy balancer (`lb`) and Prometheus.

    stack_test.py checks    answers through the balancer (gRPC, HTTP) and dns:///server
                            (round_robin) equal the in-process CLI's; every replica served
                            calls (its own /metrics); Prometheus has every replica `up` with
                            the request counters; bad input is INVALID_ARGUMENT / 400
    stack_test.py load      a bounded run of calls (count and time), through the balancer
                            and dns:/// at once; prints a JSON summary; exit 1 on any
                            failed call. tests/container/run.sh stops and restarts a replica
                            while it runs.
    stack_test.py back      after that: every replica (the restarted one too) serves calls
                            again and Prometheus has every replica up again
    stack_test.py all       checks (what `docker compose run tests` runs)

Each mode prints "stack_test <mode>: PASSED" as its last line on success (podman-compose
1.0.3 does not pass the exit status of `run` on; tests/container/run.sh runs every mode
with `podman exec` in one long-lived runner container and wants exit 0 and this line).
Uses Debian's python3-grpcio; stubs come from tests/e2e/harness.py. Traffic goes only to
the containers of this compose project.
"""

import json
import os
import socket
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
import grpc  # noqa: E402
import harness  # noqa: E402

SERVER = os.environ.get("EVASION_STACK_SERVER", "server")
LB = os.environ.get("EVASION_STACK_LB", "lb")
PROMETHEUS = os.environ.get("EVASION_STACK_PROMETHEUS", "prometheus:9090")
REPLICAS = int(os.environ.get("EVASION_STACK_REPLICAS", "3"))
CLI = os.environ.get("EVASION_CLI", "evasion")

RETRY_SERVICE_CONFIG = json.dumps({
    "loadBalancingConfig": [{"round_robin": {}}],
    "methodConfig": [{
        "name": [{"service": "evasion.v1.EvasionService"}],
        "retryPolicy": {"maxAttempts": 5, "initialBackoff": "0.1s", "maxBackoff": "1s",
                        "backoffMultiplier": 2,
                        # CANCELLED: a stopping replica resets streams it had not started
                        # (RST_STREAM CANCEL); the calls are idempotent, as in the CLI's --lb.
                        "retryableStatusCodes": ["UNAVAILABLE", "CANCELLED"]},
    }],
})
CHANNEL_OPTIONS = [("grpc.service_config", RETRY_SERVICE_CONFIG), ("grpc.enable_retries", 1),
                   ("grpc.dns_min_time_between_resolutions_ms", 1000),
                   ("grpc.max_reconnect_backoff_ms", 2000),
                   ("grpc.min_reconnect_backoff_ms", 200)]
TARGETS = {"lb": f"{LB}:50051", "dns": f"dns:///{SERVER}:50051"}


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def replica_addresses():
    """The replicas' IPv4 addresses: one A record each under the shared name."""
    try:
        infos = socket.getaddrinfo(SERVER, 9464, socket.AF_INET, socket.SOCK_STREAM)
    except socket.gaierror:
        return []
    return sorted({info[4][0] for info in infos})


def requests_served(address):
    """evasion_requests_total summed over every label, from one replica's own /metrics."""
    status, text, _ = harness.http("GET", f"http://{address}:9464/metrics", timeout=5)
    check(status == 200, f"GET {address}:9464/metrics: {status}")
    total = 0.0
    for line in text.splitlines():
        if line.startswith("evasion_requests_total{") or line.startswith("evasion_requests_total "):
            total += float(line.rsplit(" ", 1)[1])
    return total


def without_time(value):
    """A response with its timing fields (compute_seconds) removed, recursively."""
    if isinstance(value, dict):
        return {k: without_time(v) for k, v in value.items() if k != "compute_seconds"}
    if isinstance(value, list):
        return [without_time(v) for v in value]
    return value


def cli(*args, stdin=None):
    p = subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def channel(target):
    return grpc.insecure_channel(target, options=CHANNEL_OPTIONS)


def wait_until(predicate, what, timeout=60.0):
    end = time.time() + timeout
    while time.time() < end:
        try:
            if predicate():
                return
        except (OSError, Failure, grpc.RpcError):
            pass
        time.sleep(0.5)
    check(predicate(), f"{what} (waited {timeout:.0f} s)")


def wait_for_stack():
    wait_until(lambda: len(replica_addresses()) == REPLICAS, f"{REPLICAS} replicas in DNS")
    for address in replica_addresses():
        wait_until(lambda a=address: harness.http("GET", f"http://{a}:8080/readyz",
                                                  timeout=2)[0] == 200, f"{address} ready")
    wait_until(lambda: harness.http("GET", f"http://{LB}:8080/readyz", timeout=2)[0] == 200,
               "the balancer serves /readyz")
    for target in TARGETS.values():
        wait_until(lambda t=target: cli("--server", t, "--lb", "round_robin", "health",
                                        "--timeout", "2")[0] == 0, f"health via {target}")


def prometheus_targets_up():
    status, text, _ = harness.http("GET", f"http://{PROMETHEUS}/api/v1/targets", timeout=5)
    check(status == 200, f"Prometheus /api/v1/targets: {status}")
    active = json.loads(text)["data"]["activeTargets"]
    return {t["labels"]["instance"].rsplit(":", 1)[0]: t["health"] for t in active}


def prometheus_counters():
    """instance address -> evasion_requests_total summed, as Prometheus last scraped it."""
    status, text, _ = harness.http(
        "GET", f"http://{PROMETHEUS}/api/v1/query?query=sum+by+(instance)+(evasion_requests_total)",
        timeout=5)
    check(status == 200, f"Prometheus query: {status}")
    result = json.loads(text)["data"]["result"]
    return {r["metric"]["instance"].rsplit(":", 1)[0]: float(r["value"][1]) for r in result}


def check_prometheus(addresses, min_requests):
    def every_replica_up_with_counters():
        up = prometheus_targets_up()
        counters = prometheus_counters()
        return (all(up.get(a) == "up" for a in addresses) and
                all(counters.get(a, 0) >= min_requests.get(a, 1) for a in addresses))
    wait_until(every_replica_up_with_counters,
               f"Prometheus: every replica {addresses} up with evasion_requests_total")
    print(f"Prometheus: targets {prometheus_targets_up()}; "
          f"requests by instance {prometheus_counters()}")


def mode_checks():
    wait_for_stack()
    addresses = replica_addresses()
    print(f"replicas of '{SERVER}': {addresses}")
    before = {a: requests_served(a) for a in addresses}
    pb = harness.load_stubs()
    from google.protobuf import json_format

    # 1. The same answers as the in-process CLI: CLI through the balancer and dns:///,
    #    HTTP/JSON through the balancer, Python grpcio through both.
    for n, algorithm in [(8, "ALGORITHM_EXACT"), (12, "ALGORITHM_SEQ_GREC"),
                         (6, "ALGORITHM_EXHAUSTIVE")]:
        request = json.dumps(harness.strategy_request(n, algorithm, seed=n))
        rc, local, err = cli("strategy", "--input", "-", stdin=request)
        check(rc == 0, f"in-process CLI: {err}")
        want = without_time(json.loads(local))
        for name, target in TARGETS.items():
            for _ in range(REPLICAS * 2):  # several calls: they land on several replicas
                rc, out, err = cli("--server", target, "--lb", "round_robin", "strategy",
                                   "--input", "-", stdin=request)
                check(rc == 0, f"CLI via {name}: {err}")
                check(without_time(json.loads(out)) == want,
                      f"CLI via {name}: answer differs from in-process for n={n}")
        status, body, _ = harness.http("POST", f"http://{LB}:8080/v1/strategy", request)
        check(status == 200, f"HTTP via the balancer: {status} {body}")
        check(without_time(json.loads(body)) == want, "HTTP via the balancer differs")
        message = json_format.Parse(request, pb["evasion_pb2"].ComputeStrategyRequest())
        want_message = json_format.Parse(local, pb["evasion_pb2"].ComputeStrategyResponse())
        want_message.ClearField("compute_seconds")
        for name, target in TARGETS.items():
            with channel(target) as ch:
                stub = pb["evasion_pb2_grpc"].EvasionServiceStub(ch)
                for _ in range(REPLICAS * 2):
                    response = stub.ComputeStrategy(message, timeout=30)
                    response.ClearField("compute_seconds")
                    check(response == want_message,
                          f"grpcio via {name}: answer differs from in-process for n={n}")
    print("answers: CLI (balancer, dns:///), HTTP (balancer) and grpcio (both) equal the "
          "in-process CLI")

    # 2. Bad input comes back INVALID_ARGUMENT (gRPC) and 400 (HTTP) through the stack.
    bad = harness.strategy_request(4)
    bad["u_min"], bad["u_max"] = 0.7, 0.3
    bad_text = json.dumps(bad)
    for name, target in TARGETS.items():
        with channel(target) as ch:
            stub = pb["evasion_pb2_grpc"].EvasionServiceStub(ch)
            try:
                stub.ComputeStrategy(json_format.Parse(
                    bad_text, pb["evasion_pb2"].ComputeStrategyRequest()), timeout=10)
                raise Failure(f"grpcio via {name}: bad speeds accepted")
            except grpc.RpcError as e:
                check(e.code() == grpc.StatusCode.INVALID_ARGUMENT,
                      f"grpcio via {name}: {e.code()} {e.details()}, want INVALID_ARGUMENT")
                check("u_min" in e.details(), f"grpcio via {name}: '{e.details()}' names no field")
        rc, _, err = cli("--server", target, "--lb", "round_robin", "strategy", "--input", "-",
                         stdin=bad_text)
        check(rc == 2 and "u_min" in err, f"CLI via {name}: exit {rc} '{err}', want 2")
    status, body, _ = harness.http("POST", f"http://{LB}:8080/v1/strategy", bad_text)
    check(status == 400 and json.loads(body).get("code") == "INVALID_ARGUMENT",
          f"HTTP via the balancer: {status} {body}, want 400 INVALID_ARGUMENT")
    print("bad input: INVALID_ARGUMENT via the balancer and dns:///, HTTP 400")

    # The web playground (GET / and its assets) through the balancer, with its CSP.
    status, page, headers = harness.http("GET", f"http://{LB}:8080/")
    check(status == 200 and 'data-role="total-time"' in page,
          f"GET / via the balancer: {status}, want the playground page")
    csp = {k.lower(): v for k, v in headers.items()}.get("content-security-policy", "")
    check("script-src 'self'" in csp, f"GET / via the balancer: CSP '{csp}'")
    status, script, _ = harness.http("GET", f"http://{LB}:8080/playground.js")
    check(status == 200 and "/v1/strategy" in script,
          f"GET /playground.js via the balancer: {status}")
    print("web playground: GET / and /playground.js via the balancer")

    # 3. Every replica served calls, by its own metrics.
    after = {a: requests_served(a) for a in addresses}
    served = {a: after[a] - before[a] for a in addresses}
    print(f"requests served per replica during the checks: {served}")
    check(all(v > 0 for v in served.values()), f"a replica served no call: {served}")

    # 4. Prometheus: every replica up, with the request counters.
    check_prometheus(addresses, {a: after[a] for a in addresses})


def mode_load(seconds, calls, workers):
    """Calls split over `workers` threads per route (balancer, dns:///), until `calls` calls
    in all or `seconds` have passed. Every call must succeed."""
    wait_for_stack()
    pb = harness.load_stubs()
    from google.protobuf import json_format
    request = json_format.Parse(json.dumps(harness.strategy_request(8, seed=3)),
                                pb["evasion_pb2"].ComputeStrategyRequest())
    lock = threading.Lock()
    results = {name: {"ok": 0, "failed": 0, "errors": {}} for name in TARGETS}
    deadline = time.time() + seconds
    per_worker = max(1, calls // (workers * len(TARGETS)))

    def worker(name, target):
        with channel(target) as ch:
            stub = pb["evasion_pb2_grpc"].EvasionServiceStub(ch)
            for _ in range(per_worker):
                if time.time() >= deadline:
                    return
                try:
                    stub.ComputeStrategy(request, timeout=10)
                    outcome = None
                except grpc.RpcError as e:
                    outcome = f"{e.code().name}: {e.details()}"
                with lock:
                    r = results[name]
                    if outcome is None:
                        r["ok"] += 1
                    else:
                        r["failed"] += 1
                        r["errors"][outcome] = r["errors"].get(outcome, 0) + 1
                time.sleep(0.02)  # paced so the run spans the replica's stop and start

    threads = [threading.Thread(target=worker, args=(name, target))
               for name, target in TARGETS.items() for _ in range(workers)]
    start = time.time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    summary = {"seconds": round(time.time() - start, 2), "routes": results}
    print("load: " + json.dumps(summary))
    failed = sum(r["failed"] for r in results.values())
    ok = sum(r["ok"] for r in results.values())
    check(failed == 0, f"{failed} calls failed during the replica stop/start")
    check(ok >= 50, f"only {ok} calls were made")


def healthy_in_a_row(target, times):
    for _ in range(times):
        if cli("--server", target, "--lb", "round_robin", "health", "--timeout", "2")[0] != 0:
            return False
    return True


def mode_back():
    wait_for_stack()
    # The balancer and the resolver converge on the restarted replica's new address within
    # a few seconds (HAProxy re-resolves every 1 s; it may answer 503 until then): wait,
    # bounded, until every route answers 2 * REPLICAS health checks in a row.
    for target in TARGETS.values():
        wait_until(lambda t=target: healthy_in_a_row(t, REPLICAS * 2),
                   f"health via {target} after the restart", timeout=30.0)
    addresses = replica_addresses()
    before = {a: requests_served(a) for a in addresses}
    rounds = 0
    # Bounded: at most 60 rounds of 2 * REPLICAS calls per route.
    while rounds < 60:
        rounds += 1
        for target in TARGETS.values():
            for _ in range(REPLICAS * 2):
                rc, _, err = cli("--server", target, "--lb", "round_robin", "health")
                check(rc == 0, f"health via {target}: {err}")
            rc, _, err = cli("--server", target, "--lb", "round_robin", "strategy", "--input",
                             "-", stdin=json.dumps(harness.strategy_request(5)))
            check(rc == 0, f"strategy via {target}: {err}")
        for _ in range(REPLICAS * 2):
            status, _, _ = harness.http("POST", f"http://{LB}:8080/v1/strategy",
                                        json.dumps(harness.strategy_request(5)))
            check(status == 200, f"HTTP via the balancer: {status}")
        served = {a: requests_served(a) - before[a] for a in addresses}
        if all(v > 0 for v in served.values()):
            break
        time.sleep(0.5)
    print(f"after the restart, requests served per replica: {served} ({rounds} rounds)")
    check(all(v > 0 for v in served.values()), f"a replica is not counted again: {served}")
    check_prometheus(addresses, {a: requests_served(a) for a in addresses})


def main(argv):
    mode = argv[1] if len(argv) > 1 else "all"
    try:
        if mode in ("checks", "all"):
            mode_checks()
        elif mode == "load":
            seconds = float(argv[2]) if len(argv) > 2 else 20
            calls = int(argv[3]) if len(argv) > 3 else 4000
            mode_load(seconds, calls, workers=2)
        elif mode == "back":
            mode_back()
        else:
            print(f"usage: {argv[0]} checks|load [SECONDS CALLS]|back|all", file=sys.stderr)
            return 2
    except Failure as e:
        print(f"stack_test {mode}: FAILED: {e}", file=sys.stderr)
        return 1
    print(f"stack_test {mode}: PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
