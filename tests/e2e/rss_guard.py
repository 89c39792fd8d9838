# SPDX-License-Identifier: Apache-2.0
"""RssGuard: a thread that SIGKILLs a test's server when its resident memory passes a bound,
so that a test which makes the server grow cannot take the machine with it; the test then
fails on the guard's `tripped` message. Use as a context manager around the load, or
start() and stop() around it; `peak` is the highest RSS seen (a test may reset it)."""

import os
import signal
import threading

from proc_util import rss_bytes


class RssGuard:
    def __init__(self, proc, limit_bytes, period=0.05):
        self.proc, self.limit, self.period = proc, limit_bytes, period
        self.tripped = None
        self.peak = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.wait(self.period) and self.proc.poll() is None:
            try:
                rss = rss_bytes(self.proc.pid)
            except (OSError, RuntimeError):
                return
            self.peak = max(self.peak, rss)
            if rss > self.limit:
                self.tripped = f"server RSS {rss} bytes passed the bound of {self.limit}; killed"
                os.kill(self.proc.pid, signal.SIGKILL)
                return

    @property
    def killed(self):
        return self.tripped is not None

    def start(self):
        self._thread.start()

    def stop(self, timeout=None):
        self._stop.set()
        self._thread.join(timeout)

    def __enter__(self):
        self.start()
        return self

    def __exit__(self, *exc):
        self.stop()
        return False
