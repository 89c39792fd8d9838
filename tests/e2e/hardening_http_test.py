#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Issue 17's HTTP rows (D1-D5, L1, L2, L4) as bounded attacks on the real evasion-server
binary, with raw sockets, ssl and openssl s_client as clients. Each test asserts its bound:
the server's RSS growth (VmRSS from /proc), the time until the server closes, the status
and that the connection is closed, and /healthz answering on other connections meanwhile
(p99 bound). Every attack loop is bounded in bytes and in seconds, and a guard thread kills
the server if its RSS passes GUARD_RSS. docs/security.md's "Attack table" quotes these."""

import json
import os
import select
import shutil
import socket
import ssl
import subprocess
import tempfile
import threading
import time
import unittest

import harness
from proc_util import rss_bytes
from rss_guard import RssGuard

MiB = 1 << 20
GUARD_RSS = 1536 * MiB    # the server is killed past it (a broken bound must not OOM CI)
FRAMING = 65536           # the server's budget for header + chunk framing + trailers
HEADER_TIMEOUT_MS = 1000  # small timeouts keep the file well under 60 s
# --http-max-body-bytes-in-flight for the main server, and D2's connections. CI runs the
# defaults; EVASION_D2_BUDGET_MIB=1024 EVASION_D2_CONNECTIONS=200 is the scale
# (docs/security.md quotes both, with and without malloc_trim).
BODY_BUDGET = int(os.environ.get("EVASION_D2_BUDGET_MIB", "24")) * MiB
D2_CONNECTIONS = int(os.environ.get("EVASION_D2_CONNECTIONS", "40"))
HEALTH_P99_S = 0.5        # /healthz on another connection while an attack runs


class HealthProbe(threading.Thread):
    """GET /healthz on a fresh connection every 20 ms; latencies (s) and failures."""

    def __init__(self, port, context=None):
        super().__init__(daemon=True)
        self.port, self.context = port, context
        self.latencies, self.failures = [], []
        self.stop = threading.Event()

    def run(self):
        while not self.stop.wait(0.02):
            start = time.monotonic()
            try:
                s = socket.create_connection(("127.0.0.1", self.port), timeout=5)
                if self.context is not None:
                    s = self.context.wrap_socket(s, server_hostname="localhost")
                s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
                data = harness.read_until_eof(s, 4096)
                s.close()
                if not data.startswith(b"HTTP/1.1 200"):
                    self.failures.append(data[:80])
            except OSError as e:
                self.failures.append(repr(e))
            self.latencies.append(time.monotonic() - start)

    def p99(self):
        xs = sorted(self.latencies)
        return xs[min(len(xs) - 1, int(0.99 * len(xs)))] if xs else float("inf")


def read_response(s, timeout):
    """One HTTP response (status, headers dict, body) and whether the server then closed."""
    s.settimeout(timeout)
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = s.recv(65536)
        if not chunk:
            raise AssertionError(f"closed before a response: {data[:200]!r}")
        data += chunk
    head, _, rest = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {k.strip().lower(): v.strip()
               for k, _, v in (line.partition(":") for line in lines[1:])}
    length = int(headers.get("content-length", "0"))
    while len(rest) < length:
        chunk = s.recv(65536)
        if not chunk:
            break
        rest += chunk
    return status, headers, rest[:length], rest[length:]


def wait_closed(s, timeout):
    """Seconds until the server closes `s` (EOF or reset), reading and dropping what comes."""
    start = time.monotonic()
    s.settimeout(0.2)
    while time.monotonic() - start < timeout:
        try:
            if not s.recv(65536):
                return time.monotonic() - start
        except socket.timeout:
            continue
        except (ConnectionResetError, ssl.SSLError, OSError):
            return time.monotonic() - start
    return None


def flood(s, head, filler, max_bytes, max_seconds):
    """Sends head, then `filler` repeatedly (never the end of the line it opens) until the
    server answers, max_bytes or max_seconds. Returns (bytes sent, response bytes so far)."""
    s.setblocking(False)
    sent, out = 0, b""
    pending = head
    end = time.monotonic() + max_seconds
    while time.monotonic() < end:
        readable, writable, _ = select.select([s], [s] if sent < max_bytes else [], [], 0.05)
        if readable:
            try:
                chunk = s.recv(65536)
            except (ConnectionResetError, BlockingIOError):
                chunk = b""
            out += chunk
            if not chunk or b"\r\n\r\n" in out:
                break
        if writable:
            if not pending:
                pending = filler
            try:
                n = s.send(pending)
            except (BrokenPipeError, ConnectionResetError, BlockingIOError):
                n = 0
            sent += n
            pending = pending[n:]
    s.setblocking(True)
    return sent, out


def status_of(raw):
    return int(raw.split(b" ", 2)[1]) if raw.startswith(b"HTTP/1.1 ") else None


def body_of(raw):
    return json.loads(raw.partition(b"\r\n\r\n")[2] or b"{}")


class Attacked:
    """A server with an RSS guard and a health probe; bounds checked by the test."""

    def __init__(self, test, server, context=None):
        self.test, self.server, self.context = test, server, context

    def __enter__(self):
        self.base = rss_bytes(self.server.proc.pid)
        self.guard = RssGuard(self.server.proc, GUARD_RSS, period=0.02)
        self.probe = HealthProbe(self.server.http_port, self.context)
        self.guard.start()
        self.probe.start()
        return self

    def __exit__(self, *exc):
        self.probe.stop.set()
        self.probe.join(10)
        self.guard.stop(10)
        self.test.assertFalse(self.guard.killed, f"RSS passed {GUARD_RSS} bytes")

    def growth(self):
        return max(self.guard.peak, rss_bytes(self.server.proc.pid)) - self.base

    def check_health(self):
        harness.wait_for(lambda: len(self.probe.latencies) >= 5, timeout=5)
        self.test.assertEqual(self.probe.failures, [])
        self.test.assertGreater(len(self.probe.latencies), 0)
        self.test.assertLess(self.probe.p99(), HEALTH_P99_S)
        return self.probe.p99()


def report(name, **numbers):
    # Numbers for docs/security.md's attack table (run the file and read its stderr).
    print(f"[hardening_http] {name}: " +
          ", ".join(f"{k}={v:.3f}" if isinstance(v, float) else f"{k}={v}"
                    for k, v in numbers.items()), file=os.sys.stderr, flush=True)


class HardeningHttpTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = harness.Server(
            "--http-header-timeout-ms", str(HEADER_TIMEOUT_MS), "--http-body-timeout-ms",
            "20000", "--http-idle-timeout-ms", "20000", "--http-max-body-bytes-in-flight",
            str(BODY_BUDGET), "--workers", "2").__enter__()

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)

    def connect(self):
        return socket.create_connection(("127.0.0.1", self.server.http_port), timeout=10)

    # D1: one chunked request whose framing never ends, repeated on new connections for
    # about a second (at most 40 times) while /healthz is probed.
    def run_framing_attack(self, name, head, filler):
        runs, sent_max, answered_max, closed_max = 0, 0, 0.0, 0.0
        with Attacked(self, self.server) as a:
            end = time.monotonic() + 1.0
            while runs < 40 and (runs == 0 or time.monotonic() < end):
                s = self.connect()
                start = time.monotonic()
                sent, out = flood(s, head, filler, max_bytes=64 * MiB, max_seconds=10)
                answered = time.monotonic() - start
                closed = wait_closed(s, 5)
                s.close()
                self.assertEqual(status_of(out), 400, out[:300])
                self.assertIn(str(FRAMING), body_of(out)["message"])
                self.assertIsNotNone(closed, "the connection stayed open")
                runs += 1
                sent_max = max(sent_max, sent)
                answered_max = max(answered_max, answered)
                closed_max = max(closed_max, closed)
            growth = a.growth()
            self.assertLess(growth, 32 * MiB)
            p99 = a.check_health()
        report(name, runs=runs, sent_bytes_max=sent_max, answered_s_max=answered_max,
               closed_after_answer_s_max=closed_max, rss_growth_mb=growth / MiB,
               health_p99_s=p99, health_probes=len(a.probe.latencies))

    def test_d1_chunk_extension_that_never_ends(self):
        self.run_framing_attack(
            "D1 chunk extension",
            b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
            b"1;ext=", b"a" * 65536)

    def test_d1_chunk_size_digits_that_never_end(self):
        self.run_framing_attack(
            "D1 chunk-size digits",
            b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n",
            b"0" * 65536)

    def test_d1_trailer_that_never_ends(self):
        self.run_framing_attack(
            "D1 trailer",
            b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
            b"2\r\n{}\r\n0\r\nX-Trailer: ", b"t" * 65536)

    def test_d1_many_tiny_chunks_count_their_framing(self):
        # 1-byte chunks: 6 bytes of framing per body byte, cut off at the budget.
        self.run_framing_attack(
            "D1 tiny chunks",
            b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n",
            b"1\r\n \r\n" * 8192)

    def test_d1_header_of_many_fields_counts_as_one_budget(self):
        # Beast 1.74 consumes header fields one by one and applies its header_limit to what
        # is left unconsumed; the server's own count covers the whole header.
        fields = b"".join(b"X-F%05d: %s\r\n" % (i, b"v" * 50) for i in range(2000))
        s = self.connect()
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n" + fields + b"\r\n")
        status, headers, resp, _ = read_response(s, 10)
        self.assertEqual(status, 400, resp)
        self.assertIn("request header must be at most 65536 bytes", json.loads(resp)["message"])
        self.assertIsNotNone(wait_closed(s, 5))
        s.close()

    def test_d1_chunked_body_within_the_budget_is_served(self):
        body = json.dumps(harness.strategy_request(3)).encode()
        chunks = b"".join(b"%x;name=value\r\n%s\r\n" % (len(body[i:i + 7]), body[i:i + 7])
                          for i in range(0, len(body), 7))
        s = self.connect()
        s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                  + chunks + b"0\r\nX-Checksum: 1\r\n\r\n")
        status, _, resp, _ = read_response(s, 10)
        s.close()
        self.assertEqual(status, 200, resp)
        self.assertIn("speeds", json.loads(resp))

    # D2: many connections each holding a (4 MiB - 1) body.
    def hold_bodies(self, count, chunked):
        """count connections, each sending its header and then all of a (4 MiB - 1) body
        but its last byte (chunked: no last chunk). Returns the sockets and for each
        None (held by the server), "closed", or the status it was answered with."""
        conns, statuses, refusals = [], [], []
        body_len = 4 * MiB - 1
        piece = b" " * 65536
        for _ in range(count):
            s = self.connect()
            if chunked:
                s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked"
                          b"\r\n\r\n")
            else:
                s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n"
                          % body_len)
            conns.append(s)
            left = body_len - 1
            while left > 0:
                if select.select([s], [], [], 0)[0]:
                    break  # answered (503) before the whole body was taken
                n = min(left, len(piece))
                try:
                    s.sendall((b"%x\r\n" % n) + piece[:n] + b"\r\n" if chunked else piece[:n])
                except OSError:
                    break
                left -= n
        time.sleep(0.3)
        for s in conns:
            s.settimeout(0.05)
            try:
                data = s.recv(65536)
            except socket.timeout:
                statuses.append(None)  # still held by the server
                continue
            except ConnectionResetError:
                data = b""
            statuses.append(status_of(data) if data else "closed")
            if data and status_of(data) == 503:
                refusals.append(data)
        return conns, statuses, refusals

    def run_body_hold(self, name, chunked):
        with Attacked(self, self.server) as a:
            start = time.monotonic()
            # A large request first, as real traffic would have had: once glibc frees a
            # 4 MiB mmap'ed block it raises its mmap threshold, so the bodies below come
            # from the heap, which only malloc_trim gives back (L4).
            s = self.connect()
            big = json.dumps({"k" * (4 * MiB - 64): 1}).encode()
            s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n"
                      % len(big) + big)
            self.assertEqual(read_response(s, 20)[0], 400)
            s.close()
            time.sleep(0.3)
            a.base, a.guard.peak = rss_bytes(self.server.proc.pid), 0
            conns, statuses, refusals = self.hold_bodies(D2_CONNECTIONS, chunked)
            held = statuses.count(None)
            growth = a.growth()
            for s in conns:
                s.close()
            # The bodies are freed and malloc_trim gives the pages back (L4).
            time.sleep(0.5)
            after = rss_bytes(self.server.proc.pid) - a.base
            elapsed = time.monotonic() - start
            p99 = a.check_health()
        self.assertGreater(held, 0)
        self.assertLessEqual(held * (4 * MiB - 1), BODY_BUDGET + 8 * MiB)
        self.assertEqual(statuses.count(503), D2_CONNECTIONS - held, statuses)
        for raw in refusals[:3]:
            self.assertIn(b"\r\nRetry-After: 1\r\n", raw)
            self.assertIn("--http-max-body-bytes-in-flight", body_of(raw)["message"])
        self.assertLess(growth, BODY_BUDGET + 40 * MiB)
        self.assertLess(after, 24 * MiB)
        report(name, connections=D2_CONNECTIONS, held=held, refused_503=statuses.count(503),
               rss_growth_mb=growth / MiB, rss_after_close_mb=after / MiB,
               seconds=elapsed, health_p99_s=p99)

    def test_d2_held_content_length_bodies_are_bounded_server_wide(self):
        self.run_body_hold("D2 Content-Length", chunked=False)

    def test_d2_held_chunked_bodies_are_bounded_server_wide(self):
        self.run_body_hold("D2 chunked", chunked=True)

    # D3: a slow header is closed at the header timeout, not the idle timeout.
    def slow_header(self, s, name):
        s.sendall(b"POST /v1/strategy HTTP/1.1\r\n")
        start = time.monotonic()
        closed = None
        while time.monotonic() - start < 6:
            try:
                s.sendall(b"X")
            except (BrokenPipeError, ConnectionResetError, ssl.SSLError, OSError):
                closed = time.monotonic() - start
                break
            r, _, _ = select.select([s], [], [], 0.2)
            if r:
                try:
                    if not s.recv(4096):
                        closed = time.monotonic() - start
                        break
                except (ConnectionResetError, ssl.SSLError, OSError):
                    closed = time.monotonic() - start
                    break
        s.close()
        self.assertIsNotNone(closed, "a slow header outlived 6 s")
        self.assertGreater(closed, HEADER_TIMEOUT_MS / 1000 - 0.2)
        self.assertLess(closed, HEADER_TIMEOUT_MS / 1000 + 1.0)
        report(name, header_timeout_s=HEADER_TIMEOUT_MS / 1000, closed_after_s=closed)

    def test_d3_slow_header_is_closed_at_the_header_timeout(self):
        self.slow_header(self.connect(), "D3 slow header (plain)")

    def test_d3_header_timeout_runs_again_for_the_next_request(self):
        s = self.connect()
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        self.assertEqual(read_response(s, 5)[0], 200)
        self.slow_header(s, "D3 slow second header")

    # D4: Transfer-Encoding whose last coding is not chunked.
    def test_d4_transfer_encoding_not_ending_in_chunked_is_refused_and_closed(self):
        smuggled = b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
        for codings, status in [([b"gzip"], 400), ([b"identity"], 400),
                                ([b"chunked, identity"], 400), ([b"chunked", b"gzip"], 400),
                                ([b"gzip, chunked"], 501)]:
            with self.subTest(codings=codings):
                s = self.connect()
                head = b"".join(b"Transfer-Encoding: %s\r\n" % c for c in codings)
                body = b"%x\r\n%s\r\n0\r\n\r\n" % (len(smuggled), smuggled) \
                    if codings[-1].endswith(b"chunked") else smuggled
                s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\n" + head + b"\r\n" + body)
                got, headers, resp, rest = read_response(s, 5)
                self.assertEqual(got, status, resp)
                self.assertIn("Transfer-Encoding", json.loads(resp)["message"])
                self.assertEqual(headers.get("connection"), "close")
                # No second (smuggled) response: the next thing is the close.
                self.assertNotIn(b"HTTP/1.1", rest)
                closed = wait_closed(s, 3)
                self.assertIsNotNone(closed)
                s.close()
                report(f"D4 Transfer-Encoding {b', '.join(codings).decode()}", status=got,
                       closed_after_answer_s=closed)

    # D5: echoed input is cut to a short prefix, in the answer and in the log.
    def test_d5_huge_echoed_input_is_cut_in_answers_and_log_lines(self):
        huge_key = "k" * (4 * MiB - 64)
        cases = [
            ("POST", "/v1/strategy", {}, json.dumps({huge_key: 1}), 400, "bytes): Cannot find"),
            ("POST", "/v1/strategy", {}, json.dumps({"u_max": "9" * MiB + "x"}), 400, "invalid value"),
            ("GET", "/" + "p" * 30000, {}, None, 404, "no endpoint at /ppp"),
            ("M" * 8000, "/v1/strategy", {}, None, 405, "method MMM"),
            ("POST", "/v1/strategy", {"X-Request-Timeout-Ms": "1" * 30000 + "x"},
             json.dumps(harness.strategy_request(2)), 400, "X-Request-Timeout-Ms"),
        ]
        longest_answer = 0
        for method, path, headers, body, status, expect in cases:
            with self.subTest(method=method[:8], path=path[:16]):
                s = self.connect()
                data = body.encode() if body is not None else b""
                head = "".join(f"{k}: {v}\r\n" for k, v in headers.items())
                s.sendall(f"{method} {path} HTTP/1.1\r\nHost: x\r\n{head}"
                          f"Content-Length: {len(data)}\r\n\r\n".encode() + data)
                got, _, resp, _ = read_response(s, 20)
                s.close()
                self.assertEqual(got, status, resp[:300])
                self.assertIn(expect, json.loads(resp)["message"])
                self.assertLess(len(resp), 1024)
                longest_answer = max(longest_answer, len(resp))
        longest = max(len(line) for line in self.server.read_log().splitlines())
        self.assertLess(longest, 2048)
        report("D5 echoed input", longest_answer_bytes=longest_answer, longest_log_line=longest)

    # L1: silent connections to the metrics port do not stall scrapes.
    def test_l1_silent_metrics_connections_do_not_stall_a_scrape(self):
        silent = [socket.create_connection(("127.0.0.1", self.server.metrics_port))
                  for _ in range(3)]
        try:
            time.sleep(0.2)
            start = time.monotonic()
            status, text, _ = harness.http(
                "GET", f"http://127.0.0.1:{self.server.metrics_port}/metrics", timeout=10)
            scrape = time.monotonic() - start
            self.assertEqual(status, 200)
            self.assertIn("evasion_", text)
            self.assertLess(scrape, 2.0)
            # civetweb's request timeout (5 s) closes a silent connection.
            closed = wait_closed(silent[0], 8)
            self.assertIsNotNone(closed, "a silent metrics connection outlived 8 s")
        finally:
            for s in silent:
                s.close()
        report("L1 metrics", silent_connections=3, scrape_s=scrape, silent_closed_after_s=closed)


def openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


class HardeningHttpsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="evasion-hardening-tls-")
        openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj",
                "/CN=localhost", "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost",
                "-keyout", "server.key", "-out", "server.pem", cwd=cls.dir)
        cls.server = harness.Server(
            "--http-header-timeout-ms", str(HEADER_TIMEOUT_MS), "--http-idle-timeout-ms",
            "20000", "--tls-cert", os.path.join(cls.dir, "server.pem"), "--tls-key",
            os.path.join(cls.dir, "server.key")).__enter__()
        cls.context = ssl.create_default_context(cafile=os.path.join(cls.dir, "server.pem"))

    @classmethod
    def tearDownClass(cls):
        cls.server.__exit__(None, None, None)
        shutil.rmtree(cls.dir, ignore_errors=True)

    def tcp(self):
        return socket.create_connection(("127.0.0.1", self.server.http_port), timeout=10)

    # D3 over TLS: the handshake and then the header each get the header timeout.
    def test_d3_silent_tls_handshake_is_closed_at_the_header_timeout(self):
        s = self.tcp()
        closed = wait_closed(s, 6)
        s.close()
        self.assertIsNotNone(closed)
        self.assertLess(closed, HEADER_TIMEOUT_MS / 1000 + 1.0)
        report("D3 silent TLS handshake", closed_after_s=closed)

    def test_d3_slow_header_over_tls_is_closed_at_the_header_timeout(self):
        s = self.context.wrap_socket(self.tcp(), server_hostname="localhost")
        HardeningHttpTest.slow_header(self, s, "D3 slow header (TLS)")

    def test_d1_chunk_extension_over_tls(self):
        with Attacked(self, self.server, self.context) as a:
            s = self.context.wrap_socket(self.tcp(), server_hostname="localhost")
            s.sendall(b"POST /v1/strategy HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked"
                      b"\r\n\r\n1;")
            sent = 0
            s.settimeout(0.01)
            out = b""
            end = time.monotonic() + 10
            while sent < 32 * MiB and time.monotonic() < end and b"\r\n\r\n" not in out:
                try:
                    s.sendall(b"e" * 16384)
                    sent += 16384
                    out += s.recv(65536)
                except (socket.timeout, ssl.SSLWantReadError):
                    continue
                except (BrokenPipeError, ConnectionResetError, ssl.SSLError):
                    break
            s.settimeout(5)
            try:
                while b"\r\n\r\n" not in out:
                    chunk = s.recv(65536)
                    if not chunk:
                        break
                    out += chunk
            except (ConnectionResetError, ssl.SSLError, socket.timeout):
                pass
            s.close()
            self.assertEqual(status_of(out), 400, out[:200])
            self.assertLess(sent, 4 * MiB)
            self.assertLess(a.growth(), 32 * MiB)
            p99 = a.check_health()
        report("D1 chunk extension (TLS)", sent_bytes=sent, rss_growth_mb=a.growth() / MiB,
               health_p99_s=p99)

    # L2: ECDHE with AEAD only on TLS 1.2.
    def s_client(self, cipher):
        r = subprocess.run(
            ["openssl", "s_client", "-connect", f"127.0.0.1:{self.server.http_port}",
             "-tls1_2", "-cipher", cipher], input=b"", capture_output=True, timeout=20)
        return r.returncode, r.stdout.decode(errors="replace")

    def test_l2_tls12_offers_only_ecdhe_aead_suites(self):
        for cipher in ["AES128-SHA", "AES256-GCM-SHA384", "ECDHE-RSA-AES128-SHA",
                       "ECDHE-RSA-AES256-SHA384", "DHE-RSA-AES128-GCM-SHA256"]:
            with self.subTest(cipher=cipher):
                code, out = self.s_client(cipher)
                self.assertNotEqual(code, 0, out[-400:])
                self.assertNotIn(f"Cipher is {cipher}", out)
        for cipher in ["ECDHE-RSA-AES128-GCM-SHA256", "ECDHE-RSA-AES256-GCM-SHA384",
                       "ECDHE-RSA-CHACHA20-POLY1305"]:
            with self.subTest(cipher=cipher):
                code, out = self.s_client(cipher)
                self.assertEqual(code, 0, out[-400:])
                self.assertIn(f"Cipher is {cipher}", out)
        # TLS 1.3 still works (its suites are all AEAD).
        with socket.create_connection(("127.0.0.1", self.server.http_port), timeout=10) as t:
            with self.context.wrap_socket(t, server_hostname="localhost") as s:
                self.assertEqual(s.version(), "TLSv1.3")


if __name__ == "__main__":
    unittest.main(verbosity=2)
