# evasion-server (owned by the server engineer): transport and policy only. Every answer
# comes from the evasion_api handlers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Library for the in-process tests in tests/server; the binary only adds main.cc.
add_library(evasion_server_lib
  dispatch.cc
  grpc_service.cc
  http_service.cc
  interrupt.cc
  metrics.cc
  options.cc
  request_log.cc
  server.cc
  status_mapping.cc)
target_include_directories(evasion_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_server_lib
  PUBLIC
    evasion_api
    evasion_proto
    evasion_third_party_proto
    gRPC::grpc++
    gRPC::grpc++_reflection
    prometheus-cpp::core
    prometheus-cpp::pull
    spdlog::spdlog
    CLI11::CLI11
    PkgConfig::HTTPLIB
    Threads::Threads
  PRIVATE absl::str_format absl::time evasion_warnings)
target_compile_definitions(evasion_server_lib PRIVATE
  EVASION_VERSION="${PROJECT_VERSION}"
  EVASION_GIT_REVISION="${EVASION_GIT_REVISION}")

add_executable(evasion-server main.cc)
target_link_libraries(evasion-server PRIVATE evasion_server_lib evasion_warnings)
