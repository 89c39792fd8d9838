// SPDX-License-Identifier: Apache-2.0
// The range checks: both sides of every boundary, NaN and infinities, integers of mixed
// signedness, the message text and the field each error carries, and the early return.
#include "evasion/checks.h"

#include <cstdint>
#include <limits>
#include <string>

#include "absl/status/statusor.h"
#include "evasion/field_error.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::evasion::testing::StatusIs;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The message of `s` after checking that it is InvalidArgument carrying `field`.
std::string Message(const absl::Status& s, const std::string& field) {
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_EQ(ErrorField(s), field) << s;
  return std::string(s.message());
}

TEST(RequireAtLeast, AcceptsTheBoundAndAboveAndNamesTheField) {
  EXPECT_TRUE(RequireAtLeast("n", 2, 2).ok());
  EXPECT_TRUE(RequireAtLeast("n", 3, 2).ok());
  EXPECT_EQ(Message(RequireAtLeast("n", 1, 2), "n"), "n must be >= 2 (got 1)");
  EXPECT_TRUE(RequireAtLeast("x", 0.5, 0.5).ok());
  EXPECT_TRUE(RequireAtLeast("x", kInf, 0.5).ok());
  EXPECT_EQ(Message(RequireAtLeast("x", std::nextafter(0.5, 0.0), 0.5), "x"),
            "x must be >= 0.5 (got 0.5)");  // six significant digits, as absl::StrCat
  EXPECT_EQ(Message(RequireAtLeast("x", kNaN, 0.5), "x"), "x must be >= 0.5 (got nan)");
  EXPECT_EQ(Message(RequireAtLeast("x", -kInf, 0.5), "x"), "x must be >= 0.5 (got -inf)");
  EXPECT_EQ(Message(RequireAtLeast("bytes", uint64_t{1023}, 1024), "bytes"),
            "bytes must be >= 1024 (got 1023)");
  EXPECT_EQ(Message(RequireAtLeast("mem", uint64_t{5}, uint64_t{1} << 20, "1 MiB"), "mem"),
            "mem must be >= 1 MiB (got 5)");
  EXPECT_TRUE(RequireAtLeast("mem", uint64_t{1} << 20, uint64_t{1} << 20, "1 MiB").ok());
}

TEST(RequireAtLeast, ComparesSignedAndUnsignedIntegersByValue) {
  // -1 converted to unsigned would pass; compared by value it does not.
  EXPECT_EQ(Message(RequireAtLeast("k", -1, 0u), "k"), "k must be >= 0 (got -1)");
  EXPECT_TRUE(RequireAtLeast("k", std::numeric_limits<uint64_t>::max(), -5).ok());
  EXPECT_EQ(Message(RequireAtLeast("k", uint32_t{0}, 1), "k"), "k must be >= 1 (got 0)");
}

TEST(RequireGreater, ExcludesTheBound) {
  EXPECT_TRUE(RequireGreater("u_min", 1e-300, 0).ok());
  EXPECT_EQ(Message(RequireGreater("u_min", 0.0, 0), "u_min"), "u_min must be > 0 (got 0)");
  EXPECT_EQ(Message(RequireGreater("u_min", -0.0, 0), "u_min"), "u_min must be > 0 (got -0)");
  EXPECT_EQ(Message(RequireGreater("u_min", kNaN, 0), "u_min"), "u_min must be > 0 (got nan)");
  EXPECT_TRUE(RequireGreater("u_min", kInf, 0).ok());
  EXPECT_EQ(Message(RequireGreater("n", 7, 7), "n"), "n must be > 7 (got 7)");
}

TEST(RequireAtMostAndLess, IncludeAndExcludeTheBound) {
  EXPECT_TRUE(RequireAtMost("p", 100, 100).ok());
  EXPECT_EQ(Message(RequireAtMost("p", 101, 100), "p"), "p must be <= 100 (got 101)");
  EXPECT_EQ(Message(RequireAtMost("p", kNaN, 1.0), "p"), "p must be <= 1 (got nan)");
  EXPECT_TRUE(RequireAtMost("p", -1, 5u).ok());  // by value, not as unsigned
  EXPECT_EQ(Message(RequireAtMost("p", 6u, 5), "p"), "p must be <= 5 (got 6)");
  EXPECT_TRUE(RequireLess("u_max", 0.999, 1).ok());
  EXPECT_EQ(Message(RequireLess("u_max", 1.0, 1), "u_max"), "u_max must be < 1 (got 1)");
  EXPECT_EQ(Message(RequireLess("u_max", 1.2, 1), "u_max"), "u_max must be < 1 (got 1.2)");
  EXPECT_EQ(Message(RequireLess("u_max", kNaN, 1), "u_max"), "u_max must be < 1 (got nan)");
  EXPECT_EQ(Message(RequireLess("u_max", kInf, 1), "u_max"), "u_max must be < 1 (got inf)");
  EXPECT_TRUE(RequireLess("u_max", -kInf, 1).ok());
}

TEST(RequireInRange, IsClosedOnBothEnds) {
  EXPECT_TRUE(RequireInRange("n", 1, 1, 40).ok());
  EXPECT_TRUE(RequireInRange("n", 40, 1, 40).ok());
  EXPECT_EQ(Message(RequireInRange("n", 0, 1, 40), "n"), "n must be in [1, 40] (got 0)");
  EXPECT_EQ(Message(RequireInRange("n", 41, 1, 40), "n"), "n must be in [1, 40] (got 41)");
  EXPECT_EQ(Message(RequireInRange("x", kNaN, 0.0, 1.0), "x"), "x must be in [0, 1] (got nan)");
  EXPECT_EQ(Message(RequireInRange("f", uint64_t{0}, uint64_t{1}, uint64_t{0xfffffff0u},
                                   "[1, 2^32 - 16]"),
                    "f"),
            "f must be in [1, 2^32 - 16] (got 0)");
  EXPECT_EQ(Message(RequireInRange("s[2]", 0.9, 0.2, 0.8, "[u_min, u_max] = [0.2, 0.8]"), "s[2]"),
            "s[2] must be in [u_min, u_max] = [0.2, 0.8] (got 0.9)");
}

TEST(RequireInOpenRange, ExcludesBothEnds) {
  EXPECT_TRUE(RequireInOpenRange("delta", 0.5, 0, 1).ok());
  EXPECT_TRUE(RequireInOpenRange("delta", std::nextafter(1.0, 0.0), 0, 1).ok());
  EXPECT_EQ(Message(RequireInOpenRange("delta", 0.0, 0, 1), "delta"),
            "delta must be in (0, 1) (got 0)");
  EXPECT_EQ(Message(RequireInOpenRange("delta", 1.0, 0, 1), "delta"),
            "delta must be in (0, 1) (got 1)");
  EXPECT_EQ(Message(RequireInOpenRange("delta", kNaN, 0, 1), "delta"),
            "delta must be in (0, 1) (got nan)");
}

TEST(RequireFinite, RejectsNaNAndBothInfinities) {
  EXPECT_TRUE(RequireFinite("x", 0.0).ok());
  EXPECT_TRUE(RequireFinite("x", std::numeric_limits<double>::max()).ok());
  EXPECT_TRUE(RequireFinite("x", std::numeric_limits<double>::denorm_min()).ok());
  EXPECT_EQ(Message(RequireFinite("evaders[3].x", kNaN), "evaders[3].x"),
            "evaders[3].x must be finite (got nan)");
  EXPECT_EQ(Message(RequireFinite("x", kInf), "x"), "x must be finite (got inf)");
  EXPECT_EQ(Message(RequireFinite("x", -kInf), "x"), "x must be finite (got -inf)");
  EXPECT_EQ(Message(RequireFiniteAndGreater("area", 0.0, 0), "area"),
            "area must be finite and > 0 (got 0)");
  EXPECT_EQ(Message(RequireFiniteAndGreater("area", kInf, 0), "area"),
            "area must be finite and > 0 (got inf)");
  EXPECT_EQ(Message(RequireFiniteAndGreater("area", kNaN, 0), "area"),
            "area must be finite and > 0 (got nan)");
  EXPECT_TRUE(RequireFiniteAndGreater("area", 1e-300, 0).ok());
}

absl::Status FirstFailure(int* reached, double a, double b) {
  EVASION_RETURN_IF_ERROR(RequireFinite("a", a));
  ++*reached;
  EVASION_RETURN_IF_ERROR(RequireFinite("b", b));
  ++*reached;
  return absl::OkStatus();
}

absl::StatusOr<int> Doubled(int v) {
  EVASION_RETURN_IF_ERROR(RequireAtLeast("v", v, 0));
  return 2 * v;
}

TEST(ReturnIfError, ReturnsTheFirstErrorAndRunsNothingAfterIt) {
  int reached = 0;
  EXPECT_THAT(FirstFailure(&reached, 1.0, kNaN),
              StatusIs(absl::StatusCode::kInvalidArgument, "b must be finite (got nan)"));
  EXPECT_EQ(reached, 1);
  reached = 0;
  EXPECT_EQ(ErrorField(FirstFailure(&reached, kInf, kNaN)), "a");
  EXPECT_EQ(reached, 0);
  reached = 0;
  EXPECT_TRUE(FirstFailure(&reached, 1.0, 2.0).ok());
  EXPECT_EQ(reached, 2);
  EXPECT_EQ(*Doubled(4), 8);
  EXPECT_EQ(Doubled(-1).status().message(), "v must be >= 0 (got -1)");
}

}  // namespace
}  // namespace evasion
