# End-to-end tests against the real evasion-server binary (owned by the server engineer):
# Python grpcio interop (stubs generated from proto/ at test time), HTTP/JSON and
# /metrics, graceful shutdown. They need Debian's /usr/bin/python3 with python3-grpcio
# (the python3 on PATH may be another interpreter without grpc).
find_program(EVASION_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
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
  add_test(NAME e2e_${test}
    COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.py)
  set_tests_properties(e2e_${test} PROPERTIES
    ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_CLI=$<TARGET_FILE:evasion>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300
    LABELS e2e)
endforeach()

# front: the hardened HAProxy front (deploy/lb/haproxy.cfg) against HTTP/2 rapid reset,
# CONTINUATION floods and incomplete 4 MiB messages, through it and against the bare server
# (about 60 s; needs Debian's haproxy and python3-h2).
find_program(EVASION_HAPROXY haproxy PATHS /usr/sbin NO_DEFAULT_PATH)
if(EVASION_HAPROXY)
  add_test(NAME e2e_front
    COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/front_test.py)
  set_tests_properties(e2e_front PROPERTIES
    ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;EVASION_HAPROXY=${EVASION_HAPROXY};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 180
    RUN_SERIAL TRUE
    LABELS e2e)
else()
  message(WARNING "tests/e2e: /usr/sbin/haproxy not found; e2e_front not registered")
endif()

# The soak (about 2 minutes of mixed traffic; tests/e2e/soak_test.py). Run it alone with
# `ctest --test-dir build -L soak`.
add_test(NAME e2e_soak COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.py)
set_tests_properties(e2e_soak PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 420
  RUN_SERIAL TRUE
  LABELS "e2e;soak")

# The schema stands alone (plain protoc with proto/ and proto/third_party/; the README's Python
# section, the package clients/python, has its own ctests), and the docs' commands run as shown
# (scripts/doctest.py: every shell block of README.md and docs/*.md, docs/service.md).
add_test(NAME e2e_schema_standalone
  COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/schema_test.py)
add_test(NAME e2e_docs_commands
  COMMAND ${EVASION_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/doctest.py
    --build-dir ${CMAKE_BINARY_DIR})
# ... and fails when a doc drifts (changed output, exit status, unparsable block, marker).
add_test(NAME e2e_doctest_selftest
  COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/doctest_selftest.py)
set_tests_properties(e2e_schema_standalone e2e_docs_commands e2e_doctest_selftest PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 240
  LABELS e2e)
