// SPDX-License-Identifier: Apache-2.0
// The reader (through ParseJson): strict RFC 8259, unknown fields, malformed input,
// NaN/Infinity, the proto3 mapping's number and enum forms, error paths, and agreement
// with protobuf's own parser on everything it accepts.

#include <cmath>
#include <random>
#include <string>

#include "api/handlers.h"
#include "api/json.h"
#include "api/json/json_test_util.h"
#include "api/test_util.h"
#include "evasion/field_error.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::api::testing::AwkwardDouble;
using ::evasion::api::testing::PositiveZeros;
using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(ParseJson, ReadsAFullRequest) {
  v1::ComputeStrategyRequest r;
  ASSERT_TRUE(ParseJson(R"({"pursuer":{"x":1,"y":2},"evaders":[{"x":3,"y":4}],
      "u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_GREEDY","pursuit":"PURSUIT_EUCLIDEAN",
      "delta":0.05,"seed":"18446744073709551615","seq_grec_max_passes":3})",
                        &r)
                  .ok());
  EXPECT_EQ(r.pursuer().y(), 2.0);
  EXPECT_EQ(r.evaders(0).x(), 3.0);
  EXPECT_EQ(r.algorithm(), v1::ALGORITHM_GREEDY);
  EXPECT_EQ(r.pursuit(), v1::PURSUIT_EUCLIDEAN);
  EXPECT_EQ(r.seed(), 18446744073709551615ULL);
  EXPECT_EQ(r.seq_grec_max_passes(), 3u);
}

TEST(ParseJson, AcceptsCamelCaseNamesOfTheMapping) {
  v1::ComputeStrategyRequest r;
  ASSERT_TRUE(ParseJson(R"({"uMin":0.1,"uMax":0.9})", &r).ok());
  EXPECT_EQ(r.u_max(), 0.9);
}

TEST(ParseJson, RejectsUnknownFieldsNamingTheMessage) {
  v1::ComputeStrategyRequest r;
  const absl::Status s = ParseJson(R"({"evaders":[],"u_mni":0.1})", &r);
  EXPECT_THAT(
      s,
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("request body is not valid JSON for evasion.v1.ComputeStrategyRequest")));
  EXPECT_THAT(std::string(s.message()), HasSubstr("u_mni"));
}

TEST(ParseJson, RejectsUnknownNestedFields) {
  v1::InterceptTimeRequest r;
  const absl::Status s = ParseJson(R"({"pursuer":{"x":1,"z":2}})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("evasion.v1.InterceptTimeRequest")));
}

TEST(ParseJson, RejectsMalformedJson) {
  v1::ComputeStrategyRequest r;
  for (const char* bad :
       {"", "{", "{\"u_min\":}", "[1,2]", "{\"u_min\":0.1,}", "nul", "{\"u_min\":\"abc\"}",
        "{\"evaders\":[{\"x\":1},]}", "{\"u_min\":01}", "{\"u_min\":.5}", "{\"u_min\":0.1}x",
        "{'u_min':0.1}", "{\"u_min\":NaN}", "{\"evaders\":[{\"x\":1}"}) {
    const absl::Status s = ParseJson(bad, &r);
    EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_)) << bad;
    EXPECT_THAT(std::string(s.message()),
                HasSubstr("not valid JSON for evasion.v1.ComputeStrategyRequest"))
        << bad;
  }
}

TEST(ParseJson, RejectsDuplicateKeysAndBareValuesForRepeatedFields) {
  v1::ComputeStrategyRequest r;
  absl::Status s = ParseJson(R"({"u_min":0.1,"uMin":0.2})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("duplicate key 'uMin'")));
  s = ParseJson(R"({"evaders":{"x":1,"y":2}})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("a repeated field needs a JSON array")));
  EXPECT_TRUE(ParseJson(R"({"evaders":null})", &r).ok());
  EXPECT_TRUE(ParseJson(R"( {"evaders" : [ {"x":1e-3,"y":-0.5E+2} ] } )", &r).ok());
  EXPECT_EQ(r.evaders(0).y(), -50.0);
}

TEST(ParseJson, RejectsUnknownEnumNames) {
  v1::ComputeStrategyRequest r;
  const absl::Status s = ParseJson(R"({"algorithm":"ALGORITHM_FASTEST"})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  // Lower case is not the proto3 mapping either.
  EXPECT_EQ(ParseJson(R"({"algorithm":"algorithm_exact"})", &r).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ParseJson, AValueOfTheWrongTypeCarriesItsFieldPath) {
  v1::ComputeStrategyRequest r;
  const absl::Status s = ParseJson(R"({"evaders":[{"x":1},{"x":2,"y":"north"}]})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(evaders[1].y)")));
  EXPECT_EQ(ErrorField(s), "evaders[1].y");
  // A syntax error is about no field.
  EXPECT_EQ(ErrorField(ParseJson(R"({"evaders": [})", &r)), "");
}

TEST(ParseJson, UnknownEnumNumbersNeverReachTheCore) {
  // proto3 enums are open: the parser may keep 17, and then the handler rejects it.
  v1::ComputeStrategyRequest r;
  const absl::Status s =
      ParseJson(R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":0.9,"algorithm":17})", &r);
  if (s.ok()) {
    const absl::Status h = ComputeStrategy(r, Limits{}).status();
    EXPECT_THAT(
        h, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("algorithm must be one of")));
  } else {
    EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  }
}

TEST(ParseJson, NaNAndInfinityStringsAreRejectedByTheHandler) {
  v1::ComputeStrategyRequest r;
  ASSERT_TRUE(ParseJson(R"({"evaders":[{"x":1,"y":"NaN"}],"u_min":0.1,"u_max":0.9})", &r).ok());
  EXPECT_TRUE(std::isnan(r.evaders(0).y()));
  absl::Status h = ComputeStrategy(r, Limits{}).status();
  EXPECT_THAT(
      h, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaders[0].y must be finite")));

  ASSERT_TRUE(ParseJson(R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":"Infinity"})", &r).ok());
  h = ComputeStrategy(r, Limits{}).status();
  EXPECT_THAT(
      h, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max must be finite (got inf)")));

  v1::InterceptTimeRequest t;
  ASSERT_TRUE(ParseJson(R"({"evaders":[{"x":1,"y":1}],"speeds":["-Infinity"]})", &t).ok());
  h = InterceptTime(t, Limits{}).status();
  EXPECT_THAT(h, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("speeds[0] must be finite (got -inf)")));
}

TEST(ParseJson, MissingEnumsAreUnspecifiedAndMeanTheDefaults) {
  v1::ComputeStrategyRequest r;
  ASSERT_TRUE(ParseJson(R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":0.9})", &r).ok());
  EXPECT_EQ(r.algorithm(), v1::ALGORITHM_UNSPECIFIED);
  EXPECT_EQ(r.pursuit(), v1::PURSUIT_UNSPECIFIED);
  auto resp = ComputeStrategy(r, Limits{});
  ASSERT_TRUE(resp.ok()) << resp.status();
  const std::string json = ToJson(*resp);
  EXPECT_THAT(json, HasSubstr(R"("algorithm_used":"ALGORITHM_EXACT")"));
  EXPECT_THAT(json, HasSubstr(R"("pursuit":"PURSUIT_MANHATTAN")"));
}

TEST(ParseJson, ClearsTheMessageFirst) {
  v1::ComputeStrategyRequest r;
  r.set_u_min(0.3);
  ASSERT_TRUE(ParseJson("{}", &r).ok());
  EXPECT_EQ(r.u_min(), 0.0);
}

TEST(ParseJson, ErrorsNameTheFieldPath) {
  v1::InterceptTimeRequest r;
  absl::Status s = ParseJson(R"({"evaders":[{"x":1},{"x":1,"w":2}]})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("(evaders[1]) w: Cannot find field.")));
  s = ParseJson(R"({"evaders":[{"x":1},{"x":"one"}]})", &r);
  EXPECT_THAT(s,
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr(R"((evaders[1].x): invalid value "one" for type TYPE_DOUBLE)")));
  s = ParseJson(R"({"evaders":[1]})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("(evaders[0]): invalid value 1 for type "
                                    "type.googleapis.com/evasion.v1.Point")));
  s = ParseJson(R"({"evaders":[{"x":1e999}]})", &r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("Number exceeds the range of double.")));
}

TEST(ParseJson, ReadsNumbersAsTheProto3MappingDoes) {
  v1::ComputeStrategyRequest r;
  // Numbers as strings; an integral number with an exponent for an integer field.
  ASSERT_TRUE(ParseJson(R"({"u_min":"0.1","seq_grec_max_passes":"3","seed":1e3,
                            "include_intercepts":"true"})",
                        &r)
                  .ok());
  EXPECT_EQ(r.u_min(), 0.1);
  EXPECT_EQ(r.seq_grec_max_passes(), 3u);
  EXPECT_EQ(r.seed(), 1000u);
  EXPECT_TRUE(r.include_intercepts());
  ASSERT_TRUE(ParseJson(R"({"evaders":[{"x":1e-400}]})", &r).ok());  // underflow reads as 0
  EXPECT_EQ(r.evaders(0).x(), 0.0);
  for (const char* bad :
       {R"({"seed":1.5})", R"({"seed":-1})", R"({"seed":"1e3"})", R"({"seed":"0x10"})",
        R"({"seq_grec_max_passes":4294967296})", R"({"seq_grec_max_passes":-1})",
        R"({"delta":" 0.1"})", R"({"include_intercepts":1})", R"({"seed":18446744073709551616})",
        R"({"u_min":true})", R"({"u_min":[0.1]})", R"({"u_min":{}})"}) {
    EXPECT_THAT(ParseJson(bad, &r),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("invalid value")))
        << bad;
  }
}

TEST(ParseJson, NullIsNotSetAndNullElementsAreSkipped) {
  v1::ComputeStrategyRequest r;
  ASSERT_TRUE(ParseJson(R"({"pursuer":null,"u_min":null,"algorithm":null,
                            "evaders":[null,{"x":2},null]})",
                        &r)
                  .ok());
  EXPECT_FALSE(r.has_pursuer());
  EXPECT_EQ(r.u_min(), 0.0);
  ASSERT_EQ(r.evaders_size(), 1);
  EXPECT_EQ(r.evaders(0).x(), 2.0);
}

TEST(ParseJson, StringsAreUnescapedAndMustBeUtf8) {
  v1::Error e;
  ASSERT_TRUE(ParseJson(R"({"message":"a\"b\\c\/d\n\u00e9\ud83d\ude00"})", &e).ok());
  EXPECT_EQ(e.message(), "a\"b\\c/d\n\xc3\xa9\xf0\x9f\x98\x80");
  ASSERT_TRUE(ParseJson(R"({"message":"\b\f\r\t."})", &e).ok());
  EXPECT_EQ(e.message(), "\b\f\r\t.");
  // An escaped key names the same field.
  ASSERT_TRUE(ParseJson(R"({"m\u0065ssage":"x"})", &e).ok());
  EXPECT_EQ(e.message(), "x");
  for (const char* bad :
       {"{\"message\":\"\xff\"}", "{\"message\":\"\xc0\xaf\"}", R"({"message":"\ud83d"})",
        R"({"message":"\ude00x"})", R"({"message":"\x"})", R"({"message":"\u12"})",
        R"({"message":"\B"})", "{\"message\":\"a\nb\"}", R"({"message":1})"}) {
    EXPECT_THAT(ParseJson(bad, &e), StatusIs(absl::StatusCode::kInvalidArgument,
                                             HasSubstr("not valid JSON for evasion.v1.Error")))
        << bad;
  }
}

// The second way: protobuf's own (lenient) parser. Whatever this reader accepts, protobuf
// accepts too and reads into the same message; seeded random responses and mutants.
TEST(ParseJson, AgreesWithProtobufOnEverythingItAccepts) {
  std::mt19937_64 rng(4242);
  const char kChars[] = "{}[]:,\"-.0123456789eE+ntrufalsNIy\\u";
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    v1::ComputeStrategyResponse a;
    const int n = static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      a.add_speeds(AwkwardDouble(rng));
      v1::Intercept* x = a.add_intercepts();
      x->set_time(AwkwardDouble(rng));
      x->mutable_point()->set_x(AwkwardDouble(rng));
      x->set_evader_index(static_cast<uint32_t>(rng()));
      x->set_above(rng() % 2 == 0);
    }
    a.set_samples(rng());
    a.set_optimality_note(trial % 3 ? "plain" : "quote \" back\\slash \xc3\xa9 \x01");
    a.set_algorithm_used(static_cast<v1::Algorithm>(rng() % 5));
    std::string body = ToJson(a, trial % 4 == 0);
    for (int m = static_cast<int>(rng() % 3); m > 0 && !body.empty(); --m) {
      const std::size_t at = rng() % body.size();
      switch (rng() % 3) {
        case 0:
          body[at] = kChars[rng() % (sizeof kChars - 1)];
          break;
        case 1:
          body.erase(at, 1);
          break;
        default:
          body.insert(at, 1, kChars[rng() % (sizeof kChars - 1)]);
      }
    }
    v1::ComputeStrategyResponse ours, theirs;
    if (!ParseJson(body, &ours).ok()) {
      ++rejected;
      continue;
    }
    ++accepted;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(body, &theirs).ok()) << body;
    PositiveZeros(&ours);
    ASSERT_EQ(ours.SerializeAsString(), theirs.SerializeAsString()) << body;
  }
  std::printf("[ counts ] %d accepted, %d rejected\n", accepted, rejected);
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(rejected, 300);
}

}  // namespace
}  // namespace evasion::api
