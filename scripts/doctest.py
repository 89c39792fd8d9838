#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Runs the shell command blocks of README.md and docs/*.md and compares their shown output.

Usage: scripts/doctest.py [--build-dir DIR] [--keep] [--list] [FILE.md ...]
(default files: README.md and docs/*.md; Python 3 from Debian, no other dependency).

Which blocks are commands:
  * fenced blocks tagged sh, bash, shell or console, and untagged fenced blocks whose first
    line starts with "$ " (a transcript);
  * 4-space-indented blocks (after a blank line, outside fences) in which a line starts
    (after VAR=... assignments) with a program: build/bin/..., scripts/..., ./..., a
    command on PATH (build/bin first), or a known tool (docker, podman, kubectl, ...).
    Formulas, pseudo-code and indented prose are not;
  * fenced python blocks run with /usr/bin/python3.

Shown output, one convention per kind of block:
  * transcript ("$ " lines): the lines after a "$ cmd" line up to the next "$ " line are
    that command's output;
  * script (sh/bash/indented): lines starting with "# " (or a lone "#") right after a
    command, with no blank line between, are that command's output (prefix removed);
    other "#" lines are comments.
  A trailing "# exit N" on an output line is the command's expected exit status (default
  0). A command without shown output is run and must exit as expected; its output is not
  compared. Comparison ignores all whitespace (so wrapped lines and aligned tables
  compare by their text); "..." matches any text, across lines; "PORT" matches a number.

Markers: an HTML comment on the nearest non-blank line before a block:
  <!-- doctest: parse-only: REASON -->  not run here (Docker, a cluster, a build, a long
                                        experiment, certificates...): only `bash -n`
                                        (python: compile) checks it. REASON is required.
  <!-- doctest: serve -->               each command is a server: started in the
                                        background from the repository's root (run.sh
                                        builds there, into --build-dir), its shown output
                                        waited for (60 s; without any, it must stay up
                                        1 s), then SIGTERM; it must exit 0.
  <!-- doctest: file NAME -->           (any fenced block) written to NAME in the scratch
                                        directory before any block runs.

How blocks run: in document order (README.md first, then docs/*.md by name), all in one
scratch directory that has the repository's folders linked in (docs/ copied, so commands
that write figures do not touch the tree), build/bin first on PATH, one evasion-server
started by the runner on free loopback ports. The docs' ports 50051, 8080 and 9464 are
rewritten to that server's; a block that starts evasion-server itself gets its own free
ports instead (and a serve block's evasion-server without port flags gets them as flags).
Blocks see EVASION_GIT_REVISION set to the revision the server reports, so the build that
scripts/run.sh runs is a no-op when the binaries are up to date (not a recompile because
HEAD moved since the build). Paths under /tmp/ are rewritten into the scratch directory.
Each block has a 30 s timeout, the whole run 170 s. A failure names the file, line and
command, and shows the doc's output beside the one it got.
"""

import argparse
import glob
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK_TIMEOUT = 30.0
SERVE_TIMEOUT = 60.0  # scripts/run.sh may have to rebuild first
RUN_TIMEOUT = 170.0
PYTHON = "/usr/bin/python3"
DOC_PORTS = ("50051", "8080", "9464")
KNOWN_TOOLS = {"docker", "podman", "podman-compose", "kubectl", "grpcurl", "grpc_cli",
               "h2load", "evasion", "evasion-server", "evasion-loadgen", "ctest", "cmake",
               "ninja", "apt-get", "curl", "openssl", "protoc", "bash", "mkdir", "export"}
MARK = "\x1fDOCTEST"


class Command:
    def __init__(self, line, text):
        self.line = line          # 1-based line in the doc where the command starts
        self.text = text          # shell text (may span lines)
        self.expected = []        # shown output lines
        self.rc = 0               # expected exit status

    def show(self):
        first = self.text.strip().splitlines()[0]
        return first if len(first) < 100 else first[:97] + "..."


class Block:
    def __init__(self, path, line, kind, body, marker):
        self.path, self.line, self.kind, self.body, self.marker = path, line, kind, body, marker
        self.commands = []

    def where(self, line=None):
        return f"{rel(self.path)}:{line or self.line}"


def rel(path):
    """The path as a failure names it: relative to the repository when inside it."""
    r = os.path.relpath(path, REPO)
    return path if r.startswith("..") else r


class DocError(Exception):
    pass


def parse_marker(text):
    m = re.fullmatch(r"<!--\s*doctest:\s*(.*?)\s*-->", text.strip())
    return m.group(1) if m else None


def is_complete(text):
    """True when `text` is a whole shell command (bash -n accepts it, nothing dangles)."""
    stripped = text.rstrip()
    if stripped.endswith(("\\", "|", "&&", "||")):
        return False
    return subprocess.run(["bash", "-n"], input=text, text=True,
                          capture_output=True).returncode == 0


EXIT_RE = re.compile(r"\s+#\s*exit\s+(\d+)\s*$")


def take_exit(cmd, line):
    m = EXIT_RE.search(line)
    if m:
        cmd.rc = int(m.group(1))
        line = line[:m.start()]
    return line


def split_transcript(block):
    cmds = []
    for i, raw in enumerate(block.body):
        if raw.startswith("$ "):
            if cmds and cmds[-1].text.rstrip().endswith("\\"):
                cmds[-1].text += raw[2:] + "\n"
            else:
                cmds.append(Command(block.line + 1 + i, raw[2:] + "\n"))
        elif cmds and cmds[-1].text.rstrip().endswith("\\") and not cmds[-1].expected:
            cmds[-1].text += raw + "\n"
        elif cmds:
            cmds[-1].expected.append(take_exit(cmds[-1], raw))
        elif raw.strip():
            raise DocError(f"{block.where(block.line + 1 + i)}: transcript line before the first '$ ' command")
    block.commands = cmds


def split_script(block):
    cmds, pending, start, last_was_cmd = [], "", None, False
    for i, raw in enumerate(block.body):
        lineno = block.line + 1 + i
        if pending:
            pending += raw + "\n"
            if is_complete(pending):
                cmds.append(Command(start, pending))
                pending, last_was_cmd = "", True
            continue
        s = raw.strip()
        if not s:
            last_was_cmd = False
            continue
        if s.startswith("#"):
            if last_was_cmd and (s == "#" or raw.lstrip().startswith("# ")):
                out = raw.lstrip()[2:] if len(raw.lstrip()) > 1 else ""
                cmds[-1].expected.append(take_exit(cmds[-1], out))
            continue
        pending, start = raw + "\n", lineno
        if is_complete(pending):
            cmds.append(Command(start, pending))
            pending, last_was_cmd = "", True
    if pending:
        raise DocError(f"{block.where(start)}: incomplete shell command: {pending.strip()[:80]}")
    block.commands = cmds


def first_word(body, path_dirs):
    """True when some line of an indented block starts with a program (after VAR=...)."""
    for raw in body:
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        words = s.split()
        while words and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=\S*", words[0]):
            if words[0].count("$(") > words[0].count(")"):  # VAR=$(cat token) cmd
                while words and ")" not in words[0]:
                    words = words[1:]
            words = words[1:]
        if not words:
            continue
        w = words[0]
        if w.startswith(("build/bin/", "./", "scripts/", "deploy/", "tests/", "/usr/bin/")):
            return True
        if w in KNOWN_TOOLS or shutil.which(w, path=os.pathsep.join(path_dirs)):
            return True
    return False


def extract(path, path_dirs):
    """The command, python and file blocks of one Markdown file, in order."""
    lines = open(path, encoding="utf-8").read().split("\n")
    blocks, i, n = [], 0, len(lines)

    def marker_before(k):
        j = k - 1
        while j >= 0 and not lines[j].strip():
            j -= 1
        return (parse_marker(lines[j]), j + 1) if j >= 0 else (None, 0)

    while i < n:
        line = lines[i]
        fence = re.match(r"^(```+)\s*([A-Za-z0-9_-]*)\s*$", line)
        if fence:
            ticks, tag = fence.group(1), fence.group(2).lower()
            j = i + 1
            while j < n and not lines[j].startswith(ticks):
                j += 1
            if j >= n:
                raise DocError(f"{rel(path)}:{i + 1}: fence never closed")
            body = lines[i + 1:j]
            marker, mline = marker_before(i)
            first = next((b for b in body if b.strip()), "")
            kind = None
            if marker and marker.startswith("file "):
                kind = "file"
            elif tag in ("sh", "bash", "shell"):
                kind = "script"
            elif tag == "console" or (tag == "" and first.startswith("$ ")):
                kind = "transcript"
            elif tag == "python":
                kind = "python"
            if kind:
                blocks.append(Block(path, i + 1, kind, body, marker))
            elif marker:
                raise DocError(f"{rel(path)}:{mline}: marker before a block that is not a command block")
            i = j + 1
            continue
        if line.startswith("    ") and (i == 0 or not lines[i - 1].strip()):
            j = i
            while j < n and (lines[j].startswith("    ") or not lines[j].strip()):
                j += 1
            body = [b[4:] for b in lines[i:j]]
            while body and not body[-1].strip():
                body.pop()
            if first_word(body, path_dirs):
                marker, _ = marker_before(i)
                blocks.append(Block(path, i, "script", body, marker))
            i = j
            continue
        i += 1
    for b in blocks:
        if b.marker and not re.fullmatch(r"parse-only: \S.*|serve|file \S+", b.marker):
            raise DocError(f"{b.where()}: unknown doctest marker '{b.marker}'")
        if b.kind == "transcript":
            split_transcript(b)
        elif b.kind == "script":
            split_script(b)
    return blocks


def kill_group(p):
    """Kills what a block left running in its process group (background jobs)."""
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def matches(expected_lines, actual):
    """Whitespace-blind match; '...' is any text, 'PORT' any number."""
    exp = re.sub(r"\s+", "", "\n".join(expected_lines))
    act = re.sub(r"\s+", "", actual)
    parts = re.split(r"(\.\.\.|PORT)", exp)
    rx = "".join(".*" if p == "..." else "[0-9]+" if p == "PORT" else re.escape(p) for p in parts)
    return re.fullmatch(rx, act, re.S) is not None


class Runner:
    def __init__(self, build_dir, keep):
        self.bin = os.path.join(build_dir, "bin")
        self.build_dir = build_dir
        self.keep = keep
        self.scratch = tempfile.mkdtemp(prefix="evasion-doctest-")
        self.failures = []
        self.stats = {"run": 0, "commands": 0, "compared": 0, "parse-only": 0, "files": 0}
        self.server = None
        self.ports = {}

    # -- environment ----------------------------------------------------------------
    def setup(self):
        for name in os.listdir(REPO):
            if name in (".git", "build", "docs") or name.startswith("build-"):
                continue
            os.symlink(os.path.join(REPO, name), os.path.join(self.scratch, name))
        os.symlink(self.build_dir, os.path.join(self.scratch, "build"))
        shutil.copytree(os.path.join(REPO, "docs"), os.path.join(self.scratch, "docs"))
        os.makedirs(os.path.join(self.scratch, "tmp"))
        self.env = dict(os.environ)
        self.env["PATH"] = self.bin + os.pathsep + self.env.get("PATH", "/usr/bin:/bin")
        self.env["TMPDIR"] = os.path.join(self.scratch, "tmp")
        self.env["EVASION_BUILD_DIR"] = self.build_dir  # scripts/run.sh builds there
        self.env.pop("EVASION_TOKEN", None)
        self.log = open(os.path.join(self.scratch, "tmp", "server.log"), "w")
        self.server = subprocess.Popen(
            [os.path.join(self.bin, "evasion-server"), "--bind-address", "127.0.0.1",
             "--grpc-port", "0", "--http-port", "0", "--metrics-port", "0",
             "--log-format", "json"], stdout=self.log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 30
        while time.time() < deadline:
            text = open(self.log.name).read()
            m = re.search(r'"event":"started".*?"grpc_port":"?(\d+)"?.*?"http_port":"?(\d+)"?'
                          r'.*?"metrics_port":"?(\d+)"?', text)
            if m:
                self.ports = dict(zip(DOC_PORTS, m.groups()))
                # run.sh reconfigures the build; with the binaries' own revision it has
                # nothing to rebuild (a new HEAD would recompile the server: over 60 s).
                rev = re.search(r'"event":"started".*?"revision":"([^"]*)"', text)
                if rev:
                    self.env["EVASION_GIT_REVISION"] = rev.group(1)
                return
            if self.server.poll() is not None:
                raise SystemExit(f"doctest: evasion-server exited {self.server.returncode}:\n{text}")
            time.sleep(0.05)
        raise SystemExit("doctest: evasion-server did not log its ports within 30 s")

    def teardown(self):
        if self.server and self.server.poll() is None:
            self.server.send_signal(signal.SIGTERM)
            try:
                self.server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.server.kill()
        if not self.keep:
            shutil.rmtree(self.scratch, ignore_errors=True)

    def rewrite(self, text, ports):
        # The doc's own text first: the absolute paths put in below (the build, the
        # scratch directory) may themselves lie under /tmp/ or contain a port's digits.
        text = re.sub(r"(?<![\w.])/tmp/", self.scratch + "/tmp/", text)
        for doc, real in ports.items():
            text = re.sub(rf"\b{doc}\b", real, text)
        return re.sub(r"(?<![\w./-])build/bin/", self.bin + "/", text)

    def default_ports(self, text, ports):
        """evasion-server without a port flag would bind the default port: give it ports[...]."""
        m = re.match(r"\s*(\S*/)?evasion-server\b", text)
        if not m:
            return text
        flags = "".join(f" --{name}-port {ports[doc]}" for name, doc in
                        (("grpc", "50051"), ("http", "8080"), ("metrics", "9464"))
                        if f"--{name}-port" not in text)
        return text[:m.end()] + flags + text[m.end():]

    def block_ports(self, block):
        text = "\n".join(block.body)
        if re.search(r"(^|[\s;&|(/])evasion-server\b", text):
            return {p: str(free_port()) for p in DOC_PORTS}
        return self.ports

    def fail(self, block, cmd, why, output=None):
        where = block.where(cmd.line if cmd else None)
        msg = f"{where}: {why}" + (f"\n    command: {cmd.show()}" if cmd else "")
        if cmd and cmd.expected:
            msg += "\n    shown:   " + "\n             ".join(cmd.expected)
        if output is not None:
            out = output.strip().splitlines()
            msg += "\n    got:     " + "\n             ".join(out[:20] or ["(nothing)"])
            if len(out) > 20:
                msg += f"\n             ... ({len(out) - 20} more lines)"
        self.failures.append(msg)
        print("FAIL " + msg, flush=True)

    # -- kinds of block -------------------------------------------------------------
    def parse_only(self, block):
        self.stats["parse-only"] += 1
        if block.kind == "python":
            try:
                compile("\n".join(block.body), block.where(), "exec")
            except SyntaxError as e:
                self.fail(block, None, f"python block does not compile: {e}")
            return
        text = "".join(c.text for c in block.commands)
        r = subprocess.run(["bash", "-n"], input=text, text=True, capture_output=True)
        if r.returncode != 0:
            self.fail(block, None, f"bash -n rejects the block: {r.stderr.strip()}")

    def run_script(self, block):
        ports = self.block_ports(block)
        script = ["set -o pipefail"]
        for k, c in enumerate(block.commands):
            script.append(self.rewrite(c.text, ports).rstrip("\n"))
            script.append(f"__rc=$?; printf '\\n{MARK} {k} %d\\x1f\\n' $__rc; "
                          f"[ $__rc = {c.rc} ] || exit 97")
        script.append("jobs -p | xargs -r kill 2>/dev/null; wait 2>/dev/null; exit 0")
        p = subprocess.Popen(["bash", "-c", "\n".join(script)], cwd=self.scratch, env=self.env,
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             errors="replace", stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            out, _ = p.communicate(timeout=BLOCK_TIMEOUT)
        except subprocess.TimeoutExpired:
            kill_group(p)
            out, _ = p.communicate()
            done = len(re.findall(MARK, out))
            c = block.commands[min(done, len(block.commands) - 1)]
            self.fail(block, c, f"timed out after {BLOCK_TIMEOUT:.0f} s", out.split(MARK)[-1])
            return
        kill_group(p)
        pieces = re.split(MARK + r" (\d+) (\d+)\x1f\n?", out)
        # pieces: [out0, k0, rc0, out1, k1, rc1, ..., tail]
        for idx in range(0, len(pieces) - 1, 3):
            text, k, rc = pieces[idx], int(pieces[idx + 1]), int(pieces[idx + 2])
            c = block.commands[k]
            self.stats["commands"] += 1
            expected = [self.rewrite(e, ports) for e in c.expected]
            if rc != c.rc:
                self.fail(block, c, f"exit status {rc}, expected {c.rc}", text)
                return
            if c.expected:
                self.stats["compared"] += 1
                if not matches(expected, text):
                    self.fail(block, c, "output differs from the doc", text)
                    return
        ran = (len(pieces) - 1) // 3
        if ran < len(block.commands):
            self.fail(block, block.commands[ran], "the block stopped before this command", pieces[-1])

    def run_serve(self, block):
        ports = self.block_ports(block)
        for c in block.commands:
            self.stats["commands"] += 1
            logp = os.path.join(self.scratch, "tmp", f"serve-{c.line}.log")
            with open(logp, "w") as log:
                cmd = self.default_ports(self.rewrite(c.text, ports), ports)
                p = subprocess.Popen(["bash", "-c", "exec " + cmd],
                                     cwd=REPO, env=self.env, stdout=log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)
            expected = [self.rewrite(e, ports) for e in c.expected]
            started = time.time()
            deadline, seen = started + SERVE_TIMEOUT, False
            while time.time() < deadline and p.poll() is None:
                text = open(logp, errors="replace").read()
                if expected and matches(["..."] + expected + ["..."], text):
                    seen = True
                    break
                if not expected and time.time() > started + 1.0:
                    break  # nothing shown: it must stay up for a second
                time.sleep(0.1)
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)  # the command itself: run.sh stops its server
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    kill_group(p)
                    p.wait()
                    self.fail(block, c, "did not stop within 20 s of SIGTERM", open(logp, errors="replace").read())
                    return
            kill_group(p)
            text = open(logp, errors="replace").read()
            if expected:
                self.stats["compared"] += 1
                if not seen and not matches(["..."] + expected + ["..."], text):
                    self.fail(block, c, "shown output never appeared (last lines below)",
                              "\n".join(text.splitlines()[-20:]))
                    return
            if p.returncode != c.rc:
                self.fail(block, c, f"exit status {p.returncode}, expected {c.rc} (last lines below)",
                          "\n".join(text.splitlines()[-20:]))
                return

    def run_python(self, block):
        src = self.rewrite("\n".join(block.body), self.ports)
        try:
            r = subprocess.run([PYTHON, "-c", src], cwd=self.scratch, env=self.env,
                               stdin=subprocess.DEVNULL,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               timeout=BLOCK_TIMEOUT)
        except subprocess.TimeoutExpired:
            self.fail(block, None, f"python block timed out after {BLOCK_TIMEOUT:.0f} s")
            return
        self.stats["commands"] += 1
        if r.returncode != 0:
            self.fail(block, None, f"python block exited {r.returncode}", r.stdout)

    def run(self, blocks):
        start = time.time()
        for b in blocks:  # files first: a doc may use its example before it shows it
            if b.kind == "file":
                name = b.marker.split(None, 1)[1]
                with open(os.path.join(self.scratch, name), "w") as f:
                    f.write("\n".join(b.body) + "\n")
                self.stats["files"] += 1
        for b in blocks:
            if time.time() - start > RUN_TIMEOUT:
                self.fail(b, None, f"whole run exceeded {RUN_TIMEOUT:.0f} s; not reached")
                break
            if b.kind == "file":
                continue
            if b.marker and b.marker.startswith("parse-only"):
                self.parse_only(b)
                continue
            t0 = time.time()
            self.stats["run"] += 1
            if b.kind == "python":
                self.run_python(b)
            elif b.marker == "serve":
                self.run_serve(b)
            else:
                self.run_script(b)
            print(f"ran  {b.where()} ({len(b.commands) or 1} commands, {time.time() - t0:.1f} s)", flush=True)
        return time.time() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build-dir", default=os.path.join(REPO, "build"))
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory")
    ap.add_argument("--list", action="store_true", help="list the blocks and exit")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args()
    files = args.files or [os.path.join(REPO, "README.md")] + sorted(glob.glob(os.path.join(REPO, "docs", "*.md")))
    build_dir = os.path.abspath(args.build_dir)
    path_dirs = [os.path.join(build_dir, "bin")] + os.environ.get("PATH", "").split(os.pathsep)
    try:
        blocks = [b for f in files for b in extract(os.path.abspath(f), path_dirs)]
    except DocError as e:
        print(f"FAIL {e}")
        return 1
    if args.list:
        for b in blocks:
            print(f"{b.where()}: {b.kind} {b.marker or ''} {len(b.commands)} commands")
        return 0
    runner = Runner(build_dir, args.keep)
    try:
        runner.setup()
        secs = runner.run(blocks)
    finally:
        runner.teardown()
    s = runner.stats
    print(f"doctest: {len(blocks)} blocks in {len(files)} files: {s['run']} run ({s['commands']} "
          f"commands, {s['compared']} outputs compared), {s['parse-only']} parse-only, "
          f"{s['files']} files written, {secs:.1f} s")
    if runner.failures:
        print(f"doctest: {len(runner.failures)} FAILED")
        return 1
    print("doctest: all passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
