# evasion-server (owned by the server engineer): transport and policy only. Every answer
# comes from the evasion_api handlers.
# HTTP/JSON on Boost.Beast/Asio (header-only, Debian's libboost-dev) with OpenSSL for TLS;
# OpenSSL also checks the TLS files and digests the tokens (server/tls.cc, server/auth.cc).
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)

# The web playground: web/ embedded as bytes (explicit list in web/assets.cmake).
include(${PROJECT_SOURCE_DIR}/web/assets.cmake)
add_library(evasion_web_assets STATIC web_assets.cc ${EVASION_WEB_ASSETS_CC})
target_include_directories(evasion_web_assets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_web_assets PRIVATE evasion_warnings)

# The OpenAPI description (generated in proto/CMakeLists.txt), embedded as bytes like web/:
# the binary serves GET /v1/openapi.json with no file beside it (server/openapi.h).
set(EVASION_OPENAPI_CC ${CMAKE_BINARY_DIR}/generated/openapi/openapi_data.cc)
add_custom_command(
  OUTPUT ${EVASION_OPENAPI_CC}
  COMMAND ${CMAKE_COMMAND} -DIN=${EVASION_OPENAPI_JSON} -DOUT=${EVASION_OPENAPI_CC}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
  DEPENDS ${EVASION_OPENAPI_JSON} ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
          ${PROJECT_SOURCE_DIR}/cmake/hex_array.cmake
  COMMENT "Embedding the OpenAPI description into evasion-server"
  VERBATIM)

# Library for the in-process unit tests below; the binary only adds main.cc.
add_library(evasion_server_lib
  compute_pool.cc
  dispatch.cc
  grpc_service.cc
  health_service.cc
  http_service.cc
  http_routes.cc
  interrupt.cc
  listener_check.cc
  memory_release.cc
  metrics.cc
  options.cc
  request_log.cc
  server.cc
  status_mapping.cc
  auth.cc
  tls.cc
  ${EVASION_OPENAPI_CC})
target_include_directories(evasion_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
add_dependencies(evasion_server_lib evasion_openapi)
target_link_libraries(evasion_server_lib
  PUBLIC
    evasion_api
    evasion_proto
    evasion_third_party_proto
    evasion_web_assets
    gRPC::grpc++
    gRPC::grpc++_reflection
    prometheus-cpp::core
    prometheus-cpp::pull
    spdlog::spdlog
    CLI11::CLI11
    Boost::boost
    OpenSSL::SSL
    OpenSSL::Crypto
    Threads::Threads
  PRIVATE absl::str_format absl::time evasion_warnings)
target_compile_definitions(evasion_server_lib PRIVATE
  EVASION_VERSION="${PROJECT_VERSION}"
  EVASION_GIT_REVISION="${EVASION_GIT_REVISION}")

add_executable(evasion-server main.cc)
target_link_libraries(evasion-server PRIVATE evasion_server_lib evasion_warnings)

if(EVASION_BUILD_TESTS)
  evasion_test(server_batch_test batch_test.cc evasion_server_lib)
  # In-process tests beside the code they test (EvasionServer on free loopback ports).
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
  # The embedded bytes are the files of web/, with their content types and security headers
  # (the same through the real server's HTTP port: tests/web/serving_test.py).
  evasion_test(web_assets_test web_assets_test.cc evasion_web_assets)
  target_compile_definitions(web_assets_test PRIVATE
    EVASION_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
endif()
