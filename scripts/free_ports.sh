#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Prints N distinct TCP ports on 127.0.0.1 that were free a moment ago (default N=3).
# Holds all N sockets open together so the kernel cannot hand out the same port twice.
set -euo pipefail
/usr/bin/python3 - "${1:-3}" <<'PY'
import socket, sys
socks = []
for _ in range(int(sys.argv[1])):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(("127.0.0.1", 0))
    socks.append(s)
print(" ".join(str(s.getsockname()[1]) for s in socks))
for s in socks:
    s.close()
PY
