// The one error mapping: absl code -> gRPC code -> HTTP status, names and JSON bodies.
#include "server/status_mapping.h"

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
  const std::string body =
      ErrorBody(absl::InvalidArgumentError("bad \"x\"\nline\\two \x01"));
  EXPECT_EQ(body,
            "{\"code\": \"INVALID_ARGUMENT\", \"message\": \"bad \\\"x\\\"\\nline\\\\two "
            "\\u0001\"}");
  EXPECT_THAT(ErrorBody("NOT_FOUND", "no endpoint"), HasSubstr("\"code\": \"NOT_FOUND\""));
}

TEST(LeadingField, FindsTheRequestFieldAMessageStartsWith) {
  const v1::ComputeStrategyRequest r;
  EXPECT_EQ(LeadingField("u_max must be < 1 (got 1.2)", r), "u_max");
  EXPECT_EQ(LeadingField("evaders[3].y must be finite (got nan)", r), "evaders[3].y");
  EXPECT_EQ(LeadingField("evaders: 30 exceeds the limit of 24", r), "evaders");
  EXPECT_EQ(LeadingField("request body is not valid JSON", r), "");
  EXPECT_EQ(LeadingField("speeds[0] must be in (0, 1)", r), "");  // not a strategy field
  EXPECT_EQ(LeadingField("speeds[0] must be in (0, 1)", v1::InterceptTimeRequest()),
            "speeds[0]");
  EXPECT_EQ(LeadingField("", r), "");
}

TEST(StatusMapping, FieldErrorsCarryBadRequestDetails) {
  const v1::ComputeStrategyRequest r;
  const grpc::Status s =
      ToGrpcStatus(absl::InvalidArgumentError("u_max must be < 1 (got 1.2)"), &r);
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

TEST(StatusMapping, OtherErrorsCarryNoDetails) {
  const v1::ComputeStrategyRequest r;
  EXPECT_TRUE(ToGrpcStatus(absl::DeadlineExceededError("deadline of 5 ms exceeded"), &r)
                  .error_details()
                  .empty());
  EXPECT_TRUE(ToGrpcStatus(absl::InvalidArgumentError("request body is bad"), &r)
                  .error_details()
                  .empty());
  EXPECT_TRUE(ToGrpcStatus(absl::InvalidArgumentError("u_max bad")).error_details().empty());
}

}  // namespace
}  // namespace evasion::server
