#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs .ci/run as CI does, on a FRESH Debian 12 (a new debian:bookworm-slim container with
# nothing installed), from the committed tree (git archive HEAD). Proves that the package
# list in scripts/deps.sh is complete. The container test is skipped inside (no nested
# podman). Needs podman; see docs/deploy.md. Measured: about 4.5 min on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export CONTAINERS_CONF="$root/deploy/containers.conf"
deploy/make-base-image.sh
name="evasion-fresh-ci-$$"
trap 'podman rm -f -t 2 "$name" >/dev/null 2>&1 || true' EXIT
git archive HEAD |
  podman run --rm -i --name "$name" docker.io/library/debian:bookworm-slim bash -c \
    'mkdir /src && cd /src && tar x && CI=true EVASION_SKIP_CONTAINER_TEST=1 .ci/run'
