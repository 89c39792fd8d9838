// SPDX-License-Identifier: Apache-2.0
// Shortened() and the JSON reader's messages: echoed input is cut to a short prefix.
#include "api/shorten.h"

#include <string>

#include "api/json.h"
#include "api/test_util.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(Shortened, KeepsShortTextWhole) {
  EXPECT_EQ(Shortened(""), "");
  EXPECT_EQ(Shortened(std::string(kEchoBytes, 'k')), std::string(kEchoBytes, 'k'));
}

TEST(Shortened, CutsLongTextToAPrefixAndItsSize) {
  EXPECT_EQ(Shortened(std::string(kEchoBytes + 1, 'k')),
            std::string(kEchoBytes, 'k') + "... (65 bytes)");
  EXPECT_EQ(Shortened(std::string(1 << 22, 'x')),
            std::string(kEchoBytes, 'x') + "... (4194304 bytes)");
}

TEST(Shortened, NeverSplitsAUtf8Character) {
  // 63 ASCII bytes, then a 2-byte character across the cut: it goes whole.
  const std::string text = std::string(kEchoBytes - 1, 'a') + "\xc3\xa9" + "tail";
  EXPECT_EQ(Shortened(text), std::string(kEchoBytes - 1, 'a') + "... (69 bytes)");
}

TEST(ParseJson, EchoesAHugeUnknownKeyOnlyAsAPrefix) {
  v1::ComputeStrategyRequest r;
  const std::string key(4 << 20, 'q');
  const absl::Status s = ParseJson("{\"" + key + "\": 1}", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr(std::string(kEchoBytes, 'q') +
                                    "... (4194304 bytes): Cannot find field.")));
  EXPECT_LT(s.message().size(), 256u);
}

TEST(ParseJson, EchoesAHugeStringValueOnlyAsAPrefix) {
  v1::ComputeStrategyRequest r;
  const absl::Status s = ParseJson("{\"u_max\": \"" + std::string(1 << 20, '9') + "x\"}", &r);
  EXPECT_THAT(
      s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(u_max): invalid value \"999")));
  EXPECT_THAT(std::string(s.message()), HasSubstr("... (1048577 bytes)\""));
  EXPECT_LT(s.message().size(), 256u);
}

TEST(ParseJson, EchoesAShortDuplicateKeyWhole) {
  v1::ComputeStrategyRequest r;
  const absl::Status s = ParseJson(R"({"u_max": 0.5, "u_max": 0.5})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("duplicate key 'u_max'")));
  EXPECT_THAT(std::string(s.message()), Not(HasSubstr("bytes)")));
}

}  // namespace
}  // namespace evasion::api
