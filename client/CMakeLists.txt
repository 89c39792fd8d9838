# evasion CLI: the API handlers in-process, or the same requests over gRPC (--server).
set(EVASION_HEALTH_PROTO ${CMAKE_CURRENT_SOURCE_DIR}/health.proto)
set(EVASION_HEALTH_OUT ${CMAKE_BINARY_DIR}/generated/client)
file(MAKE_DIRECTORY ${EVASION_HEALTH_OUT})
set(EVASION_HEALTH_SRCS
  ${EVASION_HEALTH_OUT}/health.pb.cc
  ${EVASION_HEALTH_OUT}/health.grpc.pb.cc)
add_custom_command(
  OUTPUT ${EVASION_HEALTH_SRCS}
    ${EVASION_HEALTH_OUT}/health.pb.h ${EVASION_HEALTH_OUT}/health.grpc.pb.h
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --cpp_out=${EVASION_HEALTH_OUT}
    --grpc_out=${EVASION_HEALTH_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${EVASION_HEALTH_PROTO}
  DEPENDS ${EVASION_HEALTH_PROTO}
  COMMENT "Generating C++ from client/health.proto")
add_library(evasion_health_proto STATIC ${EVASION_HEALTH_SRCS})
target_include_directories(evasion_health_proto PUBLIC ${EVASION_HEALTH_OUT})
target_link_libraries(evasion_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

# The CLI's pieces as a library so that tests can link them.
add_library(evasion_cli_lib STATIC
  backend.cc
  generate.cc
  path_cmd.cc
  render.cc
  table.cc
  util.cc)
target_include_directories(evasion_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(evasion_cli_lib
  PUBLIC evasion_api evasion_proto evasion_core evasion_health_proto CLI11::CLI11
    absl::status absl::statusor absl::strings
  PRIVATE evasion_warnings)

set(EVASION_CLI_SOURCES main.cc)
# experiment_cmd.{h,cc} (`evasion experiment ...`) belong to the bound/experiments work.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiment_cmd.cc)
  list(APPEND EVASION_CLI_SOURCES experiment_cmd.cc)
  set(EVASION_HAVE_EXPERIMENTS 1)
else()
  set(EVASION_HAVE_EXPERIMENTS 0)
endif()
add_executable(evasion ${EVASION_CLI_SOURCES})
target_compile_definitions(evasion PRIVATE EVASION_HAVE_EXPERIMENTS=${EVASION_HAVE_EXPERIMENTS})
target_link_libraries(evasion PRIVATE evasion_cli_lib evasion_warnings)
set_target_properties(evasion PROPERTIES OUTPUT_NAME evasion)

if(EVASION_BUILD_TESTS)
  evasion_test(cli_lib_test cli_lib_test.cc evasion_cli_lib)
endif()
