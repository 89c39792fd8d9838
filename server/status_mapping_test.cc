// SPDX-License-Identifier: Apache-2.0
// The one error mapping: absl code -> gRPC code -> HTTP status, names and JSON bodies.
#include "server/status_mapping.h"

#include "api/json.h"
#include "evasion/field_error.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"
#include "grpcpp/support/error_details.h"
#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;

TEST(StatusMapping, EveryAbslCodeKeepsItsNumberInGrpc) {
  for (int c = 0; c <= 16; ++c) {
    EXPECT_EQ(static_cast<int>(ToGrpcCode(static_cast<absl::StatusCode>(c))), c) << c;
  }
}

TEST(StatusMapping, HttpStatusesFollowTheDocumentedTable) {
  EXPECT_EQ(ToHttpStatus(absl::OkStatus()), 200);
  EXPECT_EQ(ToHttpStatus(absl::InvalidArgumentError("x")), 400);
  EXPECT_EQ(ToHttpStatus(absl::OutOfRangeError("x")), 400);
  EXPECT_EQ(ToHttpStatus(absl::FailedPreconditionError("x")), 400);
  EXPECT_EQ(ToHttpStatus(absl::ResourceExhaustedError("x")), 413);
  EXPECT_EQ(ToHttpStatus(absl::DeadlineExceededError("x")), 504);
  EXPECT_EQ(ToHttpStatus(absl::CancelledError("x")), 499);
  EXPECT_EQ(ToHttpStatus(absl::UnavailableError("x")), 503);
  EXPECT_EQ(ToHttpStatus(absl::InternalError("x")), 500);
  EXPECT_EQ(ToHttpStatus(absl::UnknownError("x")), 500);
  EXPECT_EQ(ToHttpStatus(absl::DataLossError("x")), 500);
  EXPECT_EQ(ToHttpStatus(absl::UnimplementedError("x")), 501);
  EXPECT_EQ(ToHttpStatus(absl::NotFoundError("x")), 404);
}

TEST(StatusMapping, GrpcStatusCarriesCodeAndMessage) {
  const grpc::Status s = ToGrpcStatus(absl::InvalidArgumentError("u_max must be < 1 (got 1.2)"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "u_max must be < 1 (got 1.2)");
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
}

TEST(StatusMapping, CodeNamesAreCanonical) {
  EXPECT_EQ(CodeName(absl::StatusCode::kResourceExhausted), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(CodeName(grpc::StatusCode::DEADLINE_EXCEEDED), "DEADLINE_EXCEEDED");
  EXPECT_EQ(CodeName(absl::StatusCode::kOk), "OK");
}

TEST(StatusMapping, ErrorBodyEscapesTheMessage) {
  const std::string body = ErrorBody(absl::InvalidArgumentError("bad \"x\"\nline\\two \x01"));
  EXPECT_EQ(body,
            "{\"code\": \"INVALID_ARGUMENT\", \"message\": \"bad \\\"x\\\"\\nline\\\\two "
            "\\u0001\", \"field\": \"\"}");
  EXPECT_THAT(ErrorBody("NOT_FOUND", "no endpoint"), HasSubstr("\"code\": \"NOT_FOUND\""));
}

// The body is the schema's evasion.v1.Error: the strict parser (unknown fields rejected)
// reads every body back, field included.
TEST(StatusMapping, ErrorBodyIsAnErrorMessageOfTheSchemaWithTheField) {
  v1::Error error;
  ASSERT_TRUE(
      api::ParseJson(ErrorBody(InvalidFieldError("u_max", "u_max must be < 1 (got 1.2)")), &error)
          .ok());
  EXPECT_EQ(error.code(), "INVALID_ARGUMENT");
  EXPECT_EQ(error.message(), "u_max must be < 1 (got 1.2)");
  EXPECT_EQ(error.field(), "u_max");
  ASSERT_TRUE(api::ParseJson(ErrorBody(absl::DeadlineExceededError("late")), &error).ok());
  EXPECT_EQ(error.code(), "DEADLINE_EXCEEDED");
  EXPECT_EQ(error.field(), "");
}

TEST(StatusMapping, FieldErrorsCarryBadRequestDetails) {
  const grpc::Status s = ToGrpcStatus(InvalidFieldError("u_max", "u_max must be < 1 (got 1.2)"));
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(), "u_max must be < 1 (got 1.2)");
  google::rpc::Status details;
  ASSERT_TRUE(grpc::ExtractErrorDetails(s, &details).ok());
  EXPECT_EQ(details.code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  ASSERT_EQ(details.details_size(), 1);
  google::rpc::BadRequest bad;
  ASSERT_TRUE(details.details(0).UnpackTo(&bad));
  ASSERT_EQ(bad.field_violations_size(), 1);
  EXPECT_EQ(bad.field_violations(0).field(), "u_max");
  EXPECT_EQ(bad.field_violations(0).description(), "u_max must be < 1 (got 1.2)");
}

// The field comes from the payload only: a message that merely starts with a field name
// carries no details, and any code with a field does.
TEST(StatusMapping, OnlyErrorsCarryingAFieldHaveDetails) {
  EXPECT_TRUE(ToGrpcStatus(absl::DeadlineExceededError("deadline of 5 ms exceeded"))
                  .error_details()
                  .empty());
  EXPECT_TRUE(ToGrpcStatus(absl::InvalidArgumentError("u_max must be < 1 (got 1.2)"))
                  .error_details()
                  .empty());
  EXPECT_FALSE(ToGrpcStatus(FieldError(absl::StatusCode::kOutOfRange, "evaders[3]",
                                       "total_time exceeds the range of double at evader 3"))
                   .error_details()
                   .empty());
}

}  // namespace
}  // namespace evasion::server
