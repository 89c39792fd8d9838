# SPDX-License-Identifier: Apache-2.0
"""Shared helpers for the end-to-end tests against the real evasion-server binary.

Starts the binary on free ports (port 0; the bound ports are read back from the startup
log line), generates Python gRPC stubs from proto/ into a temporary directory, scrapes
Prometheus text, and stops the server with SIGTERM. Run with /usr/bin/python3 (grpcio).
Environment: EVASION_SERVER (path to the binary), EVASION_CLI (the evasion CLI, for the
tests that run it), EVASION_PROTO_DIR (the repo's proto/).
"""

import importlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SERVER = os.environ.get("EVASION_SERVER", os.path.join(REPO, "build", "bin", "evasion-server"))
CLI = os.environ.get("EVASION_CLI", os.path.join(REPO, "build", "bin", "evasion"))
PROTO_DIR = os.environ.get("EVASION_PROTO_DIR", os.path.join(REPO, "proto"))
# google.rpc, google.api (evasion.proto's HTTP mapping) and protoc-gen-swagger's options,
# vendored beside the schema: the files the server is built from (proto/third_party/README.md).
THIRD_PARTY = os.path.join(PROTO_DIR, "third_party")
GRPC_PROTO_DIR = "/usr/share/grpc-proto"  # Debian's grpc-proto

_STUB_DIR = None


def load_stubs():
    """Generates evasion/health/reflection/google.rpc stubs once per process and imports them.

    The schema is proto/; google.rpc, google.api (the HTTP annotations) and the swagger
    options come from proto/third_party/ (the server's own copies); grpc.health.v1 and grpc.reflection.v1alpha from Debian's grpc-proto. Those two are
    copied to the root of a temporary include directory first so that their modules do not
    live under a "grpc" package, which would shadow grpcio itself.
    """
    global _STUB_DIR
    if _STUB_DIR is None:
        _STUB_DIR = tempfile.mkdtemp(prefix="evasion-e2e-stubs-")
        flat = os.path.join(_STUB_DIR, "_protos")
        os.makedirs(flat)
        shutil.copy(os.path.join(GRPC_PROTO_DIR, "grpc/health/v1/health.proto"), flat)
        shutil.copy(os.path.join(GRPC_PROTO_DIR, "grpc/reflection/v1alpha/reflection.proto"), flat)
        protos = ["evasion/v1/evasion.proto", "health.proto", "reflection.proto",
                  "google/rpc/status.proto", "google/rpc/error_details.proto",
                  "google/api/annotations.proto", "google/api/http.proto",
                  "protoc-gen-swagger/options/annotations.proto",
                  "protoc-gen-swagger/options/openapiv2.proto"]
        includes = [f"-I{PROTO_DIR}", f"-I{flat}", f"-I{THIRD_PARTY}"]
        plugin = shutil.which("grpc_python_plugin") or "/usr/bin/grpc_python_plugin"
        protoc = shutil.which("protoc")
        if protoc and os.path.exists(plugin):
            cmd = [protoc] + includes + ["-I/usr/include", f"--python_out={_STUB_DIR}",
                   f"--grpc_out={_STUB_DIR}", f"--plugin=protoc-gen-grpc={plugin}"] + protos
        else:
            cmd = [sys.executable, "-m", "grpc_tools.protoc"] + includes + [
                   f"--python_out={_STUB_DIR}", f"--grpc_python_out={_STUB_DIR}"] + protos
        subprocess.run(cmd, check=True)
        for sub in ["evasion", "evasion/v1"]:
            open(os.path.join(_STUB_DIR, sub, "__init__.py"), "a").close()
        sys.path.insert(0, _STUB_DIR)
    names = {"evasion_pb2": "evasion.v1.evasion_pb2",
             "evasion_pb2_grpc": "evasion.v1.evasion_pb2_grpc",
             "health_pb2": "health_pb2", "health_pb2_grpc": "health_pb2_grpc",
             "reflection_pb2": "reflection_pb2", "reflection_pb2_grpc": "reflection_pb2_grpc",
             "status_pb2": "google.rpc.status_pb2",
             "error_details_pb2": "google.rpc.error_details_pb2"}
    return {short: importlib.import_module(full) for short, full in names.items()}


def stop_process(proc, sig, timeout):
    """Sends `sig` to a running process and waits up to `timeout` s, then SIGKILLs it."""
    if proc.poll() is not None:
        return
    proc.send_signal(sig)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


class Server:
    """The evasion-server binary on free loopback ports; use as a context manager."""

    def __init__(self, *extra_args, log_format="json"):
        self.log_format = log_format
        self.log_path = tempfile.mktemp(prefix="evasion-server-", suffix=".log")
        self.args = [SERVER, "--bind-address", "127.0.0.1", "--grpc-port", "0",
                     "--http-port", "0", "--metrics-port", "0", "--log-format", log_format,
                     "--log-level", "info"] + list(extra_args)
        self.proc = None
        self.grpc_port = self.http_port = self.metrics_port = None

    def __enter__(self):
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(self.args, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 30
        while time.time() < deadline:
            started = self.find_event("started")
            if started:
                self.grpc_port = int(started["grpc_port"])
                self.http_port = int(started["http_port"])
                self.metrics_port = int(started["metrics_port"])
                return self
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}:\n{self.read_log()}")
            time.sleep(0.02)
        raise RuntimeError("server did not log its ports within 30 s:\n" + self.read_log())

    def __exit__(self, *exc):
        if self.proc:
            stop_process(self.proc, signal.SIGTERM, 30)
        self.log.close()
        return False

    def read_log(self):
        with open(self.log_path) as f:
            return f.read()

    def events(self):
        """Parsed log lines: JSON objects, or key=value pairs for the text format."""
        out = []
        for line in self.read_log().splitlines():
            if self.log_format == "json":
                try:
                    out.append(json.loads(line))
                except json.JSONDecodeError:
                    pass
            else:
                fields = dict(re.findall(r'(\w+)=("(?:[^"\\]|\\.)*"|\S+)', line))
                out.append({k: v.strip('"') for k, v in fields.items()})
        return out

    def find_event(self, name):
        for e in self.events():
            if e.get("event") == name:
                return e
        return None

    def url(self, path):
        return f"http://127.0.0.1:{self.http_port}{path}"

    def grpc_target(self):
        return f"127.0.0.1:{self.grpc_port}"


def stub_modules(*names):
    """The modules load_stubs() generated, by name: `pb, pb_grpc = stub_modules("evasion_pb2",
    "evasion_pb2_grpc")`."""
    stubs = load_stubs()
    return tuple(stubs[name] for name in names)


class ServerTest(unittest.TestCase):
    """One evasion-server for the test class (cls.server, started with SERVER_ARGS and
    SERVER_LOG_FORMAT); it must exit 0 (SIGTERM, drained) when the class is done."""

    SERVER_ARGS = ()
    SERVER_LOG_FORMAT = "json"

    @classmethod
    def setUpClass(cls):
        cls.server = Server(*cls.SERVER_ARGS, log_format=cls.SERVER_LOG_FORMAT).__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        assert cls.server.proc.returncode == 0, cls.server.read_log()


class GrpcServerTest(ServerTest):
    """ServerTest with a gRPC channel to the server (cls.channel) and its EvasionService
    stub (cls.stub)."""

    @classmethod
    def setUpClass(cls):
        import grpc  # here, so that the HTTP-only users of this module need no grpcio
        super().setUpClass()
        cls.channel = grpc.insecure_channel(cls.server.grpc_target())
        grpc.channel_ready_future(cls.channel).result(timeout=20)
        cls.stub = load_stubs()["evasion_pb2_grpc"].EvasionServiceStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        super().tearDownClass()


def read_until_eof(sock, bufsize=65536):
    """Every byte the peer sends until it closes the connection."""
    data = b""
    while True:
        chunk = sock.recv(bufsize)
        if not chunk:
            return data
        data += chunk


def http(method, url, body=None, headers=None, timeout=30):
    """Returns (status, body_text, headers) without raising on HTTP errors."""
    data = body.encode() if isinstance(body, str) else body
    req = urllib.request.Request(url, data=data, method=method, headers=headers or {})
    if data is not None and "Content-Type" not in (headers or {}):
        req.add_header("Content-Type", "application/json")
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read().decode(), dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode(), dict(e.headers)


def scrape(server):
    """Prometheus text -> {(name, frozenset(labels.items())): value}."""
    _, text, _ = http("GET", f"http://127.0.0.1:{server.metrics_port}/metrics")
    samples = {}
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        m = re.match(r'^([a-zA-Z_:][\w:]*)(?:\{(.*)\})?\s+(\S+)$', line)
        if not m:
            continue
        labels = frozenset(re.findall(r'(\w+)="((?:[^"\\]|\\.)*)"', m.group(2) or ""))
        samples[(m.group(1), labels)] = float(m.group(3))
    return samples


def metric(samples, name, **labels):
    """Sum of the samples of `name` whose labels include `labels`."""
    want = set(labels.items())
    return sum(v for (n, ls), v in samples.items() if n == name and want <= set(ls))


def strategy_request(n, algorithm="ALGORITHM_EXACT", seed=7):
    """n evaders on a seeded pseudo-random layout, as a proto3 JSON dict."""
    import random
    rnd = random.Random(seed)
    return {"pursuer": {"x": 0, "y": 0},
            "evaders": [{"x": rnd.uniform(-10, 10), "y": rnd.uniform(-10, 10)}
                        for _ in range(n)],
            "u_min": 0.2, "u_max": 0.6, "algorithm": algorithm}


def wait_for(predicate, timeout=20.0, step=0.01):
    end = time.time() + timeout
    while time.time() < end:
        if predicate():
            return True
        time.sleep(step)
    return predicate()
