# SPDX-License-Identifier: Apache-2.0
"""The schema stands alone (ctest e2e_schema_standalone).

1. Plain protoc, from a copy of proto/ in a temporary directory (so no file of the tree or
   of any Debian -dev package but protoc's own well-known types can be found), with the two
   include folders proto and proto/third_party: --descriptor_set_out --include_imports and
   --python_out both work, and the descriptor set holds every rpc with its google.api.http
   annotation.
2. The README's Python recipe, taken from README.md itself (the ```sh block that runs
   protoc --python_out, then the ```python block), generates stubs into a temporary
   directory and its snippet calls a real evasion-server and prints the README's answer.
Run with /usr/bin/python3 (grpcio, protobuf).
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile

import harness

README = os.path.join(harness.REPO, "README.md")
METHODS = ["ComputeStrategy", "InterceptTime", "UpperBound", "CaptureTour", "PlanCapture"]
HTTP_EXTENSION = 72295728  # google.api.http on MethodOptions (google/api/annotations.proto)


def check(cond, what):
    if not cond:
        raise AssertionError(what)


def plain_protoc(work):
    from google.protobuf import descriptor_pb2
    copy = os.path.join(work, "copy")
    shutil.copytree(harness.PROTO_DIR, os.path.join(copy, "proto"))
    protoc = shutil.which("protoc") or "/usr/bin/protoc"
    ds = os.path.join(work, "evasion.pb")
    py = os.path.join(work, "py")
    os.makedirs(py)
    r = subprocess.run([protoc, "-Iproto", "-Iproto/third_party", f"--descriptor_set_out={ds}",
                        "--include_imports", f"--python_out={py}", "evasion/v1/evasion.proto"],
                       cwd=copy, capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"protoc -Iproto -Iproto/third_party failed: {r.stderr}")
    fds = descriptor_pb2.FileDescriptorSet()
    fds.ParseFromString(open(ds, "rb").read())
    names = [f.name for f in fds.file]
    for need in ["evasion/v1/evasion.proto", "google/api/annotations.proto", "google/api/http.proto",
                 "protoc-gen-swagger/options/annotations.proto",
                 "protoc-gen-swagger/options/openapiv2.proto", "google/protobuf/descriptor.proto"]:
        check(need in names, f"descriptor set lacks {need}: {names}")
    evasion = next(f for f in fds.file if f.name == "evasion/v1/evasion.proto")
    service = next(s for s in evasion.service if s.name == "EvasionService")
    got = {m.name: m for m in service.method}
    for name in METHODS:
        check(name in got, f"EvasionService has no {name}")
        # The annotation survives as an unknown field of MethodOptions: its tag, the varint
        # of (72295728 << 3) | 2 (field 72295728, length-delimited), is in the bytes.
        opts = got[name].options.SerializeToString()
        tag = (HTTP_EXTENSION << 3) | 2
        varint = bytearray()
        while True:
            b, tag = tag & 0x7F, tag >> 7
            varint.append(b | (0x80 if tag else 0))
            if not tag:
                break
        check(bytes(varint) in opts, f"{name} has no google.api.http option")
    check(os.path.exists(os.path.join(py, "evasion", "v1", "evasion_pb2.py")),
          "--python_out wrote no evasion/v1/evasion_pb2.py")
    print(f"plain protoc: {len(names)} files in the descriptor set, "
          f"{len(METHODS)} rpcs with google.api.http, python_out OK")


def readme_recipe(work):
    text = open(README, encoding="utf-8").read()
    blocks = re.findall(r"^```(\w*)\n(.*?)^```", text, re.S | re.M)
    idx = next((i for i, (tag, body) in enumerate(blocks)
                if tag == "sh" and "--python_out" in body), None)
    check(idx is not None, "README.md has no ```sh block running protoc --python_out")
    sh = blocks[idx][1]
    py = next((body for tag, body in blocks[idx + 1:] if tag == "python"), None)
    check(py is not None, "README.md has no ```python block after the protoc recipe")
    check("-Iproto/third_party" in sh, "README's protoc recipe lacks -Iproto/third_party")
    stubs = os.path.join(work, "stubs")
    sh = sh.replace("/tmp/stubs", stubs)
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", sh], cwd=harness.REPO,
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"README's protoc recipe failed ({r.returncode}): {r.stderr}")
    with harness.Server() as server:
        snippet = py.replace("/tmp/stubs", stubs).replace(
            "localhost:50051", f"127.0.0.1:{server.grpc_port}")
        r = subprocess.run(["/usr/bin/python3", "-c", snippet], cwd=work,
                           capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"README's Python snippet failed ({r.returncode}): {r.stderr}")
    m = re.fullmatch(r"(\S+) \[(\S+), (\S+)\] (True|False)\n", r.stdout)
    check(m is not None, f"README's Python snippet printed {r.stdout!r}")
    check(abs(float(m.group(1)) - 15) < 1e-9, f"total_time {m.group(1)}, want 15")
    check([float(m.group(2)), float(m.group(3))] == [0.6, 0.6], f"speeds {m.groups()[1:3]}")
    check(m.group(4) == "True", "proven_optimal is not True")
    print(f"README recipe: stubs generated, snippet printed {r.stdout.strip()}")


def main():
    work = tempfile.mkdtemp(prefix="evasion-schema-")
    try:
        plain_protoc(work)
        readme_recipe(work)
    except AssertionError as e:
        print(f"schema_standalone: FAILED: {e}")
        return 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("schema_standalone: PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
