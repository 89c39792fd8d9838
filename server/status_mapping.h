// The one place where errors change representation: absl::Status (from the api handlers)
// -> grpc::Status -> HTTP status and JSON error body. Pure functions; thread-safe.
// Policy: RESOURCE_EXHAUSTED (a request over a service limit) is HTTP 413, CANCELLED is
// 499 (client closed request), UNAVAILABLE (shutting down) is 503.
#ifndef EVASION_SERVER_STATUS_MAPPING_H_
#define EVASION_SERVER_STATUS_MAPPING_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"
#include "grpcpp/support/status.h"

namespace evasion::server {

// gRPC codes share their numeric values with absl codes; this makes it explicit.
grpc::StatusCode ToGrpcCode(absl::StatusCode code);
// With `request`, a field error (INVALID_ARGUMENT, OUT_OF_RANGE, FAILED_PRECONDITION,
// RESOURCE_EXHAUSTED) whose message starts with a field of the request ("u_max must be
// < 1", "evaders[3].y must be finite", "evaders: 30 exceeds ...") also carries a
// google.rpc.Status with a google.rpc.BadRequest naming that field.
grpc::Status ToGrpcStatus(const absl::Status& status,
                          const google::protobuf::Message* request = nullptr);

// The request field an error message starts with ("evaders[3].y"), or empty when the
// message does not start with a field of `request`'s type.
std::string LeadingField(std::string_view message, const google::protobuf::Message& request);

// HTTP status for a gRPC code, e.g. INVALID_ARGUMENT -> 400, DEADLINE_EXCEEDED -> 504.
int ToHttpStatus(grpc::StatusCode code);
int ToHttpStatus(const absl::Status& status);

// Canonical upper-case name: "INVALID_ARGUMENT". Used in JSON bodies, metrics and logs.
std::string_view CodeName(grpc::StatusCode code);
std::string_view CodeName(absl::StatusCode code);

// {"code": "INVALID_ARGUMENT", "message": "..."} with the message JSON-escaped.
std::string ErrorBody(std::string_view code_name, std::string_view message);
std::string ErrorBody(const absl::Status& status);

// Escapes `s` for use inside a JSON string literal (no surrounding quotes).
std::string JsonEscape(std::string_view s);

}  // namespace evasion::server

#endif  // EVASION_SERVER_STATUS_MAPPING_H_
