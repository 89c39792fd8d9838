#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's test command: install missing packages, configure with warnings as errors,
# build, and run every ctest-registered test (unit, property, service and interop tests).
# Environment: EVASION_BUILD_DIR (default build), EVASION_JOBS (default 2),
# EVASION_TEST_TIMEOUT seconds per test (default 300), EVASION_SANITIZE=ON for ASan/UBSan,
# EVASION_CTEST_ARGS extra ctest arguments (e.g. "-E e2e_" to leave out a group),
# EVASION_CMAKE_ARGS extra configure arguments (e.g. -DEVASION_BUILD_BENCHMARKS=OFF).
set -euo pipefail

# shellcheck source=scripts/deps.sh
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
evasion_command_setup  # cd to the root, missing packages installed, $build_dir, $jobs
timeout="${EVASION_TEST_TIMEOUT:-300}"

start=$(date +%s)
# shellcheck disable=SC2086  # EVASION_CMAKE_ARGS is a word list on purpose
cmake -S . -B "$build_dir" -G Ninja \
  -DEVASION_WERROR=ON \
  -DEVASION_BUILD_TESTS=ON \
  -DEVASION_SANITIZE="${EVASION_SANITIZE:-OFF}" \
  ${EVASION_CMAKE_ARGS:-}
cmake --build "$build_dir" -j "$jobs"
built=$(date +%s)
echo "test.sh: configure+build took $((built - start)) s"

# ctest prints its own summary ("N% tests passed, F tests failed out of T") last.
status=0
# shellcheck disable=SC2086  # EVASION_CTEST_ARGS is a word list on purpose
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout "$timeout" \
  ${EVASION_CTEST_ARGS:-} || status=$?
echo "test.sh: ctest took $(( $(date +%s) - built )) s, exit status $status"
exit "$status"
