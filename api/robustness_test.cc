// SPDX-License-Identifier: Apache-2.0
// Seeded mutation loop over the JSON -> handler path: whatever bytes arrive, parsing and
// the handlers either answer with finite numbers or return a field-naming error of an
// expected code. Nothing crashes, hangs or prints inf/nan. (A cheap, deterministic stand-in
// for a fuzzer; the sanitizer pass in CI runs it under ASan + UBSan.)
#include <cstdio>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/handlers.h"
#include "api/json.h"
#include "api/test_util.h"
#include "evasion/field_error.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

constexpr const char* kSeeds[] = {
    R"({"pursuer":{"x":1,"y":2},"evaders":[{"x":3,"y":4},{"x":-2,"y":1},{"x":0,"y":-5}],
        "u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_EXHAUSTIVE","pursuit":"PURSUIT_EUCLIDEAN"})",
    R"({"pursuer":{"x":0,"y":0},"evaders":[{"x":1,"y":1},{"x":2,"y":-2}],"u_min":0.2,
        "u_max":0.6,"algorithm":"ALGORITHM_RANDOM_SAMPLING","delta":0.3,"seed":"7"})",
    R"({"evaders":[{"x":1,"y":1},{"x":5,"y":5}],"u_min":0.3,"u_max":0.4,
        "algorithm":"ALGORITHM_SEQ_GREC","seq_grec_max_passes":3})",
};

// Replaces, inserts or deletes a few bytes; the alphabet favours JSON's own characters so
// that many mutants still parse and reach the handler.
std::string Mutate(std::string s, std::mt19937_64& rng) {
  static constexpr char kAlphabet[] = "{}[]:,\"0123456789.-+eE aNInfinityxyu_";
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    const char c = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
    switch (rng() % 3) {
      case 0:
        s[at] = c;
        break;
      case 1:
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c);
        break;
      default:
        s.erase(at, 1 + rng() % 3);
        break;
    }
  }
  return s;
}

// Replaces one number of the JSON with an edge value (or the proto3 JSON spellings of
// NaN and infinity), so that the mutant still parses and reaches the handler's checks.
std::string MutateNumber(std::string s, std::mt19937_64& rng) {
  static constexpr const char* kValues[] = {
      "0",     "-0",     "1",         "-1",      "0.999999999",  "1e-300",
      "1e308", "-1e308", "5e-324",    "\"NaN\"", "\"Infinity\"", "\"-Infinity\"",
      "2",     "0.5",    "123456789", "-7.25"};
  std::vector<std::pair<std::size_t, std::size_t>> numbers;  // [begin, end)
  for (std::size_t i = 0; i < s.size();) {
    if ((s[i] == '-' || (s[i] >= '0' && s[i] <= '9')) && i > 0 &&
        (s[i - 1] == ':' || s[i - 1] == '[' || s[i - 1] == ',' || s[i - 1] == ' ')) {
      std::size_t j = i + 1;
      while (j < s.size() &&
             std::string_view("0123456789.eE+-").find(s[j]) != std::string_view::npos)
        ++j;
      numbers.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  if (numbers.empty()) return s;
  const auto [b, e] = numbers[rng() % numbers.size()];
  return s.replace(b, e - b, kValues[rng() % (sizeof(kValues) / sizeof(kValues[0]))]);
}

using testing::CheckAllFinite;

// A field error: one of the expected codes, and a field (as structure) whose first
// segment is a field of `request`'s type and which the message mentions.
::testing::AssertionResult IsFieldError(const absl::Status& status,
                                        const google::protobuf::Message& request) {
  const absl::StatusCode code = status.code();
  if (code != absl::StatusCode::kInvalidArgument && code != absl::StatusCode::kOutOfRange &&
      code != absl::StatusCode::kResourceExhausted) {
    return ::testing::AssertionFailure() << "unexpected code: " << status;
  }
  const std::string field = ErrorField(status);
  const std::string top = field.substr(0, field.find_first_of(".["));
  if (top.empty() || request.GetDescriptor()->FindFieldByName(top) == nullptr) {
    return ::testing::AssertionFailure() << "no request field '" << field << "': " << status;
  }
  if (status.message().find(field) == absl::string_view::npos) {
    return ::testing::AssertionFailure() << "message does not name '" << field << "': " << status;
  }
  return ::testing::AssertionSuccess();
}

TEST(Robustness, MutatedStrategyRequestsGiveAnAnswerOrAFieldError) {
  std::mt19937_64 rng(2026);
  Limits limits;
  limits.max_evaders = 50;
  int parsed = 0, answered = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string body = kSeeds[trial % 3];
    body = trial % 2 ? MutateNumber(MutateNumber(body, rng), rng) : Mutate(body, rng);
    v1::ComputeStrategyRequest request;
    const absl::Status parse = ParseJson(body, &request);
    if (!parse.ok()) {
      ASSERT_EQ(parse.code(), absl::StatusCode::kInvalidArgument) << body;
      ASSERT_THAT(std::string(parse.message()),
                  ::testing::StartsWith("request body is not valid JSON"));
      continue;
    }
    ++parsed;
    absl::StatusOr<v1::ComputeStrategyResponse> r = ComputeStrategy(request, limits);
    if (!r.ok()) {
      ASSERT_TRUE(IsFieldError(r.status(), request)) << body;
      continue;
    }
    ++answered;
    ASSERT_TRUE(CheckAllFinite(*r).ok()) << body;
    ASSERT_EQ(r->speeds_size(), request.evaders_size());
    const std::string out = ToJson(*r);
    ASSERT_THAT(out, ::testing::Not(::testing::HasSubstr("inf"))) << body;
    ASSERT_THAT(out, ::testing::Not(::testing::HasSubstr("nan"))) << body;
  }
  std::printf("[ counts ] 20000 mutants: %d parsed, %d answered\n", parsed, answered);
  // The loop must exercise both the parser's rejections and the handlers.
  EXPECT_GT(parsed, 8000);
  EXPECT_GT(answered, 3000);
}

TEST(Robustness, MutatedInterceptTimeRequestsGiveAnAnswerOrAFieldError) {
  std::mt19937_64 rng(2027);
  const std::string seed =
      R"({"pursuer":{"x":0,"y":0},"evaders":[{"x":3,"y":4},{"x":-1,"y":2}],"speeds":[0.5,0.25],
          "pursuit":"PURSUIT_MANHATTAN","u_min":0.1,"u_max":0.6})";
  int answered = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const std::string body =
        trial % 2 ? MutateNumber(MutateNumber(seed, rng), rng) : Mutate(seed, rng);
    v1::InterceptTimeRequest request;
    if (!ParseJson(body, &request).ok()) continue;
    absl::StatusOr<v1::InterceptTimeResponse> r = InterceptTime(request, Limits{});
    if (!r.ok()) {
      ASSERT_TRUE(IsFieldError(r.status(), request)) << body;
      continue;
    }
    ++answered;
    ASSERT_TRUE(CheckAllFinite(*r).ok()) << body;
    ASSERT_EQ(r->intercepts_size(), request.evaders_size());
  }
  EXPECT_GT(answered, 1000);
}

}  // namespace
}  // namespace evasion::api
