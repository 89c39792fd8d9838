# SPDX-License-Identifier: Apache-2.0
"""The documented install and the READMEs' examples, run as a user runs them (ctest
pyclient_install).

In a temporary copy of the tree's clients/python/: the install block of
clients/python/README.md (a venv with Debian's packages, then pip install offline), which
must be the root README.md's too; then every ```sh and ```python block of
clients/python/README.md in order (python blocks with the venv's python; a ```text block
right after one is its expected output, "..." matching anything) and the root README's
blocks marked for this test, against a real server (localhost:50051 rewritten to it). A
block after `<!-- pyclient_install: not run: REASON -->` is only compiled (python) or
`bash -n` checked. The installed package must be the venv's, not the source tree's.
"""

import os
import re
import shutil
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(PKG))
BLOCK = re.compile(r"(?:<!--\s*(.*?)\s*-->\s*\n)?^```(\w*)\n(.*?)^```", re.S | re.M)


def blocks(path):
    """(marker or "", tag, body) of every fenced block of a Markdown file."""
    with open(path, encoding="utf-8") as f:
        return [(m.group(1) or "", m.group(2), m.group(3)) for m in BLOCK.finditer(f.read())]


def expected(want, got):
    pattern = r"\s*".join(".*?" if w == "..." else re.escape(w)
                          for w in re.split(r"\s+|(\.\.\.)", want.strip()) if w)
    return re.fullmatch(r"\s*" + pattern + r"\s*", got, re.S) is not None


def run_blocks(items, cwd, venv_python, target, env):
    ran = 0
    for i, (marker, tag, body) in enumerate(items):
        body = body.replace("localhost:50051", target)
        skip = marker.startswith("pyclient_install: not run:")
        if tag == "sh":
            cmd = ["bash", "-n", "-c", body] if skip else ["bash", "-euo", "pipefail", "-c", body]
        elif tag == "python":
            if skip:
                compile(body, f"block {i}", "exec")
                continue
            cmd = [venv_python, "-c", body]
        else:
            continue
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=240, env=env)
        assert r.returncode == 0, f"block {i} ({tag}) failed:\n{body}\n{r.stdout}\n{r.stderr}"
        nxt = items[i + 1] if i + 1 < len(items) else None
        if not skip and nxt is not None and nxt[1] == "text":
            assert expected(nxt[2], r.stdout), (
                f"block {i} printed:\n{r.stdout}\nwant:\n{nxt[2]}")
        ran += not skip
    return ran


def test_the_documented_install_and_examples_work(server, tmp_path):
    repo = tmp_path / "repo"
    shutil.copytree(PKG, repo / "clients" / "python",
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    pkg_blocks = blocks(os.path.join(PKG, "README.md"))
    every = blocks(os.path.join(REPO, "README.md"))
    # The root README's blocks marked for this test, each with the ```text block after it.
    root_blocks = [b for i, b in enumerate(every) if "pyclient_install" in b[0] or (
        b[1] == "text" and i > 0 and "pyclient_install" in every[i - 1][0])]
    install = [b for b in pkg_blocks if b[1] == "sh" and "pip install" in b[2]]
    assert len(install) == 1, "clients/python/README.md needs one ```sh block with pip install"
    root_install = [b for b in root_blocks if b[1] == "sh" and "pip install" in b[2]]
    assert [b[2] for b in root_install] == [install[0][2]], (
        "README.md's Python section must show clients/python/README.md's install command")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MPLCONFIGDIR"] = str(tmp_path / "mpl")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    venv_python = str(repo / ".venv" / "bin" / "python")
    # The package README's blocks in order: the install first, then the examples.
    ran = run_blocks(pkg_blocks, str(repo), venv_python, server.grpc_target(), env)
    where = subprocess.run(
        [venv_python, "-c", "import evasion_client; print(evasion_client.__file__)"],
        cwd=str(tmp_path), capture_output=True, text=True, env=env)
    assert where.stdout.startswith(str(repo / ".venv")), where.stdout + where.stderr
    shown = [b for b in root_blocks if b not in root_install]
    ran += run_blocks(shown, str(repo), venv_python, server.grpc_target(), env)
    assert ran >= 4, f"only {ran} blocks ran"
