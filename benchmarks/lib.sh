# SPDX-License-Identifier: Apache-2.0
# Sourced by the benchmark scripts that drive one real evasion-server (batch_stream.sh,
# edge_h2load.sh). Sets $bench_root (the repository) and defines:
#
#   evasion_bench_require TOOL PACKAGE
#     Exits 2, naming the script, TOOL and the Debian PACKAGE, when TOOL is not on PATH.
#   evasion_bench_server [BIN_DIR] [AT_EXIT]
#     Sets $bin to BIN_DIR (default: the repository's build/bin), starts $bin/evasion-server
#     with --log-level warn and $EVASION_SERVER_FLAGS (a word list) on free loopback ports,
#     its output on this terminal, and waits until it is ready (scripts/server_lib.sh's
#     evasion_start_server: sets $grpc_port, $http_port, $metrics_port, $server_pid;
#     returns 1 when it does not start). At exit the server is stopped, then AT_EXIT (shell
#     code, e.g. 'rm -rf "$work"') runs.
bench_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/server_lib.sh
source "$bench_root/scripts/server_lib.sh"

evasion_bench_require() {
  command -v "$1" >/dev/null && return 0
  echo "$(basename "$0"): $1 not found (apt-get install $2)" >&2
  exit 2
}

evasion_bench_server() {
  bin="${1:-$bench_root/build/bin}"
  # shellcheck disable=SC2064  # AT_EXIT is inserted now and expanded at exit on purpose
  trap "evasion_stop_server; ${2:-}" EXIT
  # shellcheck disable=SC2086  # EVASION_SERVER_FLAGS is a word list on purpose
  evasion_start_server "$bin" - --log-level warn ${EVASION_SERVER_FLAGS:-}
}
