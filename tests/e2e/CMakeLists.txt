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
# hardening_grpc: issue 17, rows D8 D10 D11 D12 L3 (needs python3-h2).
list(APPEND EVASION_E2E_TESTS hardening_grpc)
if(EVASION_OPENSSL)
  list(APPEND EVASION_E2E_TESTS security)
else()
  message(WARNING "tests/e2e: openssl not found; e2e_security not registered")
endif()
foreach(test IN LISTS EVASION_E2E_TESTS)
  add_test(NAME e2e_${test}
    COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.py)
  set_tests_properties(e2e_${test} PROPERTIES
    ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_CLI=$<TARGET_FILE:evasion>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300
    LABELS e2e)
endforeach()

# The soak (about 2 minutes of mixed traffic; tests/e2e/soak_test.py). Run it alone with
# `ctest --test-dir build -L soak`.
add_test(NAME e2e_soak COMMAND ${EVASION_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.py)
set_tests_properties(e2e_soak PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 420
  RUN_SERIAL TRUE
  LABELS "e2e;soak")
