# evasion_proto: generated messages and gRPC stubs for proto/evasion/v1/evasion.proto.
# proto/ holds schemas only; the binding to the core is api/.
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
    --cpp_out=${EVASION_PROTO_OUT}
    --grpc_out=${EVASION_PROTO_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${EVASION_PROTO}
  DEPENDS ${EVASION_PROTO}
  COMMENT "Generating C++ from evasion.proto")
add_library(evasion_proto ${EVASION_PROTO_SRCS})
target_include_directories(evasion_proto PUBLIC ${EVASION_PROTO_OUT})
target_link_libraries(evasion_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
