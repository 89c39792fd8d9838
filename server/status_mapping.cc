// SPDX-License-Identifier: Apache-2.0
#include "server/status_mapping.h"

#include <iterator>
#include <string_view>

#include "api/json/object_writer.h"
#include "evasion/field_error.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "grpcpp/support/error_details.h"

namespace evasion::server {

namespace {

// Each status code in its three forms and its HTTP status, a row a code in the order of
// their numbers (absl's and gRPC's are the same, 0..16).
struct CodeRow {
  absl::StatusCode absl;
  grpc::StatusCode grpc;
  std::string_view name;
  int http;
};

constexpr CodeRow kCodeRows[] = {
    {absl::StatusCode::kOk, grpc::StatusCode::OK, "OK", 200},
    {absl::StatusCode::kCancelled, grpc::StatusCode::CANCELLED, "CANCELLED", 499},
    {absl::StatusCode::kUnknown, grpc::StatusCode::UNKNOWN, "UNKNOWN", 500},
    {absl::StatusCode::kInvalidArgument, grpc::StatusCode::INVALID_ARGUMENT, "INVALID_ARGUMENT",
     400},
    {absl::StatusCode::kDeadlineExceeded, grpc::StatusCode::DEADLINE_EXCEEDED, "DEADLINE_EXCEEDED",
     504},
    {absl::StatusCode::kNotFound, grpc::StatusCode::NOT_FOUND, "NOT_FOUND", 404},
    {absl::StatusCode::kAlreadyExists, grpc::StatusCode::ALREADY_EXISTS, "ALREADY_EXISTS", 409},
    {absl::StatusCode::kPermissionDenied, grpc::StatusCode::PERMISSION_DENIED, "PERMISSION_DENIED",
     403},
    {absl::StatusCode::kResourceExhausted, grpc::StatusCode::RESOURCE_EXHAUSTED,
     "RESOURCE_EXHAUSTED", 413},
    {absl::StatusCode::kFailedPrecondition, grpc::StatusCode::FAILED_PRECONDITION,
     "FAILED_PRECONDITION", 400},
    {absl::StatusCode::kAborted, grpc::StatusCode::ABORTED, "ABORTED", 409},
    {absl::StatusCode::kOutOfRange, grpc::StatusCode::OUT_OF_RANGE, "OUT_OF_RANGE", 400},
    {absl::StatusCode::kUnimplemented, grpc::StatusCode::UNIMPLEMENTED, "UNIMPLEMENTED", 501},
    {absl::StatusCode::kInternal, grpc::StatusCode::INTERNAL, "INTERNAL", 500},
    {absl::StatusCode::kUnavailable, grpc::StatusCode::UNAVAILABLE, "UNAVAILABLE", 503},
    {absl::StatusCode::kDataLoss, grpc::StatusCode::DATA_LOSS, "DATA_LOSS", 500},
    {absl::StatusCode::kUnauthenticated, grpc::StatusCode::UNAUTHENTICATED, "UNAUTHENTICATED", 401},
};

// The row of the code numbered `code`, or UNKNOWN's for a number past them.
constexpr const CodeRow& RowOf(int code) {
  return code >= 0 && code < static_cast<int>(std::size(kCodeRows)) ? kCodeRows[code]
                                                                    : kCodeRows[2];
}

constexpr bool RowsInOrder() {
  for (int i = 0; i < static_cast<int>(std::size(kCodeRows)); ++i) {
    if (static_cast<int>(kCodeRows[i].absl) != i || static_cast<int>(kCodeRows[i].grpc) != i) {
      return false;
    }
  }
  return kCodeRows[2].grpc == grpc::StatusCode::UNKNOWN;
}
static_assert(RowsInOrder());

}  // namespace

grpc::StatusCode ToGrpcCode(absl::StatusCode code) { return RowOf(static_cast<int>(code)).grpc; }

google::rpc::Status ToRpcStatus(const absl::Status& status) {
  google::rpc::Status details;
  details.set_code(static_cast<int>(ToGrpcCode(status.code())));
  details.set_message(std::string(status.message()));
  if (const std::string field = ErrorField(status); !field.empty()) {
    google::rpc::BadRequest bad_request;
    google::rpc::BadRequest::FieldViolation* v = bad_request.add_field_violations();
    v->set_field(field);
    v->set_description(std::string(status.message()));
    details.add_details()->PackFrom(bad_request);
  }
  return details;
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const grpc::StatusCode code = ToGrpcCode(status.code());
  if (ErrorField(status).empty()) return grpc::Status(code, std::string(status.message()));
  grpc::Status out;
  grpc::SetErrorDetails(ToRpcStatus(status), &out);
  return out;
}

int ToHttpStatus(grpc::StatusCode code) { return RowOf(static_cast<int>(code)).http; }

int ToHttpStatus(const absl::Status& status) { return ToHttpStatus(ToGrpcCode(status.code())); }

std::string_view CodeName(grpc::StatusCode code) { return RowOf(static_cast<int>(code)).name; }

std::string_view CodeName(absl::StatusCode code) { return CodeName(ToGrpcCode(code)); }

std::string ErrorBody(std::string_view code_name, std::string_view message,
                      std::string_view field) {
  return api::JsonObject()
      .Add("code", code_name)
      .Add("message", message)
      .Add("field", field)
      .Finish();
}

std::string ErrorBody(const absl::Status& status) {
  const absl::string_view m = status.message();
  return ErrorBody(CodeName(status.code()), std::string_view(m.data(), m.size()),
                   ErrorField(status));
}

}  // namespace evasion::server
