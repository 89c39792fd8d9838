#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The licence line (LICENSE: Apache-2.0) at the top of every source file of ours.

  scripts/spdx.py          add `SPDX-License-Identifier: Apache-2.0` where it is missing
  scripts/spdx.py --check  change nothing; list the files without it and exit 1 (ctest
                           repo_spdx_lines)

Sources: the C++ (.cc, .h), proto, Python, shell (.sh, or a shell/Python #! line), Go and
JavaScript test files that git tracks. The line is the file's first, or its second after a
#! line, so each header's opening description stays right after it. Not touched: the
vendored protos under proto/third_party/ (they keep their own licence files), web/ (the
playground's served assets) and fuzz/corpus/ (data).
"""

import os
import subprocess
import sys

TAG = "SPDX-License-Identifier: Apache-2.0"
COMMENT = {".cc": "//", ".h": "//", ".proto": "//", ".go": "//", ".mjs": "//",
           ".py": "#", ".sh": "#"}
SKIP = ("proto/third_party/", "web/", "fuzz/corpus/")


def comment_of(path, first_line):
    ext = os.path.splitext(path)[1]
    if ext in COMMENT:
        return COMMENT[ext]
    if first_line.startswith("#!") and ("sh" in first_line or "python" in first_line):
        return "#"
    return None


def main():
    check = sys.argv[1:] == ["--check"]
    if sys.argv[1:] not in ([], ["--check"]):
        print("usage: scripts/spdx.py [--check]", file=sys.stderr)
        return 2
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    listed = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True)
    if listed.returncode == 0:
        files = listed.stdout.split("\n")
    else:  # not a git checkout (a source archive): every file but build output
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith(("build", ".git", "node_modules"))]
            files += [os.path.relpath(os.path.join(d, name), root) for name in names]
    missing = []
    for path in filter(None, files):
        full = os.path.join(root, path)
        if path.startswith(SKIP) or not os.path.isfile(full) or os.path.islink(full):
            continue
        with open(full, encoding="utf-8", errors="surrogateescape") as f:
            text = f.read()
        lines = text.split("\n")
        comment = comment_of(path, lines[0])
        if comment is None or TAG in "\n".join(lines[:3]):
            continue
        missing.append(path)
        if not check:
            at = 1 if lines[0].startswith("#!") else 0
            lines.insert(at, f"{comment} {TAG}")
            with open(full, "w", encoding="utf-8", errors="surrogateescape") as f:
                f.write("\n".join(lines))
    if check and missing:
        print(f"spdx.py: {len(missing)} source files lack `{TAG}` in their first lines:",
              file=sys.stderr)
        for path in missing:
            print(f"  {path}", file=sys.stderr)
        print("spdx.py: run scripts/spdx.py and commit the result", file=sys.stderr)
        return 1
    if not check:
        print(f"spdx.py: added the line to {len(missing)} files")
    else:
        print("spdx.py: every source file has the line")
    return 0


if __name__ == "__main__":
    sys.exit(main())
