# evasion-server (owned by the server engineer): transport and policy only. Every answer
# comes from the evasion_api handlers.
# HTTP/JSON on Boost.Beast/Asio (header-only, Debian's libboost-dev) with OpenSSL for TLS;
# OpenSSL also checks the TLS files and digests the tokens (server/tls.cc, server/auth.cc).
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)

# google.rpc.Status and BadRequest (error details on gRPC errors naming the bad field).
set(EVASION_RPC_PROTO_OUT ${CMAKE_BINARY_DIR}/generated/server)
file(MAKE_DIRECTORY ${EVASION_RPC_PROTO_OUT})
set(EVASION_RPC_PROTO_SRCS
  ${EVASION_RPC_PROTO_OUT}/google/rpc/status.pb.cc
  ${EVASION_RPC_PROTO_OUT}/google/rpc/error_details.pb.cc)
add_custom_command(
  OUTPUT ${EVASION_RPC_PROTO_SRCS}
    ${EVASION_RPC_PROTO_OUT}/google/rpc/status.pb.h
    ${EVASION_RPC_PROTO_OUT}/google/rpc/error_details.pb.h
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}/proto
    --cpp_out=${EVASION_RPC_PROTO_OUT}
    ${CMAKE_CURRENT_SOURCE_DIR}/proto/google/rpc/status.proto
    ${CMAKE_CURRENT_SOURCE_DIR}/proto/google/rpc/error_details.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/google/rpc/status.proto
    ${CMAKE_CURRENT_SOURCE_DIR}/proto/google/rpc/error_details.proto
  COMMENT "Generating C++ from server/proto/google/rpc/*.proto")
add_library(evasion_server_rpc_proto STATIC ${EVASION_RPC_PROTO_SRCS})
target_include_directories(evasion_server_rpc_proto PUBLIC ${EVASION_RPC_PROTO_OUT})
target_link_libraries(evasion_server_rpc_proto PUBLIC protobuf::libprotobuf)

# The web playground: web/ embedded as bytes (explicit list in web/assets.cmake).
include(${PROJECT_SOURCE_DIR}/web/assets.cmake)
add_library(evasion_web_assets STATIC web_assets.cc ${EVASION_WEB_ASSETS_CC})
target_include_directories(evasion_web_assets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_web_assets PRIVATE evasion_warnings)

# Library for the in-process tests in tests/server; the binary only adds main.cc.
add_library(evasion_server_lib
  compute_pool.cc
  dispatch.cc
  grpc_service.cc
  http_service.cc
  interrupt.cc
  metrics.cc
  options.cc
  request_log.cc
  server.cc
  status_mapping.cc
  auth.cc
  tls.cc)
target_include_directories(evasion_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_server_lib
  PUBLIC
    evasion_api
    evasion_proto
    evasion_server_rpc_proto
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
  PRIVATE evasion_warnings)
target_compile_definitions(evasion_server_lib PRIVATE
  EVASION_VERSION="${PROJECT_VERSION}"
  EVASION_GIT_REVISION="${EVASION_GIT_REVISION}")

add_executable(evasion-server main.cc)
target_link_libraries(evasion-server PRIVATE evasion_server_lib evasion_warnings)
