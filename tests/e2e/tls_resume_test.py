#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""TLS session resumption against the real evasion-server binary, with openssl s_client
(-sess_out, then -sess_in), curl (two requests on two connections in one invocation) and
Python's ssl module (session=...) as clients: with mutual TLS (a verified client
certificate) and with server-only TLS, a cached session is resumed ("Reused") on the HTTPS
port and on the gRPC port, and the resumed connection answers (HTTPS: GET /healthz)."""

import os
import shutil
import socket
import ssl
import subprocess
import tempfile
import time
import unittest

import harness
from rss_guard import RssGuard
from security_test import make_pki

RSS_BOUND = 1 << 30


def s_client(port, d, sess_flag, sess_file, mutual, version, alpn=None):
    """One openssl s_client handshake; returns its output. On the HTTPS port (`alpn` None)
    it sends one HTTP request and reads the answer to the end; on the gRPC port (h2) it
    keeps the connection 0.8 s, so that a TLS 1.3 session ticket, sent after the
    handshake, arrives before it exits."""
    args = ["openssl", "s_client", "-connect", f"127.0.0.1:{port}", "-servername", "localhost",
            "-CAfile", os.path.join(d, "ca.pem"), "-verify_return_error", version,
            sess_flag, sess_file]
    if mutual:
        args += ["-cert", os.path.join(d, "client.pem"), "-key", os.path.join(d, "client.key")]
    if alpn is None:
        r = subprocess.run(args + ["-ign_eof"], capture_output=True, timeout=20,
                           input=b"GET /healthz HTTP/1.1\r\nHost: localhost\r\n"
                                 b"Connection: close\r\n\r\n")
        out, err = r.stdout, r.stderr
    else:
        p = subprocess.Popen(args + ["-alpn", alpn], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        time.sleep(0.8)
        out, err = p.communicate(timeout=20)  # closes stdin: s_client ends
    return out.decode(errors="replace") + err.decode(errors="replace")


class TlsResumeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="evasion-tls-resume-")
        make_pki(cls.dir)
        p = lambda n: os.path.join(cls.dir, n)
        tls = ["--tls-cert", p("server.pem"), "--tls-key", p("server.key")]
        cls.servers = {
            "mutual": harness.Server(*tls, "--tls-client-ca", p("ca.pem")).__enter__(),
            "tls": harness.Server(*tls).__enter__(),
        }
        cls.guards = [RssGuard(s.proc, RSS_BOUND).__enter__() for s in cls.servers.values()]

    @classmethod
    def tearDownClass(cls):
        for g in cls.guards:
            g.__exit__(None, None, None)
        for s in cls.servers.values():
            s.__exit__(None, None, None)
        for g in cls.guards:
            assert g.tripped is None, g.tripped
        for s in cls.servers.values():
            assert s.proc.returncode == 0, s.read_log()
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_openssl_s_client_resumes_on_both_ports(self):
        for mode, server in self.servers.items():
            for port_name, port, alpn in (("https", server.http_port, None),
                                          ("grpc", server.grpc_port, "h2")):
                for version in ("-tls1_2", "-tls1_3"):
                    with self.subTest(mode=mode, port=port_name, version=version):
                        sess = os.path.join(self.dir, f"{mode}-{port_name}{version}.sess")
                        first = s_client(port, self.dir, "-sess_out", sess, mode == "mutual",
                                         version, alpn)
                        self.assertIn("Verify return code: 0 (ok)", first, first[-1500:])
                        self.assertTrue(os.path.getsize(sess) > 0, first[-1500:])
                        second = s_client(port, self.dir, "-sess_in", sess, mode == "mutual",
                                          version, alpn)
                        self.assertNotIn("alert", second.lower(), second[-1500:])
                        self.assertIn("Reused,", second, second[-1500:])
                        if alpn is None:
                            self.assertIn("HTTP/1.1 200", second, second[-1500:])

    def test_curl_resumes_its_session_on_a_second_connection(self):
        for mode, server in self.servers.items():
            with self.subTest(mode=mode):
                url = f"https://localhost:{server.http_port}/healthz"
                args = ["curl", "-sS", "-v", "--cacert", os.path.join(self.dir, "ca.pem"),
                        "-H", "Connection: close", url, url]
                if mode == "mutual":
                    args += ["--cert", os.path.join(self.dir, "client.pem"),
                             "--key", os.path.join(self.dir, "client.key")]
                r = subprocess.run(args, capture_output=True, timeout=20)
                err = r.stderr.decode(errors="replace")
                self.assertEqual(r.returncode, 0, err[-2000:])
                self.assertEqual(r.stdout.decode().count("SERVING"), 2, r.stdout)
                self.assertEqual(err.count("Connected to localhost"), 2, err[-2000:])
                self.assertIn("SSL re-using session ID", err, err[-2000:])

    def test_python_ssl_resumes_with_session(self):
        for mode, server in self.servers.items():
            with self.subTest(mode=mode):
                ctx = ssl.create_default_context(cafile=os.path.join(self.dir, "ca.pem"))
                if mode == "mutual":
                    ctx.load_cert_chain(os.path.join(self.dir, "client.pem"),
                                        os.path.join(self.dir, "client.key"))
                session = None
                for attempt in range(2):
                    with socket.create_connection(("127.0.0.1", server.http_port), 10) as raw:
                        with ctx.wrap_socket(raw, server_hostname="localhost",
                                             session=session) as s:
                            s.sendall(b"GET /healthz HTTP/1.1\r\nHost: localhost\r\n"
                                      b"Connection: close\r\n\r\n")
                            reply = b""
                            while chunk := s.recv(4096):
                                reply += chunk
                            self.assertTrue(reply.startswith(b"HTTP/1.1 200"), reply[:200])
                            if attempt == 1:
                                self.assertTrue(s.session_reused, mode)
                            session = s.session


if __name__ == "__main__":
    unittest.main(verbosity=2)
