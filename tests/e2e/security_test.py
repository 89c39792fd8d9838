#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""TLS, mutual TLS and bearer tokens against the real evasion-server binary, with Python
grpcio, urllib (HTTPS) and the evasion CLI as clients. The certificates are made at test
time with openssl: a CA, a server certificate for 127.0.0.1 and localhost, a client
certificate, and a second CA with its own client certificate."""

import json
import os
import shutil
import signal
import socket
import ssl
import subprocess
import sys
import tempfile
import unittest
import urllib.error
import urllib.request

import grpc

import harness

pb, pb_grpc, health_pb, health_grpc = harness.stub_modules(
    "evasion_pb2", "evasion_pb2_grpc", "health_pb2", "health_pb2_grpc")
CLI = harness.CLI
TOKENS = ["tok-alpha-0123456789", "tok-beta-9876543210"]
NEW_TOKEN = "tok-gamma-after-sighup"


def openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


def make_pki(d):
    """ca.pem/ca.key, server.pem/key (SAN 127.0.0.1, localhost), client.pem/key by ca;
    ca2.pem and client2.pem/key by the second CA."""
    for ca in ("ca", "ca2"):
        openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
                "-subj", f"/CN=evasion test {ca}", "-keyout", f"{ca}.key", "-out", f"{ca}.pem",
                cwd=d)
    with open(os.path.join(d, "server.ext"), "w") as f:
        f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n"
                "extendedKeyUsage=serverAuth\n")
    with open(os.path.join(d, "client.ext"), "w") as f:
        f.write("extendedKeyUsage=clientAuth\n")
    for name, ca, ext in (("server", "ca", "server.ext"), ("client", "ca", "client.ext"),
                          ("client2", "ca2", "client.ext")):
        openssl("req", "-newkey", "rsa:2048", "-nodes", "-subj", f"/CN={name}",
                "-keyout", f"{name}.key", "-out", f"{name}.csr", cwd=d)
        openssl("x509", "-req", "-in", f"{name}.csr", "-CA", f"{ca}.pem", "-CAkey", f"{ca}.key",
                "-CAcreateserial", "-days", "2", "-extfile", ext, "-out", f"{name}.pem", cwd=d)


def read(d, name):
    with open(os.path.join(d, name), "rb") as f:
        return f.read()


def small_request():
    return pb.ComputeStrategyRequest(
        pursuer=pb.Point(x=0, y=0), evaders=[pb.Point(x=1, y=2), pb.Point(x=-1, y=3)],
        u_min=0.2, u_max=0.6)


class SecurityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="evasion-security-")
        make_pki(cls.dir)
        cls.token_file = os.path.join(cls.dir, "tokens")
        with open(cls.token_file, "w") as f:
            f.write("# accepted tokens\n" + "\n".join(TOKENS) + "\n")
        p = lambda n: os.path.join(cls.dir, n)
        cls.server = harness.Server(
            "--tls-cert", p("server.pem"), "--tls-key", p("server.key"),
            "--tls-client-ca", p("ca.pem"), "--auth-token-file", cls.token_file,
            "--metrics-bind-address", "127.0.0.1").__enter__()
        cls.target = f"localhost:{cls.server.grpc_port}"

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        log = cls.server.read_log()
        for t in TOKENS + [NEW_TOKEN]:
            assert t not in log, "a token value reached the log"
        assert cls.server.proc.returncode == 0, log
        shutil.rmtree(cls.dir, ignore_errors=True)

    # --- clients ---------------------------------------------------------------------
    def channel(self, client="client", ca="ca.pem"):
        creds = grpc.ssl_channel_credentials(
            root_certificates=read(self.dir, ca),
            private_key=read(self.dir, f"{client}.key") if client else None,
            certificate_chain=read(self.dir, f"{client}.pem") if client else None)
        return grpc.secure_channel(self.target, creds)

    def strategy(self, channel, token=None):
        md = (("authorization", f"Bearer {token}"),) if token else ()
        return pb_grpc.EvasionServiceStub(channel).ComputeStrategy(
            small_request(), timeout=10, metadata=md)

    def https(self, path, body=None, token=None, client="client"):
        ctx = ssl.create_default_context(cafile=os.path.join(self.dir, "ca.pem"))
        if client:
            ctx.load_cert_chain(os.path.join(self.dir, f"{client}.pem"),
                                os.path.join(self.dir, f"{client}.key"))
        headers = {"Content-Type": "application/json"}
        if token:
            headers["Authorization"] = f"Bearer {token}"
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(f"https://localhost:{self.server.http_port}{path}",
                                     data=data, headers=headers,
                                     method="POST" if data else "GET")
        try:
            with urllib.request.urlopen(req, timeout=10, context=ctx) as r:
                return r.status, r.read().decode(), dict(r.headers)
        except urllib.error.HTTPError as e:
            return e.code, e.read().decode(), dict(e.headers)

    def cli(self, *args, env=None):
        full_env = dict(os.environ)
        full_env.pop("EVASION_TOKEN", None)
        full_env.update(env or {})
        req = os.path.join(self.dir, "req.json")
        with open(req, "w") as f:
            json.dump({"evaders": [{"x": 1, "y": 2}], "u_min": 0.2, "u_max": 0.6}, f)
        p = lambda n: os.path.join(self.dir, n)
        return subprocess.run(
            [CLI, *args, "--server", self.target, "--timeout", "10", "--tls-ca", p("ca.pem"),
             "--tls-cert", p("client.pem"), "--tls-key", p("client.key")]
            + (["--input", req] if args and args[0] == "strategy" else []),
            capture_output=True, text=True, env=full_env, timeout=60)

    # --- the right certificates and token ----------------------------------------------
    def test_right_certificates_and_token_succeed(self):
        with self.channel() as ch:
            r = self.strategy(ch, TOKENS[0])
            self.assertEqual(len(r.speeds), 2)
            self.assertGreater(self.strategy(ch, TOKENS[1]).total_time, 0)
        status, body, _ = self.https("/v1/strategy", {"evaders": [{"x": 1, "y": 2}],
                                                      "u_min": 0.2, "u_max": 0.6}, TOKENS[1])
        self.assertEqual(status, 200, body)
        self.assertEqual(len(json.loads(body)["speeds"]), 1)

    def test_no_token_or_a_wrong_one_is_unauthenticated(self):
        with self.channel() as ch:
            for token in (None, "wrong-token", TOKENS[0] + "x", TOKENS[0][:-1]):
                with self.assertRaises(grpc.RpcError) as e:
                    self.strategy(ch, token)
                self.assertEqual(e.exception.code(), grpc.StatusCode.UNAUTHENTICATED, token)
            with self.assertRaises(grpc.RpcError) as e:
                pb_grpc.EvasionServiceStub(ch).UpperBound(
                    pb.UpperBoundRequest(n=10, u_min=0.2, u_max=0.6, area=1), timeout=10,
                    metadata=(("authorization", "Basic " + TOKENS[0]),))
            self.assertEqual(e.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
            self.assertIn("Bearer", e.exception.details())
        for token in (None, "wrong-token"):
            status, body, headers = self.https("/v1/upper-bound", {"n": 10, "u_min": 0.2,
                                                                   "u_max": 0.6, "area": 1},
                                               token)
            self.assertEqual(status, 401, body)
            self.assertEqual(set(json.loads(body)), {"code", "message", "field"})
            self.assertEqual(json.loads(body)["code"], "UNAUTHENTICATED")
            self.assertEqual(headers.get("WWW-Authenticate"), "Bearer")
        samples = harness.scrape(self.server)
        self.assertGreaterEqual(harness.metric(samples, "evasion_requests_total",
                                               code="UNAUTHENTICATED"), 7)

    # --- the handshake ----------------------------------------------------------------
    def test_a_client_without_a_certificate_or_from_another_ca_fails_the_handshake(self):
        for client in (None, "client2"):
            with self.channel(client=client) as ch:
                with self.assertRaises(grpc.RpcError) as e:
                    self.strategy(ch, TOKENS[0])
                self.assertEqual(e.exception.code(), grpc.StatusCode.UNAVAILABLE, client)
            with self.assertRaises((ssl.SSLError, ConnectionError, urllib.error.URLError)):
                self.https("/healthz", client=client)

    def test_a_server_from_another_ca_is_not_trusted(self):
        with self.channel(ca="ca2.pem") as ch:
            with self.assertRaises(grpc.RpcError) as e:
                self.strategy(ch, TOKENS[0])
            self.assertEqual(e.exception.code(), grpc.StatusCode.UNAVAILABLE)

    def test_a_plaintext_client_on_a_tls_port_fails(self):
        with grpc.insecure_channel(self.target) as ch:
            with self.assertRaises(grpc.RpcError) as e:
                self.strategy(ch, TOKENS[0])
            self.assertEqual(e.exception.code(), grpc.StatusCode.UNAVAILABLE)
        with socket.create_connection(("127.0.0.1", self.server.http_port), timeout=10) as s:
            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            try:
                answer = s.recv(4096)
            except ConnectionError:
                answer = b""
            self.assertFalse(answer.startswith(b"HTTP/1.1 200"), answer)

    # --- probes stay open ---------------------------------------------------------------
    def test_health_is_serving_without_a_token(self):
        with self.channel() as ch:
            stub = health_grpc.HealthStub(ch)
            for service in ("", "evasion.v1.EvasionService"):
                r = stub.Check(health_pb.HealthCheckRequest(service=service), timeout=10)
                self.assertEqual(r.status, health_pb.HealthCheckResponse.SERVING)
        for path in ("/healthz", "/readyz"):
            status, body, _ = self.https(path)
            self.assertEqual(status, 200, body)
            self.assertEqual(json.loads(body)["status"], "SERVING")

    # --- the CLI --------------------------------------------------------------------------
    def test_cli_with_certificates_and_a_token_file_or_env(self):
        tok = os.path.join(self.dir, "cli-token")
        with open(tok, "w") as f:
            f.write(TOKENS[0] + "\n")
        r = self.cli("strategy", "--token-file", tok)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(json.loads(r.stdout)["speeds"]), 1)
        r = self.cli("strategy", env={"EVASION_TOKEN": TOKENS[1]})
        self.assertEqual(r.returncode, 0, r.stderr)
        r = self.cli("strategy")
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertEqual(r.stderr.count("\n"), 1, r.stderr)
        self.assertIn("authorization", r.stderr)
        r = self.cli("strategy", env={"EVASION_TOKEN": "nope"})
        self.assertEqual(r.returncode, 1)
        self.assertIn("not accepted", r.stderr)
        r = self.cli("health")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("SERVING", r.stdout)
        r = self.cli("strategy", "--token-file", os.path.join(self.dir, "missing"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("--token-file", r.stderr)

    # --- SIGHUP ---------------------------------------------------------------------------
    def test_zz_sighup_reloads_the_token_file(self):
        with open(self.token_file + ".new", "w") as f:
            f.write(NEW_TOKEN + "\n" + TOKENS[1] + "\n")
        os.replace(self.token_file + ".new", self.token_file)
        before = sum(1 for e in self.server.events() if e.get("event") == "tokens_reloaded")
        self.server.proc.send_signal(signal.SIGHUP)
        self.assertTrue(harness.wait_for(lambda: sum(
            1 for e in self.server.events() if e.get("event") == "tokens_reloaded") > before))
        with self.channel() as ch:
            self.assertGreater(self.strategy(ch, NEW_TOKEN).total_time, 0)
            self.assertGreater(self.strategy(ch, TOKENS[1]).total_time, 0)
            with self.assertRaises(grpc.RpcError) as e:
                self.strategy(ch, TOKENS[0])
            self.assertEqual(e.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
        status, _, _ = self.https("/v1/strategy", {"evaders": [{"x": 1, "y": 2}],
                                                   "u_min": 0.2, "u_max": 0.6}, TOKENS[0])
        self.assertEqual(status, 401)
        # A broken file keeps the tokens in force.
        with open(self.token_file, "w") as f:
            f.write("\n# nothing\n")
        self.server.proc.send_signal(signal.SIGHUP)
        self.assertTrue(harness.wait_for(
            lambda: self.server.find_event("tokens_reload_failed") is not None))
        with self.channel() as ch:
            self.assertGreater(self.strategy(ch, NEW_TOKEN).total_time, 0)


class PlaintextTokenTest(unittest.TestCase):
    """Tokens without TLS (behind a TLS-terminating proxy), and bad security flags."""

    def test_tokens_work_on_a_plaintext_server(self):
        d = tempfile.mkdtemp(prefix="evasion-token-")
        tok = os.path.join(d, "tokens")
        with open(tok, "w") as f:
            f.write(TOKENS[0] + "\n")
        with harness.Server("--auth-token-file", tok) as s:
            with grpc.insecure_channel(s.grpc_target()) as ch:
                stub = pb_grpc.EvasionServiceStub(ch)
                ok = stub.ComputeStrategy(small_request(), timeout=10,
                                          metadata=(("authorization", "Bearer " + TOKENS[0]),))
                self.assertEqual(len(ok.speeds), 2)
                with self.assertRaises(grpc.RpcError) as e:
                    stub.ComputeStrategy(small_request(), timeout=10)
                self.assertEqual(e.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
            status, body, _ = harness.http("POST", s.url("/v1/strategy"),
                                           json.dumps({"evaders": [{"x": 1, "y": 1}],
                                                       "u_min": 0.2, "u_max": 0.6}))
            self.assertEqual(status, 401, body)
            status, _, _ = harness.http("GET", s.url("/healthz"))
            self.assertEqual(status, 200)
        shutil.rmtree(d, ignore_errors=True)

    def test_bad_security_flags_exit_2_naming_the_flag(self):
        d = tempfile.mkdtemp(prefix="evasion-badflags-")
        make_pki(d)
        p = lambda n: os.path.join(d, n)
        empty = p("empty")
        open(empty, "w").close()
        cases = [
            (["--tls-cert", p("server.pem")], "--tls-key"),
            (["--tls-client-ca", p("ca.pem")], "--tls-client-ca"),
            (["--tls-cert", p("server.pem"), "--tls-key", p("client.key")], "does not match"),
            (["--tls-cert", p("missing.pem"), "--tls-key", p("server.key")], "--tls-cert"),
            (["--auth-token-file", empty], "--auth-token-file"),
            (["--auth-token-file", p("missing")], "--auth-token-file"),
        ]
        for args, words in cases:
            r = subprocess.run([harness.SERVER, "--grpc-port", "0", "--http-port", "0",
                                "--metrics-port", "0", "--bind-address", "127.0.0.1", *args],
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, (args, r.stdout, r.stderr))
            self.assertIn(words, r.stdout + r.stderr, args)
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
