// SPDX-License-Identifier: Apache-2.0
// The protobuf wire encoding of an InterceptTimeResponse written straight from an
// api::InterceptTimeResult, without building its 2n messages: byte for byte what
// ToProto(result) then SerializeToString gives (fields in number order; a proto3 scalar
// left out exactly when protoc's code leaves it out: a double whose bits are all zero, a
// zero integer or enum, false). The gRPC server answers InterceptTime with it
// (server/grpc_service.cc); api/wire_test.cc holds it to protobuf's own serializer.
// Thread-safe (pure functions).
#ifndef EVASION_API_WIRE_H_
#define EVASION_API_WIRE_H_

#include <cstddef>
#include <cstdint>

#include "api/handlers.h"

namespace evasion::api {

// The encoded size in bytes.
std::size_t WireSize(const InterceptTimeResult& result);

// Writes the WireSize(result) bytes at `out` and returns one past the last.
// REQUIRES: `out` has room for WireSize(result) bytes.
uint8_t* WriteWire(const InterceptTimeResult& result, uint8_t* out);

}  // namespace evasion::api

#endif  // EVASION_API_WIRE_H_
