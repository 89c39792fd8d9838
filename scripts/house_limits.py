#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The house's size limits (issue 22): no source file outside the tests over 800 lines, no
function over 150 lines.

  scripts/house_limits.py            list the files and functions over the limits; exit 1
                                     when there is one (ctest repo_house_limits)
  scripts/house_limits.py --top N    also print the N longest functions (planning)
  scripts/house_limits.py --self-test  check the C++ scanner on inline examples

Sources: the C++ (.cc, .h) and Python files that git tracks, less tests (`*_test.*`,
`test_*.py`, tests/, fuzz/), the vendored protos (proto/third_party/) and web/ (served
assets). The file limit counts lines. A Python function's length is its `def` line to its last line (ast). A C++
function's length is the lines from its opening brace to its closing brace, found by a
scanner that drops comments, strings and character literals and calls a brace a
function's when the text before it ends in `)` (with const/override/noexcept/-> R after
it) and does not start with a control keyword; a lambda counts as a function of its own.
The scanner is a heuristic, not a parser: --self-test shows the cases it is meant to get.
"""

import argparse
import ast
import os
import re
import subprocess
import sys

FILE_LIMIT = 800
FUNCTION_LIMIT = 150
SKIP_PREFIXES = ("proto/third_party/", "web/",
                 "tests/", "fuzz/")
_FN_TAIL = re.compile(r"[)\]]\s*(const|override|final|noexcept|mutable|\s)*"
                      r"(->\s*[\w:<>,\s*&]+)?$")
_CONTROL = re.compile(r"^\s*(\}\s*)?(if|for|while|switch|else|do|catch)\b")


def is_test(path):
    base = os.path.basename(path)
    return ("_test." in base or base.startswith("test_") or base.endswith("_test_util.h")
            or path.startswith(SKIP_PREFIXES))


def _strip(line):
    line = re.sub(r'"([^"\\]|\\.)*"', '""', line)
    line = re.sub(r"'([^'\\]|\\.)*'", "''", line)
    return re.sub(r"//.*", "", line)


def cxx_functions(text):
    """(first line, length, header) of every function-like brace block, 1-based."""
    lines = text.split("\n")
    out, stack, in_block_comment = [], [], False
    for i, raw in enumerate(lines):
        line = raw
        if in_block_comment:
            end = line.find("*/")
            if end < 0:
                continue
            line, in_block_comment = line[end + 2:], False
        line = _strip(line)
        while "/*" in line:
            start = line.index("/*")
            end = line.find("*/", start + 2)
            if end < 0:
                line, in_block_comment = line[:start], True
                break
            line = line[:start] + " " + line[end + 2:]
        if line.lstrip().startswith("#"):
            continue
        for j, ch in enumerate(line):
            if ch == "{":
                before = line[:j].rstrip()
                k = i
                while not before and k > 0:  # a brace on a line of its own
                    k -= 1
                    before = _strip(lines[k]).rstrip()
                fn = bool(_FN_TAIL.search(before)) and not _CONTROL.match(before)
                stack.append((i, fn))
            elif ch == "}" and stack:
                start, fn = stack.pop()
                if fn:
                    out.append((start + 1, i - start, lines[start].strip()))
    return out


def python_functions(text):
    out = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out.append((node.lineno, node.end_lineno - node.lineno, "def " + node.name))
    return out


def self_test():
    cases = [
        ("int F(int a) {\n  if (a) {\n    return 1;\n  }\n  return 0;\n}\n", [(1, 5)]),
        ("namespace x {\nclass C {\n public:\n  void G() const {\n  }\n};\n}\n", [(4, 1)]),
        ("auto f = [](int v) {\n  return v;\n};\n", [(1, 2)]),
        ("void H()\n{\n  const char* s = \"{\";  // }\n  /* { */\n}\n", [(2, 3)]),
        ("S::S(int a)\n    : a_(a) {\n}\nstruct T {\n  int b;\n};\n", [(2, 1)]),
        ("auto K() -> int {\n  for (;;) {\n  }\n}\n", [(1, 3)]),
    ]
    bad = 0
    for text, want in cases:
        got = [(line, length) for line, length, _ in cxx_functions(text)]
        if got != want:
            print(f"self-test: {text!r}: got {got}, want {want}", file=sys.stderr)
            bad += 1
    print(f"house_limits: self-test {len(cases) - bad}/{len(cases)} cases")
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--top", type=int, default=0, help="print the N longest functions")
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    files = subprocess.run(["git", "ls-files", "*.cc", "*.h", "*.py"], cwd=root, check=True,
                           capture_output=True, text=True).stdout.split()
    over, functions = [], []
    for path in files:
        if is_test(path):
            continue
        with open(os.path.join(root, path), encoding="utf-8") as f:
            text = f.read()
        count = text.count("\n")
        if count > FILE_LIMIT:
            over.append(f"{path}: {count} lines (limit {FILE_LIMIT})")
        found = python_functions(text) if path.endswith(".py") else cxx_functions(text)
        for line, length, header in found:
            functions.append((length, path, line, header))
            if length > FUNCTION_LIMIT:
                over.append(f"{path}:{line}: function of {length} lines (limit "
                            f"{FUNCTION_LIMIT}): {header[:60]}")
    for length, path, line, header in sorted(functions, reverse=True)[:args.top]:
        print(f"{length:5d} {path}:{line} {header[:60]}")
    for line in over:
        print("house_limits: " + line, file=sys.stderr)
    print(f"house_limits: {len(files)} files, {len(functions)} functions; "
          f"{len(over)} over the limits")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
