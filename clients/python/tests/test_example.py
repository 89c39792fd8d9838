# SPDX-License-Identifier: Apache-2.0
"""examples/sweep.py runs through the real server on a small size and writes a PNG."""

import os
import subprocess
import sys

import evasion_client as ec

HERE = os.path.dirname(os.path.abspath(__file__))
SWEEP = os.path.join(os.path.dirname(HERE), "examples", "sweep.py")


def test_the_sweep_example_writes_its_png_and_table(target, tmp_path):
    with ec.Client(target) as c:
        try:
            list(c.compute_many([]))
        except ec.Unimplemented:
            import pytest
            pytest.skip("the server has no ComputeStrategyBatch (UNIMPLEMENTED)")
    out = tmp_path / "sweep.png"
    r = subprocess.run([sys.executable, SWEEP, "--server", target, "--n-max", "6",
                        "--trials", "3", "--out", str(out)], capture_output=True, text=True,
                       timeout=120, env=dict(os.environ, MPLCONFIGDIR=str(tmp_path)))
    assert r.returncode == 0, r.stderr
    rows = r.stdout.splitlines()
    assert rows[0] == "n,seq_grec_fraction,random_sampling_fraction,exact_mean_total"
    assert [row.split(",")[0] for row in rows[1:]] == ["2", "4", "6"]
    for row in rows[1:]:
        _, seq, rnd, exact = row.split(",")
        assert 0 < float(seq) <= 1.0 and 0 < float(rnd) <= 1.0 and float(exact) > 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
    r = subprocess.run([sys.executable, SWEEP, "--trials", "0"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1
