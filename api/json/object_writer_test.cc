// SPDX-License-Identifier: Apache-2.0
// The small writer: the three styles, escaping (RFC 8259), numbers and non-finite values.
#include "api/json/object_writer.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace evasion::api {
namespace {

TEST(JsonObject, WritesTheThreeStyles) {
  const auto fill = [](JsonObject::Style style) {
    return JsonObject(style).Add("code", "X").Add("n", int64_t{-3}).Add("ok", true).Finish();
  };
  EXPECT_EQ(fill(JsonObject::Style::kSpaced), R"({"code": "X", "n": -3, "ok": true})");
  EXPECT_EQ(fill(JsonObject::Style::kCompact), R"({"code":"X","n":-3,"ok":true})");
  EXPECT_EQ(fill(JsonObject::Style::kPretty),
            "{\n  \"code\": \"X\",\n  \"n\": -3,\n  \"ok\": true\n}");
  EXPECT_EQ(JsonObject().Finish(), "{}");
  EXPECT_EQ(JsonObject(JsonObject::Style::kPretty).Finish(), "{}");
}

TEST(JsonObject, PrintsNumbersAndNonFiniteValuesAsNull) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(JsonObject(JsonObject::Style::kCompact)
                .AddFixed("a", 1.23456, 2)
                .AddFixed("b", inf, 2)
                .AddDouble("c", 0.1)
                .AddDouble("d", 0.1, 3)
                .AddDouble("e", std::numeric_limits<double>::quiet_NaN())
                .AddIntegers("f", std::vector<int>{1, -2, 3})
                .AddIntegers("g", std::vector<uint64_t>{})
                .Finish(),
            R"({"a":1.23,"b":null,"c":0.10000000000000001,"d":0.1,"e":null,"f":[1,-2,3],"g":[]})");
  EXPECT_EQ(JsonObject().Add("min", std::numeric_limits<int64_t>::min()).Finish(),
            R"({"min": -9223372036854775808})");
}

TEST(JsonQuote, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(JsonQuote(""), R"("")");
  EXPECT_EQ(JsonQuote("plain text"), R"("plain text")");
  EXPECT_EQ(JsonQuote("a\"b\\c"), R"("a\"b\\c")");
  EXPECT_EQ(JsonQuote("\n\r\t"), R"("\n\r\t")");
  EXPECT_EQ(JsonQuote(std::string("\x01\x1f\0", 3)), R"("\u0001\u001f\u0000")");
  // Bytes from 0x20 up, UTF-8 included, pass through.
  EXPECT_EQ(JsonQuote("\x7f \xc3\xa9"), "\"\x7f \xc3\xa9\"");
  EXPECT_EQ(JsonObject().Add("k\"ey", "v\nal").Finish(), R"({"k\"ey": "v\nal"})");
}

}  // namespace
}  // namespace evasion::api
