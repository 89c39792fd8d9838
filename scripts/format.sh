#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The one code format (.clang-format: Google style at 100 columns) over every C++ file the
# repository tracks, with Debian's clang-format-14.
#   scripts/format.sh          rewrite the files in place
#   scripts/format.sh --check  change nothing; list the files that differ and exit 1
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
clang_format="${CLANG_FORMAT:-clang-format-14}"
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "format.sh: $clang_format not found (apt-get install clang-format-14)" >&2
  exit 2
fi
mapfile -t files < <(git ls-files '*.cc' '*.h')
if [[ "${1:-}" == --check ]]; then
  drift=()
  for f in "${files[@]}"; do
    if ! "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1; then drift+=("$f"); fi
  done
  if (( ${#drift[@]} )); then
    echo "format.sh: ${#drift[@]} of ${#files[@]} C++ files differ from .clang-format:" >&2
    printf '  %s\n' "${drift[@]}" >&2
    echo "format.sh: run scripts/format.sh and commit the result" >&2
    exit 1
  fi
  echo "format.sh: all ${#files[@]} C++ files match .clang-format"
elif [[ $# -eq 0 ]]; then
  "$clang_format" -i "${files[@]}"
else
  echo "usage: scripts/format.sh [--check]" >&2
  exit 2
fi
