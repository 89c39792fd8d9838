// SPDX-License-Identifier: Apache-2.0
// The one place where errors change representation: absl::Status (from the api handlers)
// -> grpc::Status -> HTTP status and JSON error body. The field an error is about comes
// from the status payload (evasion/field_error.h), never from its text. Pure functions;
// thread-safe.
// Policy: RESOURCE_EXHAUSTED (a request over a service limit) is HTTP 413, CANCELLED is
// 499 (client closed request), UNAVAILABLE (shutting down) is 503.
#ifndef EVASION_SERVER_STATUS_MAPPING_H_
#define EVASION_SERVER_STATUS_MAPPING_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/rpc/status.pb.h"
#include "grpcpp/support/status.h"

namespace evasion::server {

// gRPC codes share their numeric values with absl codes; this makes it explicit.
grpc::StatusCode ToGrpcCode(absl::StatusCode code);
// A status that carries a field (evasion::ErrorField) also carries a google.rpc.Status
// with a google.rpc.BadRequest naming that field in grpc-status-details-bin.
grpc::Status ToGrpcStatus(const absl::Status& status);
// The google.rpc.Status of a failed call or batch item: code, message and, when the
// status carries a field, one google.rpc.BadRequest detail naming it (the same detail
// ToGrpcStatus sends in grpc-status-details-bin).
google::rpc::Status ToRpcStatus(const absl::Status& status);

// HTTP status for a gRPC code, e.g. INVALID_ARGUMENT -> 400, DEADLINE_EXCEEDED -> 504.
int ToHttpStatus(grpc::StatusCode code);
int ToHttpStatus(const absl::Status& status);

// Canonical upper-case name: "INVALID_ARGUMENT". Used in JSON bodies, metrics and logs.
std::string_view CodeName(grpc::StatusCode code);
std::string_view CodeName(absl::StatusCode code);

// The HTTP error body, an evasion.v1.Error: {"code": "INVALID_ARGUMENT", "message":
// "...", "field": "u_max"}. "field" is always present, "" when the error names none.
std::string ErrorBody(std::string_view code_name, std::string_view message,
                      std::string_view field = "");
std::string ErrorBody(const absl::Status& status);

}  // namespace evasion::server

#endif  // EVASION_SERVER_STATUS_MAPPING_H_
