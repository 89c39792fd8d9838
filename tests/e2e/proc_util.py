# SPDX-License-Identifier: Apache-2.0
"""What /proc says about a test's server process: its resident memory (VmRSS), its peak
(VmHWM) and its CPU time. The one place the e2e tests, rss_guard.py and h2_attacks.py read
/proc/PID/status and /proc/PID/stat."""

import os

CLK_TCK = os.sysconf("SC_CLK_TCK")


def status_fields(pid):
    """/proc/PID/status as {name: value}, values stripped."""
    fields = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            k, _, v = line.partition(":")
            fields[k] = v.strip()
    return fields


def _kib_field(fields, name, pid):
    if name not in fields:  # a zombie has no memory fields
        raise RuntimeError(f"/proc/{pid}/status has no {name}")
    return int(fields[name].split()[0]) * 1024


def rss_bytes(pid):
    """VmRSS in bytes; OSError when the process is gone, RuntimeError for a zombie."""
    return _kib_field(status_fields(pid), "VmRSS", pid)


def rss_and_hwm(pid):
    """(VmRSS, VmHWM) in bytes, read together."""
    fields = status_fields(pid)
    return _kib_field(fields, "VmRSS", pid), _kib_field(fields, "VmHWM", pid)


def cpu_seconds(pid):
    """utime + stime of the whole process."""
    with open(f"/proc/{pid}/stat") as f:
        rest = f.read().rsplit(")", 1)[1].split()
    return (int(rest[11]) + int(rest[12])) / CLK_TCK
