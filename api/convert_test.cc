// SPDX-License-Identifier: Apache-2.0
// The enum conversions of api/convert.h: every value of each enum converts, and back to
// itself (UNSPECIFIED to the value it stands for); a number outside the enum is refused
// naming the field and the range.
#include "api/convert.h"

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;

// One row of an enum's conversions: the proto value, the domain value it converts to,
// and the proto value that domain value converts back to.
template <class Domain>
struct Row {
  int proto;
  Domain domain;
  int back;
};

// Checks `rows` and that the enum has no other value, then the refusal of `bad`.
template <class Domain, class From, class To, std::size_t N>
void ExpectConversions(From from, To to, const Row<Domain> (&rows)[N], int max, int bad,
                       const std::string& refusal) {
  ASSERT_EQ(static_cast<int>(N), max + 1);
  for (const Row<Domain>& row : rows) {
    absl::StatusOr<Domain> d = from(row.proto);
    ASSERT_TRUE(d.ok()) << row.proto << ": " << d.status();
    EXPECT_EQ(*d, row.domain) << row.proto;
    EXPECT_EQ(static_cast<int>(to(row.domain)), row.back) << row.proto;
  }
  EXPECT_THAT(from(bad), StatusIs(absl::StatusCode::kInvalidArgument, refusal));
}

TEST(Convert, AlgorithmUnspecifiedIsExact) {
  const Row<Algorithm> rows[] = {
      {v1::ALGORITHM_UNSPECIFIED, Algorithm::kExact, v1::ALGORITHM_EXACT},
      {v1::ALGORITHM_EXACT, Algorithm::kExact, v1::ALGORITHM_EXACT},
      {v1::ALGORITHM_SEQ_GREC, Algorithm::kSeqGreC, v1::ALGORITHM_SEQ_GREC},
      {v1::ALGORITHM_GREEDY, Algorithm::kGreedy, v1::ALGORITHM_GREEDY},
      {v1::ALGORITHM_RANDOM_SAMPLING, Algorithm::kRandomSampling, v1::ALGORITHM_RANDOM_SAMPLING},
      {v1::ALGORITHM_EXHAUSTIVE, Algorithm::kExhaustive, v1::ALGORITHM_EXHAUSTIVE},
  };
  ExpectConversions(
      [](int v) { return AlgorithmFromProto(v); }, &AlgorithmToProto, rows, v1::Algorithm_MAX, 6,
      "algorithm must be one of ALGORITHM_UNSPECIFIED..ALGORITHM_EXHAUSTIVE (0..5, got 6)");
  EXPECT_THAT(AlgorithmFromProto(-2, "items[2].algorithm"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "items[2].algorithm must be one of ALGORITHM_UNSPECIFIED..ALGORITHM_"
                       "EXHAUSTIVE (0..5, got -2)"));
}

TEST(Convert, PursuitUnspecifiedIsManhattan) {
  const Row<Pursuit> rows[] = {
      {v1::PURSUIT_UNSPECIFIED, Pursuit::kManhattan, v1::PURSUIT_MANHATTAN},
      {v1::PURSUIT_MANHATTAN, Pursuit::kManhattan, v1::PURSUIT_MANHATTAN},
      {v1::PURSUIT_EUCLIDEAN, Pursuit::kEuclidean, v1::PURSUIT_EUCLIDEAN},
  };
  ExpectConversions([](int v) { return PursuitFromProto(v); }, &PursuitToProto, rows,
                    v1::Pursuit_MAX, 3,
                    "pursuit must be one of PURSUIT_UNSPECIFIED..PURSUIT_EUCLIDEAN (0..2, got 3)");
}

TEST(Convert, PlanMethodUnspecifiedIsAuto) {
  const Row<PlanMethod> rows[] = {
      {v1::PLAN_METHOD_UNSPECIFIED, PlanMethod::kAuto, v1::PLAN_METHOD_UNSPECIFIED},
      {v1::PLAN_METHOD_EXACT, PlanMethod::kExact, v1::PLAN_METHOD_EXACT},
      {v1::PLAN_METHOD_HEURISTIC, PlanMethod::kHeuristic, v1::PLAN_METHOD_HEURISTIC},
  };
  ExpectConversions(
      [](int v) { return PlanMethodFromProto(v); }, &PlanMethodToProto, rows, v1::PlanMethod_MAX,
      -1, "method must be one of PLAN_METHOD_UNSPECIFIED..PLAN_METHOD_HEURISTIC (0..2, got -1)");
}

}  // namespace
}  // namespace evasion::api
