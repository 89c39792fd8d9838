// The one error mapping: absl code -> gRPC code -> HTTP status, names and JSON bodies.
#include "server/status_mapping.h"

#include "gmock/gmock.h"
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
  const std::string body =
      ErrorBody(absl::InvalidArgumentError("bad \"x\"\nline\\two \x01"));
  EXPECT_EQ(body,
            "{\"code\": \"INVALID_ARGUMENT\", \"message\": \"bad \\\"x\\\"\\nline\\\\two "
            "\\u0001\"}");
  EXPECT_THAT(ErrorBody("NOT_FOUND", "no endpoint"), HasSubstr("\"code\": \"NOT_FOUND\""));
}

}  // namespace
}  // namespace evasion::server
