#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes evasion_client/_proto/schema.binpb (the package's schema) from the .proto files.

Usage: clients/python/gen_protos.py [--check] [--protoc PATH]

schema.binpb is the FileDescriptorSet that Debian 12's protoc (protobuf-compiler 3.21)
makes with --include_imports from proto/evasion/v1/evasion.proto, the files it imports
(proto/third_party/) and Debian's grpc-proto health.proto. It is committed, so `pip install`
needs neither protoc nor grpc_tools; evasion_client/_proto/__init__.py builds the message
classes and stubs from it at import, in a descriptor pool of the package's own. --check
makes it again into a temporary directory and fails (exit 1) when the committed copy's bytes
differ: the ctest pyclient_protos_committed runs it. Standard library only.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PROTO = os.path.join(REPO, "proto")
THIRD_PARTY = os.path.join(PROTO, "third_party")
GRPC_PROTO = "/usr/share/grpc-proto"  # Debian's grpc-proto
OUT = os.path.join(HERE, "evasion_client", "_proto", "schema.binpb")

FILES = [
    "evasion/v1/evasion.proto",
    "google/api/annotations.proto",
    "google/api/http.proto",
    "google/rpc/status.proto",
    "google/rpc/error_details.proto",
    "protoc-gen-swagger/options/annotations.proto",
    "protoc-gen-swagger/options/openapiv2.proto",
    "grpc/health/v1/health.proto",
]


def generate(out, protoc):
    subprocess.run([protoc, f"-I{PROTO}", f"-I{THIRD_PARTY}", f"-I{GRPC_PROTO}",
                    "--include_imports", f"--descriptor_set_out={out}"] + FILES, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="fail when the committed schema.binpb differs from a fresh one")
    ap.add_argument("--protoc", default=shutil.which("protoc") or "/usr/bin/protoc")
    args = ap.parse_args()
    rel = os.path.relpath(OUT, REPO)
    if not args.check:
        generate(OUT, args.protoc)
        print(f"gen_protos: wrote {rel} ({os.path.getsize(OUT)} bytes)")
        return 0
    with tempfile.TemporaryDirectory(prefix="evasion-pyproto-check-") as tmp:
        fresh = os.path.join(tmp, "schema.binpb")
        generate(fresh, args.protoc)
        with open(fresh, "rb") as f:
            want = f.read()
    try:
        with open(OUT, "rb") as f:
            have = f.read()
    except FileNotFoundError:
        have = None
    if have != want:
        print(f"gen_protos: {rel} is out of date with the schema; run "
              "clients/python/gen_protos.py and commit the result", file=sys.stderr)
        return 1
    print(f"gen_protos: {rel} matches the schema ({len(want)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
