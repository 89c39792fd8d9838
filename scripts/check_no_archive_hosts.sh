#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Fails when a file of the repository names the host of a package archive (Debian and its
# mirrors, npm, PyPI, crates, Go proxy, Maven Central): the archives come from the
# machine's own configuration (apt sources, npm config), never from the tree.
# Usage: check_no_archive_hosts.sh [REPO_DIR]
set -euo pipefail
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
cd "$root"
# Written with escaped dots so that this file does not name them itself.
pattern='deb\.debian\.org|ftp\.[a-z0-9.]*debian\.org|security\.debian\.org|snapshot\.debian\.org|archive\.ubuntu\.com|registry\.npmjs\.org|registry\.yarnpkg\.com|pypi\.org|files\.pythonhosted\.org|crates\.io|proxy\.golang\.org|repo1?\.maven\.org|repo\.maven\.apache\.org'
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  hits="$(git grep -nIiE "$pattern" -- . || true)"
else
  hits="$(grep -rnIiE --exclude-dir=build --exclude-dir='build-*' --exclude-dir=node_modules \
            --exclude-dir=.git "$pattern" . || true)"
fi
if [[ -n "$hits" ]]; then
  echo "files name a package-archive host (read it from the machine's configuration):" >&2
  echo "$hits" >&2
  exit 1
fi
echo "no file names a package-archive host"
