# SPDX-License-Identifier: Apache-2.0
"""HTTP/2 attacks on a gRPC port, and a harness that measures what they do to the server.

The attacks (each bounded in connections, streams, bytes and seconds):
  rapid_reset        HEADERS then RST_STREAM in a loop (CVE-2023-44487; issue 17, D6)
  continuation_flood one HEADERS then CONTINUATION frames carrying an HPACK varint that never
                     ends, 0x80 bytes: leading zeros (CVE-2023-33953; D7)
  incomplete_messages K connections x S streams, each a 5-byte gRPC prefix announcing 4 MiB,
                     then part of it, never END_STREAM (D9)
Frames are written raw (a rapid reset needs tens of thousands of streams a second, and an
endless varint is no header block python3-h2 would encode); the header block is encoded
once with python3-h2's HPACK encoder (literals never indexed, so it can be replayed).
The harness (Measure) samples the server's RSS and CPU from /proc, probes gRPC health on
its own connection and runs a well-behaved client on another one. Each attack runs in its
own threads; nothing here is shared between attacks, and Measure's counters are read only
after stop(). Run with Debian's /usr/bin/python3 (python3-h2, python3-grpcio).
"""

import os
import socket
import struct
import threading
import time

import hpack

import proc_util
from proc_util import rss_bytes

PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n"
DATA, HEADERS, RST_STREAM, SETTINGS, PING, GOAWAY, WINDOW_UPDATE, CONTINUATION = (
    0x0, 0x1, 0x3, 0x4, 0x6, 0x7, 0x8, 0x9)
END_STREAM, END_HEADERS, ACK = 0x1, 0x4, 0x1
CANCEL = 0x8
GRPC_PATH = "/evasion.v1.EvasionService/InterceptTime"


def frame(kind, flags, stream_id, payload=b""):
    return struct.pack(">I", len(payload))[1:] + bytes([kind, flags]) + \
        struct.pack(">I", stream_id & 0x7FFFFFFF) + payload


def grpc_header_block(authority, path=GRPC_PATH):
    """One reusable HPACK block: indexed static entries and never-indexed literals only."""
    enc = hpack.Encoder()
    headers = [hpack.NeverIndexedHeaderTuple(k, v) for k, v in [
        (":method", "POST"), (":scheme", "http"), (":path", path),
        (":authority", authority), ("content-type", "application/grpc"), ("te", "trailers")]]
    return enc.encode(headers, huffman=True)


class Result:
    """What one attack saw: frames and bytes sent, how and when the peer ended it."""

    def __init__(self, name):
        self.name = name
        self.connections = 0
        self.refused = 0          # connect() failed or closed before the preface was read
        self.streams = 0
        self.bytes_sent = 0
        self.goaway = 0           # connections that received a GOAWAY
        self.rst_received = 0     # RST_STREAM frames received
        self.closed = 0           # connections the peer closed (EOF, reset or GOAWAY)
        self.close_seconds = []   # per closed connection: seconds from its first frame
        self.stalled = 0          # writes that timed out: the peer stopped reading
        self.open_at_end = []     # ages (s) of the connections still open when time was up
        self.errors = []          # how writes failed when the peer closed (exception names)
        self.seconds = 0.0
        self.lock = threading.Lock()

    def add(self, **kw):
        with self.lock:
            for k, v in kw.items():
                if isinstance(getattr(self, k), list):
                    getattr(self, k).extend(v if isinstance(v, list) else [v])
                else:
                    setattr(self, k, getattr(self, k) + v)

    def summary(self):
        worst_close = max(self.close_seconds) if self.close_seconds else None
        median_close = percentile(self.close_seconds, 0.5)
        return (f"{self.name}: {self.connections} connections ({self.refused} refused), "
                f"{self.streams} streams, {self.bytes_sent / 1e6:.1f} MB sent in "
                f"{self.seconds:.1f} s; peer closed {self.closed} (GOAWAY {self.goaway}, "
                f"median close {median_close if median_close is None else round(median_close, 2)} s, "
                f"slowest {worst_close if worst_close is None else round(worst_close, 2)} s), "
                f"{len(self.open_at_end)} still open at the end, "
                f"RST_STREAM received {self.rst_received}, writes stalled {self.stalled}, "
                f"write errors {sorted(set(self.errors))}")


class _Conn:
    """One raw HTTP/2 client connection: writes frames, reads (and answers) what comes back."""

    def __init__(self, host, port, source, result, timeout=2.0):
        self.result = result
        self.timeout = timeout
        self.sock = socket.create_connection((host, port), timeout=timeout,
                                             source_address=(source, 0) if source else None)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.inbuf = b""
        self.peer_closed = False
        self.goaway = False
        self.peer_initial_window = 65535
        self.conn_window = 65535
        self.stream_windows = {}
        self.started = time.monotonic()
        # Initial window 16 MiB for what the peer sends us (we never read bodies slowly).
        self.send(PREFACE + frame(SETTINGS, 0, 0, struct.pack(">HI", 0x4, 1 << 24)) +
                  frame(WINDOW_UPDATE, 0, 0, struct.pack(">I", (1 << 24))))

    def send(self, data):
        """False if the peer closed the connection, or (counted in `stalled`) did not read
        within the timeout: a peer that stops reading has not closed it."""
        try:
            self.sock.sendall(data)
            self.result.add(bytes_sent=len(data))
            return True
        except socket.timeout:
            self.result.add(stalled=1)
            return False
        except OSError as e:
            self.result.add(errors=[type(e).__name__])
            self._closed()
            return False

    def _closed(self):
        if not self.peer_closed:
            self.peer_closed = True
            self.result.add(closed=1, close_seconds=time.monotonic() - self.started)

    def poll(self, wait=0.0):
        """Reads what is there (up to `wait` seconds), answers SETTINGS and PING."""
        if self.peer_closed:
            return
        self.sock.settimeout(wait if wait > 0 else 0.0)
        try:
            while True:
                chunk = self.sock.recv(1 << 20)
                if not chunk:
                    self._closed()
                    return
                self.inbuf += chunk
                self._parse()
                self.sock.settimeout(0.0)
        except (BlockingIOError, socket.timeout):
            pass
        except OSError:
            self._closed()
        finally:
            self.sock.settimeout(self.timeout)  # writes block again (bounded)

    def _parse(self):
        while len(self.inbuf) >= 9:
            length = int.from_bytes(self.inbuf[:3], "big")
            if len(self.inbuf) < 9 + length:
                return
            kind, flags = self.inbuf[3], self.inbuf[4]
            sid = int.from_bytes(self.inbuf[5:9], "big") & 0x7FFFFFFF
            payload = self.inbuf[9:9 + length]
            self.inbuf = self.inbuf[9 + length:]
            if kind == SETTINGS and not flags & ACK:
                for i in range(0, len(payload) - 5, 6):
                    ident, value = struct.unpack(">HI", payload[i:i + 6])
                    if ident == 0x4:
                        delta = value - self.peer_initial_window
                        self.peer_initial_window = value
                        for s in self.stream_windows:
                            self.stream_windows[s] += delta
                self.send(frame(SETTINGS, ACK, 0))
            elif kind == PING and not flags & ACK:
                self.send(frame(PING, ACK, 0, payload))
            elif kind == WINDOW_UPDATE:
                inc = int.from_bytes(payload[:4], "big") & 0x7FFFFFFF
                if sid == 0:
                    self.conn_window += inc
                elif sid in self.stream_windows:
                    self.stream_windows[sid] += inc
            elif kind == RST_STREAM:
                self.result.add(rst_received=1)
                self.stream_windows.pop(sid, None)
            elif kind == GOAWAY:
                if not self.goaway:
                    self.goaway = True
                    self.result.add(goaway=1)
                    self._closed()

    def close(self):
        if not self.peer_closed:
            self.result.add(open_at_end=time.monotonic() - self.started)
        try:
            self.sock.close()
        except OSError:
            pass


def _open(host, port, source, result, **counts):
    """A _Conn counted in result (connections=1 and `counts`), or None counted as refused."""
    try:
        conn = _Conn(host, port, source, result)
    except OSError:
        result.add(refused=1)
        return None
    result.add(connections=1, **counts)
    return conn


def _run_threads(target, connections):
    threads = [threading.Thread(target=target, args=(i,), daemon=True) for i in range(connections)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def rapid_reset(host, port, connections=4, seconds=10.0, max_streams=20_000_000,
                batch=50, source=None, reconnect=True):
    """`batch` HEADERS, then their `batch` RST_STREAM(CANCEL), again and again, on each of
    `connections` (batch <= the peer's concurrent-stream limit, 100 for HAProxy).

    A connection the peer closes is opened again (if `reconnect`) until `seconds` are up;
    each connection stops at max_streams // connections streams.
    """
    result = Result("rapid reset")
    authority = f"{host}:{port}"
    block = grpc_header_block(authority)
    per_conn = max_streams // connections
    start = time.monotonic()
    end = start + seconds

    def worker(_):
        sent = 0
        while time.monotonic() < end and sent < per_conn:
            conn = _open(host, port, source, result)
            if conn is None:
                time.sleep(0.05)
                continue
            sid = 1
            while time.monotonic() < end and sent < per_conn and not conn.peer_closed:
                # The batch's HEADERS in one write, then their RST_STREAMs in another, so
                # that a proxy has read (and may have forwarded) each stream before its
                # reset arrives: a pair in one read may be dropped before any rule sees it.
                ids = range(sid, sid + 2 * batch, 2)
                if not conn.send(b"".join(frame(HEADERS, END_HEADERS, s, block) for s in ids)):
                    break
                if not conn.send(b"".join(frame(RST_STREAM, 0, s, struct.pack(">I", CANCEL))
                                          for s in ids)):
                    break
                sid += 2 * batch
                sent += batch
                result.add(streams=batch)
                conn.poll()
                if sid > 0x7FFFFF00:
                    break
            conn.poll(0.2 if not conn.peer_closed else 0)
            conn.close()
            if not reconnect:
                break

    _run_threads(worker, connections)
    result.seconds = time.monotonic() - start
    return result


def continuation_flood(host, port, connections=2, seconds=10.0, max_bytes=256 << 20,
                       frame_bytes=16384, source=None):
    """One HEADERS without END_HEADERS, then CONTINUATION frames of 0x80 bytes: an HPACK
    literal whose length varint never ends. Stops at the peer's close, `seconds` or
    max_bytes // connections bytes per connection. No reconnect: the measure is whether
    and when the peer ends the connection."""
    result = Result("CONTINUATION flood")
    start = time.monotonic()
    end = start + seconds
    per_conn = max_bytes // connections
    # 0x00: literal without indexing, new name; 0x7f: name length 127 and a varint that
    # goes on: 0x80 bytes add nothing to its value (an endless run of leading zeros).
    head = frame(HEADERS, 0, 1, b"\x00\x7f")
    cont = frame(CONTINUATION, 0, 1, b"\x80" * frame_bytes)

    def worker(_):
        conn = _open(host, port, source, result, streams=1)
        if conn is None:
            return
        sent = 0
        # After the peer's SETTINGS, as a client would: sent at once with the preface, a
        # burst of 3 MB was sometimes refused (the connection closed) by grpc 1.51.
        conn.poll(0.2)
        if conn.send(head):
            while time.monotonic() < end and sent < per_conn and not conn.peer_closed:
                if not conn.send(cont * 16):
                    break
                sent += 16 * len(cont)
                conn.poll()
        # Wait (bounded) for the peer to end it, so time-to-close is measured.
        while time.monotonic() < end and not conn.peer_closed:
            conn.poll(0.1)
        conn.close()

    _run_threads(worker, connections)
    result.seconds = time.monotonic() - start
    return result


def incomplete_messages(host, port, connections=4, streams=120, seconds=10.0,
                        announced=4 << 20, send_fraction=0.99, max_bytes=2 << 30,
                        source=None, hold=True):
    """On each connection, `streams` streams; each sends a gRPC prefix announcing
    `announced` bytes, then as much of send_fraction * announced as flow control allows,
    never END_STREAM. Stops at `seconds` or max_bytes in all; with `hold` the connections
    stay open (and their streams unfinished) until `seconds` are up."""
    result = Result("incomplete 4 MiB messages")
    authority = f"{host}:{port}"
    block = grpc_header_block(authority)
    start = time.monotonic()
    end = start + seconds
    budget = [max_bytes]
    budget_lock = threading.Lock()
    body_len = int(announced * send_fraction)
    chunk = b"\0" * 16384

    def take(n):
        with budget_lock:
            n = min(n, budget[0])
            budget[0] -= n
            return n

    def worker(_):
        conn = _open(host, port, source, result)
        if conn is None:
            return
        conn.poll(0.2)
        left = {}
        for i in range(streams):
            sid = 1 + 2 * i
            prefix = b"\0" + struct.pack(">I", announced)
            conn.stream_windows[sid] = conn.peer_initial_window
            if not conn.send(frame(HEADERS, END_HEADERS, sid, block)):
                break
            left[sid] = body_len
            conn.stream_windows[sid] -= 5
            conn.conn_window -= 5
            if not conn.send(frame(DATA, 0, sid, prefix)):
                break
            result.add(streams=1)
        while time.monotonic() < end and not conn.peer_closed and left:
            progressed = False
            for sid in list(left):
                win = min(conn.stream_windows.get(sid, 0), conn.conn_window, left[sid], 16384)
                if sid not in conn.stream_windows:
                    del left[sid]
                    continue
                if win <= 0:
                    continue
                win = take(win)
                if win <= 0:
                    left.clear()
                    break
                if not conn.send(frame(DATA, 0, sid, chunk[:win])):
                    break
                conn.stream_windows[sid] -= win
                conn.conn_window -= win
                left[sid] -= win
                if left[sid] <= 0:
                    del left[sid]
                progressed = True
            conn.poll(0 if progressed else 0.05)
        while hold and time.monotonic() < end and not conn.peer_closed:
            conn.poll(0.1)
        conn.close()

    _run_threads(worker, connections)
    result.seconds = time.monotonic() - start
    return result


# --------------------------------------------------------------------------- measuring

def rss_mb(pid):
    """VmRSS in MiB; 0 once the process is gone."""
    try:
        return rss_bytes(pid) / float(1 << 20)
    except (OSError, RuntimeError):
        return 0.0


def cpu_seconds(pid):
    """utime + stime; 0 once the process is gone."""
    try:
        return proc_util.cpu_seconds(pid)
    except OSError:
        return 0.0


def percentile(values, q):
    if not values:
        return None
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


class Measure:
    """Samples a server's RSS (every 50 ms) and CPU, probes gRPC health every 100 ms and
    runs a well-behaved client (InterceptTime every 50 ms) while an attack runs; kills the
    process whose RSS passes kill_rss_mb (then `killed` is True). Use as a context manager;
    read the numbers after it exits.

    `target` is host:port for the two gRPC clients (the server or the front); each has its
    own channel (so its own connection). `pids` are the processes measured (the server,
    and the front if there is one); RSS and CPU are reported for each.
    """

    def __init__(self, stubs, target, pids, kill_pid=None, kill_rss_mb=2048,
                 probe_timeout=5.0, call_timeout=5.0):
        import grpc
        self.grpc = grpc
        self.stubs = stubs
        self.target = target
        self.pids = list(pids)
        self.kill_pid = kill_pid if kill_pid is not None else self.pids[0]
        self.kill_rss_mb = kill_rss_mb
        self.probe_timeout = probe_timeout
        self.call_timeout = call_timeout
        self.stop_event = threading.Event()
        self.killed = False
        self.rss_start = {}
        self.rss_max = {}
        self.rss_end = {}
        self.cpu = {}
        self.health_latencies = []   # seconds, successful probes
        self.health_failures = []    # status code names
        self.calls_ok = 0
        self.call_errors = []        # status code names
        self.seconds = 0.0
        self._threads = []

    def _channel(self, tag):
        # Distinct channel args: grpcio shares no subchannel (connection) between them.
        return self.grpc.insecure_channel(self.target, options=[
            ("grpc.use_local_subchannel_pool", 1), ("evasion.front_test", tag)])

    def __enter__(self):
        self.t0 = time.monotonic()
        self._cpu0 = {p: cpu_seconds(p) for p in self.pids}
        for p in self.pids:
            self.rss_start[p] = self.rss_max[p] = rss_mb(p)
        self._health_ch = self._channel("health")
        self._client_ch = self._channel("client")
        # Connect both before the attack starts: a failed first connect is not the attack's.
        for ch in (self._health_ch, self._client_ch):
            self.grpc.channel_ready_future(ch).result(timeout=10)
        for fn in (self._sample, self._probe, self._client):
            t = threading.Thread(target=fn, daemon=True)
            t.start()
            self._threads.append(t)
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def stop(self):
        if self.stop_event.is_set():
            return
        self.stop_event.set()
        for t in self._threads:
            t.join(timeout=self.probe_timeout + self.call_timeout + 2)
        self.seconds = time.monotonic() - self.t0
        for p in self.pids:
            self.rss_end[p] = rss_mb(p)
            self.cpu[p] = 100.0 * (cpu_seconds(p) - self._cpu0[p]) / max(self.seconds, 1e-9)
        self._health_ch.close()
        self._client_ch.close()

    def _sample(self):
        while not self.stop_event.is_set():
            for p in self.pids:
                r = rss_mb(p)
                self.rss_max[p] = max(self.rss_max[p], r)
                if p == self.kill_pid and r > self.kill_rss_mb and not self.killed:
                    self.killed = True
                    try:
                        os.kill(p, 9)
                    except OSError:
                        pass
            self.stop_event.wait(0.05)

    def _probe(self):
        stub = self.stubs["health_pb2_grpc"].HealthStub(self._health_ch)
        req = self.stubs["health_pb2"].HealthCheckRequest(service="")
        while not self.stop_event.is_set():
            t = time.monotonic()
            try:
                stub.Check(req, timeout=self.probe_timeout)
                self.health_latencies.append(time.monotonic() - t)
            except self.grpc.RpcError as e:
                self.health_failures.append(e.code().name)
            self.stop_event.wait(0.1)

    def _client(self):
        pb = self.stubs["evasion_pb2"]
        stub = self.stubs["evasion_pb2_grpc"].EvasionServiceStub(self._client_ch)
        req = pb.InterceptTimeRequest(pursuer=pb.Point(),
                                      evaders=[pb.Point(x=i - 2.0, y=i + 1.0) for i in range(5)],
                                      speeds=[0.4] * 5)
        while not self.stop_event.is_set():
            try:
                stub.InterceptTime(req, timeout=self.call_timeout)
                self.calls_ok += 1
            except self.grpc.RpcError as e:
                self.call_errors.append(e.code().name)
            self.stop_event.wait(0.05)

    def health_p99_ms(self):
        p = percentile(self.health_latencies, 0.99)
        return None if p is None else 1000.0 * p

    def summary(self, names):
        parts = []
        for p in self.pids:
            parts.append(f"{names.get(p, p)} RSS {self.rss_start[p]:.0f} -> max "
                         f"{self.rss_max[p]:.0f} MB (+{self.rss_max[p] - self.rss_start[p]:.0f}), "
                         f"end {self.rss_end[p]:.0f}, CPU {self.cpu[p]:.0f} %")
        p99 = self.health_p99_ms()
        parts.append(f"health {len(self.health_latencies)} ok, {len(self.health_failures)} "
                     f"failed, p99 {'-' if p99 is None else f'{p99:.1f}'} ms")
        parts.append(f"client {self.calls_ok} ok, {len(self.call_errors)} errors "
                     f"{sorted(set(self.call_errors))}")
        if self.killed:
            parts.append(f"KILLED at RSS > {self.kill_rss_mb} MB")
        return "; ".join(parts)
