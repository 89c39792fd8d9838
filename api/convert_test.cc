// SPDX-License-Identifier: Apache-2.0
// The enum conversions of api/convert.h, against the proto's own list of values: every
// value converts and back to itself (UNSPECIFIED to the value it stands for), every number
// outside the enum is refused naming the field and the range.
#include "api/convert.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;

TEST(Convert, AlgorithmRoundTripsAndUnspecifiedIsExact) {
  for (int v = v1::Algorithm_MIN; v <= v1::Algorithm_MAX; ++v) {
    absl::StatusOr<Algorithm> a = AlgorithmFromProto(v);
    ASSERT_TRUE(a.ok()) << v << ": " << a.status();
    EXPECT_EQ(static_cast<int>(AlgorithmToProto(*a)), v == 0 ? int{v1::ALGORITHM_EXACT} : v);
  }
  EXPECT_EQ(*AlgorithmFromProto(v1::ALGORITHM_UNSPECIFIED), Algorithm::kExact);
  EXPECT_EQ(*AlgorithmFromProto(v1::ALGORITHM_SEQ_GREC), Algorithm::kSeqGreC);
  EXPECT_EQ(*AlgorithmFromProto(v1::ALGORITHM_GREEDY), Algorithm::kGreedy);
  EXPECT_EQ(*AlgorithmFromProto(v1::ALGORITHM_RANDOM_SAMPLING), Algorithm::kRandomSampling);
  EXPECT_EQ(*AlgorithmFromProto(v1::ALGORITHM_EXHAUSTIVE), Algorithm::kExhaustive);
  EXPECT_THAT(AlgorithmFromProto(6, "items[2].algorithm"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "items[2].algorithm must be one of ALGORITHM_UNSPECIFIED..ALGORITHM_"
                       "EXHAUSTIVE (0..5, got 6)"));
}

TEST(Convert, PursuitRoundTripsAndUnspecifiedIsManhattan) {
  EXPECT_EQ(*PursuitFromProto(v1::PURSUIT_UNSPECIFIED), Pursuit::kManhattan);
  EXPECT_EQ(*PursuitFromProto(v1::PURSUIT_MANHATTAN), Pursuit::kManhattan);
  EXPECT_EQ(*PursuitFromProto(v1::PURSUIT_EUCLIDEAN), Pursuit::kEuclidean);
  EXPECT_EQ(PursuitToProto(Pursuit::kManhattan), v1::PURSUIT_MANHATTAN);
  EXPECT_EQ(PursuitToProto(Pursuit::kEuclidean), v1::PURSUIT_EUCLIDEAN);
  EXPECT_THAT(PursuitFromProto(3),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "pursuit must be one of PURSUIT_UNSPECIFIED..PURSUIT_EUCLIDEAN (0..2, got 3)"));
}

TEST(Convert, PlanMethodRoundTripsAndUnspecifiedIsAuto) {
  EXPECT_EQ(*PlanMethodFromProto(v1::PLAN_METHOD_UNSPECIFIED), PlanMethod::kAuto);
  EXPECT_EQ(*PlanMethodFromProto(v1::PLAN_METHOD_EXACT), PlanMethod::kExact);
  EXPECT_EQ(*PlanMethodFromProto(v1::PLAN_METHOD_HEURISTIC), PlanMethod::kHeuristic);
  EXPECT_EQ(PlanMethodToProto(PlanMethod::kAuto), v1::PLAN_METHOD_UNSPECIFIED);
  EXPECT_EQ(PlanMethodToProto(PlanMethod::kExact), v1::PLAN_METHOD_EXACT);
  EXPECT_EQ(PlanMethodToProto(PlanMethod::kHeuristic), v1::PLAN_METHOD_HEURISTIC);
  EXPECT_THAT(PlanMethodFromProto(-1),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "method must be one of PLAN_METHOD_UNSPECIFIED..PLAN_METHOD_HEURISTIC "
                       "(0..2, got -1)"));
}

}  // namespace
}  // namespace evasion::api
