// SPDX-License-Identifier: Apache-2.0
// The batch framing: explicit cases, and seeded random arrays whose elements the
// generator knows (split back exactly), with every proper prefix refused.
#include "api/batch_json.h"

#include <random>
#include <string>
#include <vector>

#include "api/test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

std::vector<std::string> Texts(const absl::StatusOr<std::vector<BatchItemText>>& items) {
  std::vector<std::string> out;
  if (!items.ok()) return {"<" + items.status().ToString() + ">"};
  for (const BatchItemText& t : *items) out.emplace_back(t.text);
  return out;
}

TEST(SplitJsonArray, FindsTheElementsAndTheirLines) {
  const auto items = SplitJsonArray(
      " [ {\"a\": [1, {\"b\": \"]}\"}]},\n{},\n\n 3 , \"x,\\\"y\" ]\n", 10, "--batch-max-items");
  ASSERT_TRUE(items.ok()) << items.status();
  EXPECT_EQ(Texts(items),
            (std::vector<std::string>{"{\"a\": [1, {\"b\": \"]}\"}]}", "{}", "3", "\"x,\\\"y\""}));
  EXPECT_EQ((*items)[0].line, 1);
  EXPECT_EQ((*items)[1].line, 2);
  EXPECT_EQ((*items)[2].line, 4);
  EXPECT_TRUE(SplitJsonArray("[]", 1, "--f")->empty());
  EXPECT_TRUE(SplitJsonArray(" [ \n ] ", 1, "--f")->empty());
}

TEST(SplitJsonArray, RefusesBadFramingWithTheOffset) {
  for (const char* bad : {"", "{}", "[", "[{}", "[{},]", "[,{}]", "[{} {}]", "[{}] x", "[{]}",
                          "[{\"a\": \"b}]", "[{\"a\": \"b\nc\"}]", "[}]", "[{}}]"}) {
    EXPECT_THAT(SplitJsonArray(bad, 10, "--f"),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("at byte ")))
        << bad;
  }
  EXPECT_THAT(
      SplitJsonArray("[{}, {}]  x", 10, "--f"),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("text after the array at byte 10")));
  std::string deep(65, '[');
  EXPECT_THAT(SplitJsonArray("[" + deep + std::string(65, ']') + "]", 10, "--f"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("deeper than 64")));
}

TEST(SplitJsonArray, StopsAtTheCountLimitNamingTheFlag) {
  EXPECT_EQ(SplitJsonArray("[1,2,3]", 3, "--batch-max-items")->size(), 3u);
  // Over the limit is found before the rest is scanned: the bad tail is never reached.
  EXPECT_THAT(SplitJsonArray("[1,2,3,4, junk", 3, "--batch-max-items"),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("at most 3 items (--batch-max-items)")));
}

TEST(SplitJsonLines, SkipsBlankLinesAndNumbersTheRest) {
  const auto items = SplitJsonLines("{\"a\":1}\r\n\n  \n {\"b\":2} \n{}", 5, "--f");
  ASSERT_TRUE(items.ok());
  EXPECT_EQ(Texts(items), (std::vector<std::string>{"{\"a\":1}", "{\"b\":2}", "{}"}));
  EXPECT_EQ((*items)[1].line, 4);
  EXPECT_EQ((*items)[2].line, 5);
  EXPECT_TRUE(SplitJsonLines("\n\n", 1, "--f")->empty());
  EXPECT_THAT(SplitJsonLines("{}\n{}\n{}\n", 2, "--batch-max-items"),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("--batch-max-items")));
}

// A random JSON value with strings holding the delimiters and escapes.
std::string RandomValue(std::mt19937_64& rng, int depth) {
  const int kind = static_cast<int>(rng() % (depth < 4 ? 6 : 4));
  static const char* kStrings[] = {"\"\"", "\"]\"", "\"},{\"", "\"a\\\"b\"", "\"\\\\\"", "\"[[\""};
  static const char* kTokens[] = {"0", "-1.5e3", "true", "false", "null", "12345678901234567890"};
  switch (kind) {
    case 0:
    case 1:
      return kStrings[rng() % 6];
    case 2:
    case 3:
      return kTokens[rng() % 6];
    case 4: {
      std::string s = "[";
      const int n = static_cast<int>(rng() % 4);
      for (int i = 0; i < n; ++i) s += (i ? ", " : "") + RandomValue(rng, depth + 1);
      return s + "]";
    }
    default: {
      std::string s = "{";
      const int n = static_cast<int>(rng() % 4);
      for (int i = 0; i < n; ++i) {
        s += (i ? ",\n" : "") + std::string(kStrings[rng() % 6]) + ": " +
             RandomValue(rng, depth + 1);
      }
      return s + "}";
    }
  }
}

TEST(SplitJsonArray, SeededRandomArraysSplitBackExactlyAndEveryPrefixIsRefused) {
  std::mt19937_64 rng(20261221);
  static const char* kSpace[] = {"", " ", "\n", "\r\n\t"};
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::string> elements(rng() % 6);
    std::string body = std::string(kSpace[rng() % 4]) + "[";
    for (std::size_t i = 0; i < elements.size(); ++i) {
      elements[i] = RandomValue(rng, 0);
      body += (i ? "," : "") + std::string(kSpace[rng() % 4]) + elements[i] + kSpace[rng() % 4];
    }
    body += "]" + std::string(kSpace[rng() % 4]);
    EXPECT_EQ(Texts(SplitJsonArray(body, 100, "--f")), elements) << body;
    std::size_t end = body.size();
    while (end > 0 && (body[end - 1] == ' ' || body[end - 1] == '\n' || body[end - 1] == '\r' ||
                       body[end - 1] == '\t')) {
      --end;
    }
    for (std::size_t cut = 0; cut + 1 <= end - 1; cut += 1 + rng() % 3) {
      EXPECT_FALSE(SplitJsonArray(body.substr(0, cut), 100, "--f").ok())
          << "prefix " << cut << " of " << body;
    }
  }
}

}  // namespace
}  // namespace evasion::api
