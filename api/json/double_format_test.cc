// SPDX-License-Identifier: Apache-2.0
// The double formatting on its own: AppendDouble against printf and strtod (the oracle of
// protobuf 3.21's SimpleDtoa) on seeded doubles of every kind, and AppendDoubleExactly,
// the 128-bit integer method, on its whole range and at its edges.
#include "api/json/double_format.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "api/json/json_test_util.h"
#include "gtest/gtest.h"

namespace evasion::api::json_internal {
namespace {

using ::evasion::api::testing::DoublesOfEveryKind;

// protobuf 3.21's SimpleDtoa, which its JSON printer uses for doubles, written out with
// printf and strtod: the oracle for the printer's own double formatting.
std::string SimpleDtoaByPrintf(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// AppendDouble's text of `v`, or "(false)".
std::string Formatted(double v) {
  std::string out = "[";  // appends, never replaces
  if (!AppendDouble(&out, v)) return "(false)";
  return out.substr(1);
}

TEST(AppendDouble, PrintsAsProtobufsSimpleDtoa) {
  int checked = 0;
  for (double v : DoublesOfEveryKind(200'000, 20261214)) {
    ASSERT_EQ(Formatted(v), SimpleDtoaByPrintf(v)) << "bits: " << std::hexfloat << v;
    ASSERT_EQ(Formatted(-v), SimpleDtoaByPrintf(-v)) << "bits: " << std::hexfloat << -v;
    ++checked;
  }
  EXPECT_EQ(checked, 200'005);
}

TEST(AppendDouble, NonFiniteValuesAreLeftToTheCaller) {
  for (double v :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN()}) {
    std::string out = "x";
    EXPECT_FALSE(AppendDouble(&out, v));
    EXPECT_EQ(out, "x");
  }
  EXPECT_EQ(Formatted(0.0), "0");
  EXPECT_EQ(Formatted(-0.0), "-0");
}

// The doubles the printer formats in 128-bit integers (10^-11 <= |v| < 2^127), the
// 16-digit ones (shortest form) counted apart, and the neighbours of that range, against
// printf; the integer method itself answers inside the range and declines outside it.
TEST(AppendDoubleExactly, PrintsAsPrintfOnItsRangeAndDeclinesOutside) {
  std::mt19937_64 rng(16);
  int sixteen = 0;
  for (int i = 0; i < 300'000; ++i) {
    // A random mantissa at a binary exponent from 2^-40 (~1e-12) to 2^130.
    const double v = std::ldexp(1.0 + static_cast<double>(rng() >> 12) * 0x1.0p-52,
                                static_cast<int>(rng() % 171) - 40);
    ASSERT_EQ(Formatted(v), SimpleDtoaByPrintf(v)) << std::hexfloat << v;
    ASSERT_EQ(Formatted(-v), SimpleDtoaByPrintf(-v)) << std::hexfloat << -v;
    std::string exact;
    if (v >= 1e-11 && v < 0x1p127 && AppendDoubleExactly(&exact, v)) {
      ASSERT_EQ(exact, SimpleDtoaByPrintf(v)) << std::hexfloat << v;
    }
    char shortest[40];
    *std::to_chars(shortest, shortest + sizeof(shortest), v, std::chars_format::scientific).ptr = 0;
    if (std::strchr(shortest, 'e') - shortest == 17) ++sixteen;  // d.ddddddddddddddd
  }
  // About a third of random doubles have 16 shortest digits.
  EXPECT_GT(sixteen, 50'000);
  for (double edge : {1e-11, 1e-12, 1e-10, 0x1p127, 0x1p126, 1e38, 1e17, 1e16}) {
    double v = edge;
    for (int step = 0; step < 2000; ++step) {
      v = std::nextafter(v, step < 1000 ? 0.0 : 1e300);
      if (step == 1000) v = edge;
      ASSERT_EQ(Formatted(v), SimpleDtoaByPrintf(v)) << std::hexfloat << v;
    }
  }
  // Inside the range the integer method answers, outside it declines and appends nothing.
  int answered = 0;
  for (double v : {1.0, 0.1, 1e-10, 123456.789, 1e38, 0x1p126, -2.5}) {
    std::string out;
    ASSERT_TRUE(AppendDoubleExactly(&out, v)) << v;
    EXPECT_EQ(out, SimpleDtoaByPrintf(v));
    ++answered;
  }
  EXPECT_EQ(answered, 7);
  for (double v : {0.0, 1e-13, 0x1p128, 1e300, std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::infinity()}) {
    std::string out;
    EXPECT_FALSE(AppendDoubleExactly(&out, v)) << v;
    EXPECT_TRUE(out.empty());
  }
}

}  // namespace
}  // namespace evasion::api::json_internal
