# SPDX-License-Identifier: Apache-2.0
"""scripts/doctest.py fails when a doc drifts (ctest e2e_doctest_selftest).

Writes small Markdown files into a temporary directory and runs the doc-test runner on
each against the real server: the right output passes (the docs' port 8080 rewritten to
the runner's server, "..." and "# exit N" honoured); a changed output, a wrong exit status,
a parse-only block that bash cannot parse, an unknown marker and a fence never closed each
fail, naming the file and line. Run with /usr/bin/python3.
"""

import os
import subprocess
import sys
import tempfile

import harness

RUNNER = os.path.join(harness.REPO, "scripts", "doctest.py")
BUILD = os.path.dirname(os.path.dirname(os.path.abspath(harness.SERVER)))

GOOD = """# good

```sh
curl -s localhost:8080/healthz
# {"status": "SERVING"}
evasion generate --n 2 --seed 1 --side 10 | evasion strategy --input - --format table
# ...
# algorithm_used   EXACT
# ...
```

```
$ echo '{"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":1.2}' | evasion strategy --input -
evasion: u_max must be < 1 (got 1.2)    # exit 2
```

<!-- doctest: parse-only: needs Docker -->
```sh
docker compose -f deploy/compose.yaml up -d
```
"""

BAD = {
    "output": ("```sh\ncurl -s localhost:8080/healthz\n# {\"status\": \"NOT_SERVING\"}\n```\n",
               "bad.md:2: output differs from the doc"),
    "exit": ("```\n$ echo '{\"evaders\":[{\"x\":1,\"y\":1}],\"u_min\":0.1,\"u_max\":1.2}' | "
             "evasion strategy --input -\nevasion: u_max must be < 1 (got 1.2)\n```\n",
             "bad.md:2: exit status 2, expected 0"),
    "parse": ("<!-- doctest: parse-only: needs Docker -->\n```sh\ndocker run ( x\n```\n",
              "bad.md:3: incomplete shell command: docker run ( x"),
    "marker": ("<!-- doctest: sometimes -->\n```sh\necho hi\n```\n",
               "bad.md:2: unknown doctest marker 'sometimes'"),
    "fence": ("text\n\n```sh\necho hi\n", "bad.md:3: fence never closed"),
}


def run(work, name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    r = subprocess.run([sys.executable, RUNNER, "--build-dir", BUILD, path], capture_output=True,
                       text=True, timeout=120)
    return r.returncode, r.stdout + r.stderr


def main():
    failures = []
    with tempfile.TemporaryDirectory(prefix="evasion-doctest-self-") as work:
        rc, out = run(work, "good.md", GOOD)
        if rc != 0 or "doctest: all passed" not in out or "3 outputs compared" not in out:
            failures.append(f"good.md: want a pass with 3 outputs compared, got rc {rc}:\n{out}")
        for case, (text, want) in BAD.items():
            rc, out = run(work, "bad.md", text)
            if rc == 0 or want not in out.replace(work + "/", ""):
                failures.append(f"{case}: want a failure naming '{want}', got rc {rc}:\n{out}")
            else:
                print(f"{case}: fails as it should ({want})")
    for f in failures:
        print("FAIL " + f)
    print("doctest_selftest: " + ("FAILED" if failures else "PASSED"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
