# End-to-end tests against the real evasion-server binary (owned by the server engineer):
# Python grpcio interop (stubs generated from proto/ at test time), HTTP/JSON and
# /metrics, graceful shutdown. They need Debian's /usr/bin/python3 with python3-grpcio
# (the python3 on PATH may be another interpreter without grpc; tests/CMakeLists.txt's
# evasion_python_test).
if(NOT EVASION_SYSTEM_PYTHON3)
  message(WARNING "tests/e2e: /usr/bin/python3 not found; e2e tests not registered")
  return()
endif()

# security: TLS, mutual TLS, tokens (needs openssl); limits: bounded work per request.
find_program(EVASION_OPENSSL openssl)
set(EVASION_E2E_TESTS grpc_interop http shutdown edge keepalive plan limits openapi)
# issue 18's protocol cases: Watch at shutdown, malformed bytes and field errors, one
# connection at the advertised width (python3-h2 reads the SETTINGS), TLS resumption.
list(APPEND EVASION_E2E_TESTS health_watch protocol one_connection)
# hardening_grpc: issue 17, rows D8 D10 D11 D12 L3 (needs python3-h2).
list(APPEND EVASION_E2E_TESTS hardening_grpc)
# issue 19: the ComputeStrategyBatch stream, POST /v1/strategy:batch, the CLI's --input FILE.ndjson.
list(APPEND EVASION_E2E_TESTS batch)
if(EVASION_OPENSSL)
  list(APPEND EVASION_E2E_TESTS security tls_resume)
  # issue 17's HTTP rows (D1-D5, L1, L2, L4): bounded attacks, about 30 s.
  list(APPEND EVASION_E2E_TESTS hardening_http)
else()
  message(WARNING "tests/e2e: openssl not found; e2e_security, e2e_tls_resume, e2e_hardening_http not registered")
endif()
foreach(test IN LISTS EVASION_E2E_TESTS)
  evasion_python_test(e2e_${test} ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.py
    ENV "EVASION_CLI=$<TARGET_FILE:evasion>")
endforeach()

# front: the hardened HAProxy front (deploy/lb/haproxy.cfg) against HTTP/2 rapid reset,
# CONTINUATION floods and incomplete 4 MiB messages, through it and against the bare server
# (about 60 s; needs Debian's haproxy and python3-h2).
find_program(EVASION_HAPROXY haproxy PATHS /usr/sbin NO_DEFAULT_PATH)
if(EVASION_HAPROXY)
  evasion_python_test(e2e_front ${CMAKE_CURRENT_SOURCE_DIR}/front_test.py
    ENV "EVASION_HAPROXY=${EVASION_HAPROXY}" TIMEOUT 180 RUN_SERIAL)
else()
  message(WARNING "tests/e2e: /usr/sbin/haproxy not found; e2e_front not registered")
endif()

# The soak (about 2 minutes of mixed traffic; tests/e2e/soak_test.py). Run it alone with
# `ctest --test-dir build -L soak`.
evasion_python_test(e2e_soak ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.py TIMEOUT 420 RUN_SERIAL
  LABELS e2e soak)

# The schema stands alone (plain protoc with proto/ and proto/third_party/; the README's Python
# section, the package clients/python, has its own ctests), and the docs' commands run as shown
# (scripts/doctest.py: every shell block of README.md and docs/*.md, docs/service.md).
evasion_python_test(e2e_schema_standalone ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.py
  TIMEOUT 240)
evasion_python_test(e2e_docs_commands ${PROJECT_SOURCE_DIR}/scripts/doctest.py
  ARGS --build-dir ${CMAKE_BINARY_DIR} TIMEOUT 240)
# ... and fails when a doc drifts (changed output, exit status, unparsable block, marker).
evasion_python_test(e2e_doctest_selftest ${CMAKE_CURRENT_SOURCE_DIR}/doctest_selftest.py
  TIMEOUT 240)
