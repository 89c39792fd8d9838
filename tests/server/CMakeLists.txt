# In-process tests of evasion-server (owned by the server engineer).
evasion_test(status_mapping_test status_mapping_test.cc evasion_server_lib)
evasion_test(interrupt_test interrupt_test.cc evasion_server_lib)
evasion_test(listener_check_test listener_check_test.cc evasion_server_lib)
evasion_test(grpc_server_test grpc_server_test.cc evasion_server_lib)
evasion_test(http_server_test http_server_test.cc evasion_server_lib OpenSSL::SSL)
evasion_test(options_test options_test.cc evasion_server_lib)
evasion_test(memory_release_test memory_release_test.cc evasion_server_lib)
evasion_test(auth_test auth_test.cc evasion_server_lib)
evasion_test(http_security_test http_security_test.cc evasion_server_lib OpenSSL::SSL)
evasion_test(openapi_test openapi_test.cc evasion_server_lib)
# docs/openapi.json is the generated OpenAPI description (proto/CMakeLists.txt), not stale.
add_test(NAME openapi_committed
  COMMAND ${CMAKE_COMMAND} -DCOMMITTED=${PROJECT_SOURCE_DIR}/docs/openapi.json
    -DGENERATED=${EVASION_OPENAPI_JSON} -P ${CMAKE_CURRENT_SOURCE_DIR}/openapi_committed.cmake)
