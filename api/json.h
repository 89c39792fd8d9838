// SPDX-License-Identifier: Apache-2.0
// Strict proto3 JSON for evasion.v1 messages: unknown fields and malformed JSON are
// InvalidArgument errors; output uses the proto3 JSON mapping with original field names
// and always prints fields that hold default values (so "total_time": 0 is visible).
// The entry point of api/json/: the field tables (field_tables.h), the reader
// (reader.h), the printer (printer.h) and its double formatting (double_format.h).
// JsonObject, the writer of the other JSON the project prints, is api/json/object_writer.h
// (included here). Thread-safe: the per-type field tables that ParseJson and ToJson share
// are built once under a mutex and then read without locks.
#ifndef EVASION_API_JSON_H_
#define EVASION_API_JSON_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "api/json/object_writer.h"
#include "google/protobuf/message.h"

namespace evasion::api {

// Parses `json` into `message` (cleared first). Errors: InvalidArgument
// "request body is not valid JSON for evasion.v1.X: <parser message>".
absl::Status ParseJson(std::string_view json, google::protobuf::Message* message);

// Prints `message` as JSON. `pretty` adds newlines and two-space indentation.
std::string ToJson(const google::protobuf::Message& message, bool pretty = false);

// The same text as ToJson(message) (not pretty), always from protobuf's own printer:
// slow and memory-hungry for large messages; the reference for tests.
std::string ToJsonWithProtobuf(const google::protobuf::Message& message);

// The printer ToJson tries first (compact only): the same text as protobuf's, written by
// a reflection walk. False when `message` holds something it leaves to protobuf (a float,
// a map, a well-known type, a non-finite double, a string that needs escaping); `out` is
// then unspecified. Exposed for tests.
bool ToJsonWithoutProtobuf(const google::protobuf::Message& message, std::string* out);

}  // namespace evasion::api

#endif  // EVASION_API_JSON_H_
