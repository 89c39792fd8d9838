# SPDX-License-Identifier: Apache-2.0
"""pytest fixtures: the real evasion-server on free loopback ports, and certificates.

The server is tests/e2e/harness.py's Server (the binary of $EVASION_SERVER started with
port 0; ports read back from its startup log). The package is imported from the source
tree (ctest sets PYTHONPATH to clients/python); test_install.py checks the installed one.
"""

import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.join(REPO, "tests", "e2e"))

import harness  # noqa: E402  (tests/e2e/harness.py)

CLI = os.environ.get("EVASION_CLI", os.path.join(REPO, "build", "bin", "evasion"))
TOKEN = "tok-pyclient-0123456789"


@pytest.fixture(scope="session")
def server():
    with harness.Server() as s:
        yield s


@pytest.fixture(scope="session")
def target(server):
    return server.grpc_target()


def openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


@pytest.fixture(scope="session")
def pki(tmp_path_factory):
    """ca.pem (and ca2.pem, another CA), server.pem/key for 127.0.0.1 and localhost,
    client.pem/key, all by openssl (as tests/e2e/security_test.py makes them)."""
    d = str(tmp_path_factory.mktemp("pki"))
    for ca in ("ca", "ca2"):
        openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj",
                f"/CN=pyclient test {ca}", "-keyout", f"{ca}.key", "-out", f"{ca}.pem", cwd=d)
    with open(os.path.join(d, "server.ext"), "w") as f:
        f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\nextendedKeyUsage=serverAuth\n")
    with open(os.path.join(d, "client.ext"), "w") as f:
        f.write("extendedKeyUsage=clientAuth\n")
    for name, ext in (("server", "server.ext"), ("client", "client.ext")):
        openssl("req", "-newkey", "rsa:2048", "-nodes", "-subj", f"/CN={name}", "-keyout",
                f"{name}.key", "-out", f"{name}.csr", cwd=d)
        openssl("x509", "-req", "-in", f"{name}.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                "-CAcreateserial", "-days", "2", "-extfile", ext, "-out", f"{name}.pem",
                cwd=d)
    return d


@pytest.fixture(scope="session")
def tls_server(pki):
    """A server with TLS (server certificate only) and a bearer token file."""
    tokens = os.path.join(pki, "tokens")
    with open(tokens, "w") as f:
        f.write(TOKEN + "\n")
    with harness.Server("--tls-cert", os.path.join(pki, "server.pem"), "--tls-key",
                        os.path.join(pki, "server.key"), "--auth-token-file", tokens) as s:
        yield s


@pytest.fixture(scope="session")
def mtls_server(pki):
    """A server that also requires a client certificate signed by ca.pem."""
    with harness.Server("--tls-cert", os.path.join(pki, "server.pem"), "--tls-key",
                        os.path.join(pki, "server.key"), "--tls-client-ca",
                        os.path.join(pki, "ca.pem")) as s:
        yield s
