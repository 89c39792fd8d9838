"""RssGuard: a thread that SIGKILLs a test's server when its resident memory passes a bound,
so that a test which makes the server grow cannot take the machine with it; the test then
fails on the guard's `tripped` message. Use as a context manager around the load."""

import os
import signal
import threading


def rss_bytes(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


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
            except OSError:
                return
            self.peak = max(self.peak, rss)
            if rss > self.limit:
                self.tripped = f"server RSS {rss} bytes passed the bound of {self.limit}; killed"
                os.kill(self.proc.pid, signal.SIGKILL)
                return

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        return False
