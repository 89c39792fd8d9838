# SPDX-License-Identifier: Apache-2.0
"""The schema stands alone (ctest e2e_schema_standalone).

Plain protoc, from a copy of proto/ in a temporary directory (so no file of the tree or of
any Debian -dev package but protoc's own well-known types can be found), with the two
include folders proto and proto/third_party: --descriptor_set_out --include_imports and
--python_out both work, and the descriptor set holds every rpc with its google.api.http
annotation. (README.md's Python section is the package clients/python, whose install and
snippet the ctest pyclient_install runs; its modules are protoc's with the same two
include folders, clients/python/gen_protos.py, checked by pyclient_protos_committed.)
Run with /usr/bin/python3 (grpcio, protobuf).
"""

import os
import shutil
import subprocess
import sys
import tempfile

import harness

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


def main():
    work = tempfile.mkdtemp(prefix="evasion-schema-")
    try:
        plain_protoc(work)
    except AssertionError as e:
        print(f"schema_standalone: FAILED: {e}")
        return 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("schema_standalone: PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
