# SPDX-License-Identifier: Apache-2.0
"""Node's @grpc/proto-loader + @grpc/grpc-js against the real evasion-server (ctest e2e_node_client).

Installs the pinned packages of tests/node/package-lock.json with `npm ci --offline` (after
one `npm ci` that fills npm's cache when the cache lacks them; skipped when node_modules
already matches the lock), starts evasion-server on free loopback ports (tests/e2e/harness.py)
and runs client_test.mjs, which loads evasion.proto with only proto/ and proto/third_party/
as include folders. Run with /usr/bin/python3; needs node and npm.
"""

import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "e2e"))
import harness  # noqa: E402

NPM_FLAGS = ["--no-audit", "--no-fund", "--loglevel=error"]


def installed_matches_lock():
    try:
        lock = json.load(open(os.path.join(HERE, "package-lock.json")))["packages"]
        have = json.load(open(os.path.join(HERE, "node_modules", ".package-lock.json")))["packages"]
    except (OSError, ValueError, KeyError):
        return False
    want = {k: v.get("integrity") for k, v in lock.items() if k}
    return want == {k: v.get("integrity") for k, v in have.items()}


def npm_ci():
    if installed_matches_lock():
        print("node_modules matches package-lock.json; no install")
        return
    offline = subprocess.run(["npm", "ci", "--offline"] + NPM_FLAGS, cwd=HERE, timeout=180)
    if offline.returncode == 0:
        return
    print("npm ci --offline failed (packages not in npm's cache yet); npm ci once, then offline")
    subprocess.run(["npm", "ci"] + NPM_FLAGS, cwd=HERE, timeout=240, check=True)
    subprocess.run(["npm", "ci", "--offline"] + NPM_FLAGS, cwd=HERE, timeout=180, check=True)


def main():
    npm_ci()
    with harness.Server() as server:
        env = dict(os.environ, EVASION_GRPC_TARGET=f"127.0.0.1:{server.grpc_port}",
                   EVASION_PROTO_DIR=harness.PROTO_DIR)
        r = subprocess.run(["node", os.path.join(HERE, "client_test.mjs")], env=env,
                           timeout=60)
        if r.returncode != 0:
            print(server.read_log()[-3000:])
            print(f"node_client: FAILED (node exited {r.returncode})")
            return 1
    print("node_client: PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
