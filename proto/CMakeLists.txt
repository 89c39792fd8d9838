# evasion_proto: generated messages and gRPC stubs for proto/evasion/v1/evasion.proto.
# proto/ holds schemas only; the binding to the core is api/. Every proto evasion.proto
# imports is vendored in third_party/ (one target, evasion_third_party_proto; its
# README.md), so the two include folders proto and proto/third_party are all protoc needs.
add_subdirectory(third_party)

set(EVASION_PROTO ${CMAKE_CURRENT_SOURCE_DIR}/evasion/v1/evasion.proto)
set(EVASION_PROTO_OUT ${CMAKE_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${EVASION_PROTO_OUT})
set(EVASION_PROTO_SRCS
  ${EVASION_PROTO_OUT}/evasion/v1/evasion.pb.cc
  ${EVASION_PROTO_OUT}/evasion/v1/evasion.grpc.pb.cc)
set(EVASION_PROTO_HDRS
  ${EVASION_PROTO_OUT}/evasion/v1/evasion.pb.h
  ${EVASION_PROTO_OUT}/evasion/v1/evasion.grpc.pb.h)
add_custom_command(
  OUTPUT ${EVASION_PROTO_SRCS} ${EVASION_PROTO_HDRS}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --proto_path=${EVASION_THIRD_PARTY_PROTO_DIR}
    --cpp_out=${EVASION_PROTO_OUT}
    --grpc_out=${EVASION_PROTO_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${EVASION_PROTO}
  DEPENDS ${EVASION_PROTO}
  COMMENT "Generating C++ from evasion.proto")
add_library(evasion_proto ${EVASION_PROTO_SRCS})
target_include_directories(evasion_proto PUBLIC ${EVASION_PROTO_OUT})
target_link_libraries(evasion_proto PUBLIC evasion_third_party_proto protobuf::libprotobuf
  gRPC::grpc++)

# The OpenAPI (swagger 2.0) description of the HTTP mapping, generated from the
# google.api.http annotations by Debian's protoc-gen-swagger (golang-grpc-gateway). That
# plugin (1.6.4) predates proto3 `optional` and protoc refuses to run it on a file that has
# one, so it reads a copy with the label removed (openapi_source.cmake): the JSON schema of
# an optional field and a plain one is the same (swagger 2.0 has no presence). The server
# embeds the result (server/openapi.h); docs/openapi.json is the committed copy, and the
# test openapi_committed fails when it differs (refresh: target update-openapi).
find_program(EVASION_PROTOC_GEN_SWAGGER protoc-gen-swagger REQUIRED)
set(EVASION_OPENAPI_SRC_DIR ${CMAKE_BINARY_DIR}/generated/openapi_src)
set(EVASION_OPENAPI_JSON ${EVASION_PROTO_OUT}/evasion/v1/evasion.swagger.json)
set(EVASION_OPENAPI_JSON ${EVASION_OPENAPI_JSON} PARENT_SCOPE)
add_custom_command(
  OUTPUT ${EVASION_OPENAPI_JSON}
  COMMAND ${CMAKE_COMMAND} -DIN=${EVASION_PROTO}
    -DOUT=${EVASION_OPENAPI_SRC_DIR}/evasion/v1/evasion.proto
    -P ${CMAKE_CURRENT_SOURCE_DIR}/openapi_source.cmake
  COMMAND protobuf::protoc
    --proto_path=${EVASION_OPENAPI_SRC_DIR}
    --proto_path=${EVASION_THIRD_PARTY_PROTO_DIR}
    --plugin=protoc-gen-swagger=${EVASION_PROTOC_GEN_SWAGGER}
    --swagger_out=${EVASION_PROTO_OUT}
    evasion/v1/evasion.proto
  DEPENDS ${EVASION_PROTO} ${CMAKE_CURRENT_SOURCE_DIR}/openapi_source.cmake
  COMMENT "Generating the OpenAPI description from evasion.proto (protoc-gen-swagger)"
  VERBATIM)
add_custom_target(evasion_openapi ALL DEPENDS ${EVASION_OPENAPI_JSON})
add_custom_target(update-openapi
  COMMAND ${CMAKE_COMMAND} -E copy ${EVASION_OPENAPI_JSON}
    ${PROJECT_SOURCE_DIR}/docs/openapi.json
  DEPENDS ${EVASION_OPENAPI_JSON}
  COMMENT "Copying the generated OpenAPI description to docs/openapi.json"
  VERBATIM)
