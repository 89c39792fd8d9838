#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The one list of Debian 12 packages needed to build, test and benchmark the project.
# Sourced by scripts/test.sh, scripts/run.sh (evasion_command_setup) and .ci/run; run
# directly to install them.
# Installs only when something is missing (or EVASION_DEPS_FORCE=1), so repeated local
# runs do not need the network; installing needs root (or sudo).

EVASION_APT_PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libabsl-dev libeigen3-dev libspdlog-dev prometheus-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libboost-dev libssl-dev openssl libnanoflann-dev
  python3 python3-grpcio python3-grpc-tools
  grpc-proto golang-go golang-google-grpc-dev
  chromium chromium-driver python3-selenium  # tests/web: the playground in a real browser
  curl jq ca-certificates
  libssl-dev openssl
  clang-14 libclang-rt-14-dev
  nghttp2-client
  # python3-h2: HTTP/2 frames grpcio cannot send (tests/e2e/front_test.py through the
  # hardened front, hardening_grpc_test.py, one_connection_test.py reads SETTINGS)
  python3-h2 haproxy
  # protoc-gen-swagger (docs/openapi.json, GET /v1/openapi.json); the protos evasion.proto
  # imports are vendored in proto/third_party/
  golang-grpc-gateway
  # scripts/format.sh --check: the one code format (.clang-format)
  clang-format-14
  # clients/python: the package's build (pip, setuptools, venv) and its tests and example
  python3-pip python3-setuptools python3-venv python3-pytest python3-numpy python3-matplotlib
)

evasion_missing_packages() {
  local p missing=()
  for p in "${EVASION_APT_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  echo "${missing[@]}"
}

evasion_install_deps() {
  if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
    echo "deps: not a Debian system; install these yourself: ${EVASION_APT_PACKAGES[*]}" >&2
    return 0
  fi
  local missing
  missing="$(evasion_missing_packages)"
  if [[ -z "$missing" && "${EVASION_DEPS_FORCE:-0}" != 1 ]]; then
    echo "deps: all ${#EVASION_APT_PACKAGES[@]} packages installed"
    return 0
  fi
  local sudo=()
  if [[ "$(id -u)" != 0 ]]; then
    if command -v sudo >/dev/null 2>&1; then sudo=(sudo); else
      echo "deps: missing packages and not root: $missing" >&2
      return 1
    fi
  fi
  echo "deps: installing ${missing:-${EVASION_APT_PACKAGES[*]}}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y \
    "${EVASION_APT_PACKAGES[@]}"
}

# How the README's two commands (scripts/run.sh, scripts/test.sh) begin: cd to the
# repository root, install the missing packages, and set $build_dir (EVASION_BUILD_DIR,
# default build) and $jobs (EVASION_JOBS, default 2).
evasion_command_setup() {
  cd "$(dirname "${BASH_SOURCE[0]}")/.."
  evasion_install_deps
  build_dir="${EVASION_BUILD_DIR:-build}"
  jobs="${EVASION_JOBS:-2}"
}

if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  set -euo pipefail
  evasion_install_deps
fi
