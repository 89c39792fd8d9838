// Strict proto3 JSON for evasion.v1 messages: unknown fields and malformed JSON are
// InvalidArgument errors; output uses the proto3 JSON mapping with original field names
// and always prints fields that hold default values (so "total_time": 0 is visible).
#ifndef EVASION_API_JSON_H_
#define EVASION_API_JSON_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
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

// Defensive check before a message leaves as an answer: every double/float field,
// recursively, must be finite. Error: OutOfRange "intercepts[3].time is not finite (inf):
// the result exceeds the range of double".
absl::Status CheckAllFinite(const google::protobuf::Message& message);

}  // namespace evasion::api

#endif  // EVASION_API_JSON_H_
