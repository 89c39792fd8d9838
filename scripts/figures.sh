#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates every committed figure and table under docs/figures/ and the numbers the docs
# quote from them; `--check` writes nothing and fails naming file, row and column
# (`--check --quick`: a deterministic subset of the rows, as CI runs it). Details:
# docs/experiments.md, "Regenerating every figure and quoted number"; the commands are
# listed in scripts/figures.py. Needs build/bin/evasion and build/tests/closed_form_test.
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/figures.py" "$@"
