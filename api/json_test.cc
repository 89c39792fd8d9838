// SPDX-License-Identifier: Apache-2.0
// Strict proto3 JSON: unknown fields, malformed input, NaN/Infinity, defaults, output names.
#include "api/json.h"

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "api/handlers.h"
#include "api/test_util.h"
#include "evasion/field_error.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/descriptor.pb.h"
#include "google/protobuf/dynamic_message.h"
#include "google/protobuf/message.h"
#include "google/protobuf/text_format.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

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

TEST(ToJson, UsesProtoFieldNamesAndPrintsDefaults) {
  v1::InterceptTimeResponse r;
  const std::string json = ToJson(r);
  EXPECT_THAT(json, HasSubstr(R"("total_time":0)"));
  EXPECT_THAT(json, HasSubstr(R"("compute_seconds":0)"));
  EXPECT_THAT(json, HasSubstr(R"("intercepts":[])"));
  EXPECT_THAT(json, Not(HasSubstr("totalTime")));
  EXPECT_THAT(json, Not(HasSubstr("\n")));
  EXPECT_THAT(ToJson(r, /*pretty=*/true), HasSubstr("\n  \"total_time\": 0"));
}

TEST(ToJson, RoundTripsThroughParseJson) {
  v1::ComputeStrategyResponse r;
  r.add_speeds(0.25);
  r.set_total_time(1.0 / 3.0);
  r.add_intercepts()->mutable_point()->set_y(1e300);
  r.set_samples(12345678901234ULL);
  v1::ComputeStrategyResponse back;
  ASSERT_TRUE(ParseJson(ToJson(r), &back).ok());
  EXPECT_EQ(back.SerializeAsString(), r.SerializeAsString());
}

TEST(CheckAllFinite, NamesTheNonFiniteField) {
  v1::ComputeStrategyResponse r;
  r.set_total_time(2.0);
  r.add_intercepts()->set_time(1.0);
  r.add_intercepts()->set_time(std::numeric_limits<double>::infinity());
  absl::Status s = testing::CheckAllFinite(r);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kOutOfRange,
                          HasSubstr("intercepts[1].time is not finite (inf)")));
  r.mutable_intercepts(1)->set_time(3.0);
  EXPECT_TRUE(testing::CheckAllFinite(r).ok());
  r.add_speeds(std::nan(""));
  s = testing::CheckAllFinite(r);
  EXPECT_THAT(std::string(s.message()), HasSubstr("speeds[0] is not finite (nan)"));
  r.clear_speeds();
  r.mutable_intercepts(0)->mutable_point()->set_x(-std::numeric_limits<double>::infinity());
  EXPECT_THAT(std::string(testing::CheckAllFinite(r).message()),
              HasSubstr("intercepts[0].point.x"));
}

// ToJson prints the bulky repeated fields itself (bounded memory and time); the text must
// be exactly protobuf's, for every response type and for awkward doubles.
double AwkwardDouble(std::mt19937_64& rng) {
  switch (rng() % 8) {
    case 0:
      return 0.0;
    case 1:
      return -0.0;
    case 2:
      return 0.1 * static_cast<double>(rng() % 100);
    case 3:
      return std::ldexp(1.0, static_cast<int>(rng() % 2000) - 1000);
    case 4:
      return std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 5 + 1);
    case 5:
      return 1e15 + static_cast<double>(rng() % 100);
    case 6: {
      uint64_t bits = rng();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return std::isfinite(d) ? d : 1.5;
    }
    default:
      return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 100.0;
  }
}

TEST(ToJson, BulkFieldsPrintExactlyAsProtobufDoes) {
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = static_cast<int>(rng() % 40);
    v1::ComputeStrategyResponse a;
    for (int i = 0; i < n; ++i) {
      a.add_speeds(AwkwardDouble(rng));
      v1::Intercept* x = a.add_intercepts();
      x->set_time(AwkwardDouble(rng));
      x->set_stage_time(AwkwardDouble(rng));
      x->mutable_point()->set_x(AwkwardDouble(rng));
      if (rng() % 3 != 0) x->mutable_point()->set_y(AwkwardDouble(rng));
      x->set_speed(AwkwardDouble(rng));
      x->set_evader_index(static_cast<uint32_t>(rng()));
      x->set_above(rng() % 2 == 0);
    }
    a.set_total_time(AwkwardDouble(rng));
    a.set_optimality_note(trial % 2 ? "proven optimal: \"EXACT\" <dp>" : "");
    a.set_samples(rng());
    a.set_algorithm_used(v1::ALGORITHM_SEQ_GREC);
    EXPECT_EQ(ToJson(a), ToJsonWithProtobuf(a)) << "trial " << trial;

    v1::UpperBoundResponse b;
    for (int i = 0; i < n; ++i) {
      v1::BoundParts* p = b.add_curve();
      p->set_n_max(static_cast<uint32_t>(rng() % 1000));
      p->set_total(AwkwardDouble(rng));
      p->set_t_nmin(AwkwardDouble(rng));
    }
    b.mutable_at_star()->set_total(AwkwardDouble(rng));
    if (rng() % 2) b.mutable_at_n_max()->set_n_max(3);
    EXPECT_EQ(ToJson(b), ToJsonWithProtobuf(b)) << "trial " << trial;

    v1::CaptureTourResponse c;
    for (int i = 0; i < n; ++i) c.add_order(static_cast<uint32_t>(rng()));
    if (rng() % 2) *c.add_intercepts() = v1::Intercept();
    c.set_fast_optimal(true);
    EXPECT_EQ(ToJson(c), ToJsonWithProtobuf(c)) << "trial " << trial;
  }
}

// protobuf 3.21's SimpleDtoa, which its JSON printer uses for doubles, written out with
// printf and strtod: the oracle for the printer's own double formatting.
std::string SimpleDtoaByPrintf(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Doubles of every kind the printer treats differently: random bit patterns (mostly 16-
// and 17-digit shortest forms), short decimals (<= 15 digits), integers, powers of 2 and
// 10, subnormals, and the neighbours of %g's switch points 1e-5 and 1e15..1e17.
std::vector<double> DoublesOfEveryKind(int count, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  std::uniform_int_distribution<int> digits(1, 17), exp10(-30, 30), kind(0, 5);
  for (int i = 0; i < count; ++i) {
    double v = 0.0;
    switch (kind(rng)) {
      case 0: {  // any finite double
        do {
          const uint64_t bits = rng();
          std::memcpy(&v, &bits, sizeof(v));
        } while (!std::isfinite(v));
        break;
      }
      case 1: {  // a decimal of 1..17 digits at a scale 10^-30..10^30
        const int d = digits(rng);
        const auto mantissa = static_cast<double>(rng() % static_cast<uint64_t>(std::pow(10.0, d)));
        v = mantissa * std::pow(10.0, exp10(rng) - d);
        break;
      }
      case 2:  // integers, with 1..22 digits
        v = static_cast<double>(rng() >> (rng() % 60)) * (rng() % 2 == 0 ? 1.0 : 1e6);
        break;
      case 3:  // powers of 2 (subnormal to huge) and of 10
        v = rng() % 2 == 0 ? std::ldexp(1.0, static_cast<int>(rng() % 2098) - 1074)
                           : std::pow(10.0, static_cast<int>(rng() % 600) - 300);
        break;
      case 4: {  // the neighbours of %g's switch points
        static constexpr double kEdges[] = {1e-5, 1e-4, 1e14, 1e15, 1e16, 1e17, 0.1, 1.0};
        v = kEdges[rng() % 8];
        for (int steps = static_cast<int>(rng() % 5); steps > 0; --steps) {
          v = std::nextafter(v, rng() % 2 == 0 ? 0.0 : 1e300);
        }
        break;
      }
      default:  // subnormals
        v = std::ldexp(static_cast<double>(rng() % (uint64_t{1} << 52)), -1074);
        break;
    }
    out.push_back(rng() % 2 == 0 ? v : -v);
  }
  out.push_back(0.0);
  out.push_back(-0.0);
  out.push_back(std::numeric_limits<double>::max());
  out.push_back(std::numeric_limits<double>::min());
  out.push_back(std::numeric_limits<double>::denorm_min());
  return out;
}

TEST(ToJson, DoublesPrintAsProtobufsSimpleDtoa) {
  int checked = 0;
  for (double v : DoublesOfEveryKind(200'000, 20261214)) {
    v1::Point p;
    p.set_x(v);
    p.set_y(-v);
    std::string got;
    ASSERT_TRUE(ToJsonWithoutProtobuf(p, &got)) << v;
    const std::string want =
        "{\"x\":" + SimpleDtoaByPrintf(v) + ",\"y\":" + SimpleDtoaByPrintf(-v) + "}";
    ASSERT_EQ(got, want) << "bits of x: " << std::hexfloat << v;
    ++checked;
  }
  EXPECT_EQ(checked, 200'005);
  // And protobuf's own printer agrees on a sample (its text, spaces and all, differs only
  // in layout, so the values are compared through the compact form).
  for (double v : DoublesOfEveryKind(2'000, 7)) {
    v1::Point p;
    p.set_x(v);
    std::string mine;
    ASSERT_TRUE(ToJsonWithoutProtobuf(p, &mine));
    EXPECT_EQ(mine, "{\"x\":" + SimpleDtoaByPrintf(v) + ",\"y\":0}");
    EXPECT_THAT(ToJsonWithProtobuf(p), HasSubstr(SimpleDtoaByPrintf(v)));
  }
}

TEST(ToJson, AnInterceptWithoutAPointPrintsAsProtobufDoes) {
  v1::InterceptTimeResponse r;
  r.add_intercepts()->set_time(1.0);  // no point: left out, as protobuf does
  EXPECT_EQ(ToJson(r), ToJsonWithProtobuf(r));
  r.mutable_intercepts(0)->mutable_point()->set_x(2.0);
  EXPECT_EQ(ToJson(r), ToJsonWithProtobuf(r));
}

// Fills every field of `m` (and of its sub-messages, to depth 3) by reflection with
// awkward values: doubles of every magnitude, 64-bit integers, enum names and unknown
// enum numbers, plain strings and, with `escapes`, strings protobuf must escape; fields
// with presence and sub-messages sometimes unset, repeated fields of 0 to 4 elements.
void FillRandomly(google::protobuf::Message* m, std::mt19937_64& rng, bool escapes, int depth = 0) {
  const google::protobuf::Descriptor* d = m->GetDescriptor();
  const google::protobuf::Reflection* r = m->GetReflection();
  using F = google::protobuf::FieldDescriptor;
  auto string_value = [&] {
    static const char* kPlain[] = {"", "EXACT", "proven optimal (n = 12)", "a-b_c.d/e",
                                   "x, y: [1, 2]"};
    static const char* kEscaped[] = {"quote \" inside", "back\\slash", "tag <b>", "a & b",
                                     "line\nbreak",     "caf\xc3\xa9", "it's"};
    return escapes && rng() % 2 ? std::string(kEscaped[rng() % 7]) : std::string(kPlain[rng() % 5]);
  };
  for (int i = 0; i < d->field_count(); ++i) {
    const F* f = d->field(i);
    const int count = f->is_repeated() ? static_cast<int>(rng() % 5) : 1;
    if (!f->is_repeated() && (f->has_presence() || f->message_type()) && rng() % 3 == 0) continue;
    for (int k = 0; k < count; ++k) {
      switch (f->cpp_type()) {
        case F::CPPTYPE_DOUBLE: {
          const double v = AwkwardDouble(rng);
          f->is_repeated() ? r->AddDouble(m, f, v) : r->SetDouble(m, f, v);
          break;
        }
        case F::CPPTYPE_UINT32: {
          const uint32_t v = static_cast<uint32_t>(rng() >> (rng() % 32));
          f->is_repeated() ? r->AddUInt32(m, f, v) : r->SetUInt32(m, f, v);
          break;
        }
        case F::CPPTYPE_INT32: {
          const int32_t v = static_cast<int32_t>(rng());
          f->is_repeated() ? r->AddInt32(m, f, v) : r->SetInt32(m, f, v);
          break;
        }
        case F::CPPTYPE_UINT64: {
          const uint64_t v = rng() >> (rng() % 64);
          f->is_repeated() ? r->AddUInt64(m, f, v) : r->SetUInt64(m, f, v);
          break;
        }
        case F::CPPTYPE_INT64: {
          const int64_t v = static_cast<int64_t>(rng());
          f->is_repeated() ? r->AddInt64(m, f, v) : r->SetInt64(m, f, v);
          break;
        }
        case F::CPPTYPE_BOOL: {
          const bool v = rng() % 2 == 0;
          f->is_repeated() ? r->AddBool(m, f, v) : r->SetBool(m, f, v);
          break;
        }
        case F::CPPTYPE_ENUM: {
          const google::protobuf::EnumDescriptor* e = f->enum_type();
          const int v = rng() % 5 == 0
                            ? 1000 + static_cast<int>(rng() % 7)
                            : e->value(static_cast<int>(rng() % e->value_count()))->number();
          f->is_repeated() ? r->AddEnumValue(m, f, v) : r->SetEnumValue(m, f, v);
          break;
        }
        case F::CPPTYPE_STRING: {
          const std::string v = string_value();
          f->is_repeated() ? r->AddString(m, f, v) : r->SetString(m, f, v);
          break;
        }
        case F::CPPTYPE_MESSAGE:
          if (depth < 3) {
            FillRandomly(f->is_repeated() ? r->AddMessage(m, f) : r->MutableMessage(m, f), rng,
                         escapes, depth + 1);
          }
          break;
        default:
          break;
      }
    }
  }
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
  // An escaped key names the same field.
  ASSERT_TRUE(ParseJson(R"({"m\u0065ssage":"x"})", &e).ok());
  EXPECT_EQ(e.message(), "x");
  for (const char* bad :
       {"{\"message\":\"\xff\"}", "{\"message\":\"\xc0\xaf\"}", R"({"message":"\ud83d"})",
        R"({"message":"\ude00x"})", R"({"message":"\x"})", R"({"message":"\u12"})",
        "{\"message\":\"a\nb\"}", R"({"message":1})"}) {
    EXPECT_THAT(ParseJson(bad, &e), StatusIs(absl::StatusCode::kInvalidArgument,
                                             HasSubstr("not valid JSON for evasion.v1.Error")))
        << bad;
  }
}

// Every -0.0 in `m` made +0.0 (protobuf reads "-0" as +0; this reader keeps the sign).
void PositiveZeros(google::protobuf::Message* m) {
  const google::protobuf::Reflection* r = m->GetReflection();
  for (int i = 0; i < m->GetDescriptor()->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* f = m->GetDescriptor()->field(i);
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k) {
          if (r->GetRepeatedDouble(*m, f, k) == 0.0) r->SetRepeatedDouble(m, f, k, 0.0);
        }
      } else if (r->GetDouble(*m, f) == 0.0) {
        r->SetDouble(m, f, 0.0);
      }
    } else if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k)
          PositiveZeros(r->MutableRepeatedMessage(m, f, k));
      } else if (r->HasField(*m, f)) {
        PositiveZeros(r->MutableMessage(m, f));
      }
    }
  }
}

TEST(ToJson, EveryMessageOfTheSchemaPrintsExactlyAsProtobufDoes) {
  const google::protobuf::FileDescriptor* file = v1::InterceptTimeResponse::descriptor()->file();
  std::mt19937_64 rng(20261214);
  int fast = 0;
  int total = 0;
  for (int t = 0; t < file->message_type_count(); ++t) {
    const google::protobuf::Descriptor* d = file->message_type(t);
    const google::protobuf::Message* prototype =
        google::protobuf::MessageFactory::generated_factory()->GetPrototype(d);
    for (int trial = 0; trial < 60; ++trial) {
      std::unique_ptr<google::protobuf::Message> m(prototype->New());
      FillRandomly(m.get(), rng, /*escapes=*/trial % 3 == 2);
      std::string mine;
      const bool took = ToJsonWithoutProtobuf(*m, &mine);
      const std::string theirs = ToJsonWithProtobuf(*m);
      if (took) {
        ++fast;
        EXPECT_EQ(mine, theirs) << d->full_name() << " trial " << trial;
      }
      EXPECT_EQ(ToJson(*m), theirs) << d->full_name() << " trial " << trial;
      ++total;
    }
  }
  // Strings that need escaping are left to protobuf; everything else is printed here.
  EXPECT_GT(fast, total / 2) << fast << " of " << total;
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

// The doubles the printer formats in 128-bit integers (10^-11 <= |v| < 2^127), the
// 16-digit ones (shortest form) counted apart, and the neighbours of that range, against
// printf.
TEST(ToJson, DoublesOfTheIntegerRangePrintAsPrintf) {
  std::mt19937_64 rng(16);
  int sixteen = 0;
  for (int i = 0; i < 300'000; ++i) {
    // A random mantissa at a binary exponent from 2^-40 (~1e-12) to 2^130.
    const double v = std::ldexp(1.0 + static_cast<double>(rng() >> 12) * 0x1.0p-52,
                                static_cast<int>(rng() % 171) - 40);
    v1::Point p;
    p.set_x(v);
    p.set_y(-v);
    std::string got;
    ASSERT_TRUE(ToJsonWithoutProtobuf(p, &got)) << v;
    ASSERT_EQ(got, "{\"x\":" + SimpleDtoaByPrintf(v) + ",\"y\":" + SimpleDtoaByPrintf(-v) + "}")
        << std::hexfloat << v;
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
      std::string got;
      v1::Point p;
      p.set_x(v);
      ASSERT_TRUE(ToJsonWithoutProtobuf(p, &got));
      ASSERT_EQ(got, "{\"x\":" + SimpleDtoaByPrintf(v) + ",\"y\":0}") << std::hexfloat << v;
    }
  }
}

// A schema outside the generated pool with every kind of field the printer and the reader
// know (and the kinds they leave to protobuf): the plans of such types are built for the
// call, not cached, and must print exactly as protobuf does.
constexpr char kEveryKindProto[] = R"pb(
  name: "every_kind.proto"
  package: "jt"
  syntax: "proto3"
  dependency: "google/protobuf/timestamp.proto"
  enum_type {
    name: "Color"
    value { name: "COLOR_UNSPECIFIED" number: 0 }
    value { name: "COLOR_RED" number: 1 }
    value { name: "COLOR_BLUE" number: 7 }
  }
  message_type {
    name: "Node"
    field { name: "d" number: 1 label: LABEL_OPTIONAL type: TYPE_DOUBLE }
    field { name: "i32" number: 2 label: LABEL_OPTIONAL type: TYPE_INT32 }
    field { name: "i64" number: 3 label: LABEL_OPTIONAL type: TYPE_INT64 }
    field { name: "u32" number: 4 label: LABEL_OPTIONAL type: TYPE_UINT32 }
    field { name: "u64" number: 5 label: LABEL_OPTIONAL type: TYPE_UINT64 }
    field { name: "s32" number: 6 label: LABEL_OPTIONAL type: TYPE_SINT32 }
    field { name: "s64" number: 7 label: LABEL_OPTIONAL type: TYPE_SINT64 }
    field { name: "f32" number: 8 label: LABEL_OPTIONAL type: TYPE_FIXED32 }
    field { name: "f64" number: 9 label: LABEL_OPTIONAL type: TYPE_FIXED64 }
    field { name: "sf32" number: 10 label: LABEL_OPTIONAL type: TYPE_SFIXED32 }
    field { name: "sf64" number: 11 label: LABEL_OPTIONAL type: TYPE_SFIXED64 }
    field { name: "flag" number: 12 label: LABEL_OPTIONAL type: TYPE_BOOL }
    field { name: "text" number: 13 label: LABEL_OPTIONAL type: TYPE_STRING }
    field { name: "color" number: 14 label: LABEL_OPTIONAL type: TYPE_ENUM type_name: ".jt.Color" }
    field {
      name: "child"
      number: 15
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".jt.Node"
    }
    field { name: "kids" number: 16 label: LABEL_REPEATED type: TYPE_MESSAGE type_name: ".jt.Node" }
    field { name: "ds" number: 17 label: LABEL_REPEATED type: TYPE_DOUBLE }
    field { name: "i64s" number: 18 label: LABEL_REPEATED type: TYPE_INT64 }
    field { name: "u32s" number: 19 label: LABEL_REPEATED type: TYPE_UINT32 }
    field { name: "colors" number: 20 label: LABEL_REPEATED type: TYPE_ENUM type_name: ".jt.Color" }
    field { name: "texts" number: 21 label: LABEL_REPEATED type: TYPE_STRING }
    field { name: "flags" number: 22 label: LABEL_REPEATED type: TYPE_BOOL }
    field { name: "o_str" number: 31 label: LABEL_OPTIONAL type: TYPE_STRING oneof_index: 0 }
    field { name: "o_int" number: 30 label: LABEL_OPTIONAL type: TYPE_INT32 oneof_index: 0 }
    field {
      name: "o_node"
      number: 32
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".jt.Node"
      oneof_index: 0
    }
    field {
      name: "opt"
      number: 23
      label: LABEL_OPTIONAL
      type: TYPE_UINT64
      oneof_index: 1
      proto3_optional: true
    }
    field { name: "camel_case_name" number: 24 label: LABEL_OPTIONAL type: TYPE_INT32 }
    oneof_decl { name: "pick" }
    oneof_decl { name: "_opt" }
  }
  message_type {
    name: "Other"
    field { name: "f" number: 1 label: LABEL_OPTIONAL type: TYPE_FLOAT }
    field { name: "fs" number: 2 label: LABEL_REPEATED type: TYPE_FLOAT }
    field { name: "raw" number: 3 label: LABEL_OPTIONAL type: TYPE_BYTES }
    field { name: "raws" number: 4 label: LABEL_REPEATED type: TYPE_BYTES }
    field {
      name: "when"
      number: 5
      label: LABEL_OPTIONAL
      type: TYPE_MESSAGE
      type_name: ".google.protobuf.Timestamp"
    }
    field { name: "kind" number: 6 label: LABEL_OPTIONAL type: TYPE_INT32 }
  }
  message_type {
    name: "WithMap"
    field {
      name: "m"
      number: 1
      label: LABEL_REPEATED
      type: TYPE_MESSAGE
      type_name: ".jt.WithMap.MEntry"
    }
    nested_type {
      name: "MEntry"
      options { map_entry: true }
      field { name: "key" number: 1 label: LABEL_OPTIONAL type: TYPE_STRING }
      field { name: "value" number: 2 label: LABEL_OPTIONAL type: TYPE_INT32 }
    }
  }
)pb";

// Every string in `m` (and its sub-messages) made "plain, text" (no character that the
// printer leaves to protobuf).
void PlainStrings(google::protobuf::Message* m) {
  const google::protobuf::Reflection* r = m->GetReflection();
  using F = google::protobuf::FieldDescriptor;
  for (int i = 0; i < m->GetDescriptor()->field_count(); ++i) {
    const F* f = m->GetDescriptor()->field(i);
    if (f->cpp_type() == F::CPPTYPE_STRING) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k) r->SetRepeatedString(m, f, k, "plain, text");
      } else if (r->HasField(*m, f) || !f->has_presence()) {
        r->SetString(m, f, "plain, text");
      }
    } else if (f->cpp_type() == F::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int k = 0; k < r->FieldSize(*m, f); ++k)
          PlainStrings(r->MutableRepeatedMessage(m, f, k));
      } else if (r->HasField(*m, f)) {
        PlainStrings(r->MutableMessage(m, f));
      }
    }
  }
}

class EveryKind : public ::testing::Test {
 protected:
  void SetUp() override {
    google::protobuf::FileDescriptorProto proto;
    ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(kEveryKindProto, &proto));
    // Timestamp's file is linked into the generated pool; make it findable by name.
    google::protobuf::FileDescriptorProto timestamp;
    google::protobuf::DescriptorPool::generated_pool()
        ->FindMessageTypeByName("google.protobuf.Timestamp")
        ->file()
        ->CopyTo(&timestamp);
    ASSERT_NE(pool_.BuildFile(timestamp), nullptr);
    ASSERT_NE(pool_.BuildFile(proto), nullptr);
  }
  std::unique_ptr<google::protobuf::Message> New(const std::string& name) {
    return std::unique_ptr<google::protobuf::Message>(
        factory_.GetPrototype(pool_.FindMessageTypeByName("jt." + name))->New());
  }
  google::protobuf::DescriptorPool pool_;
  google::protobuf::DynamicMessageFactory factory_{&pool_};
};

TEST_F(EveryKind, EveryFieldKindPrintsExactlyAsProtobufDoes) {
  std::mt19937_64 rng(34);
  int fast = 0;
  for (int trial = 0; trial < 400; ++trial) {
    auto m = New("Node");
    FillRandomly(m.get(), rng, /*escapes=*/trial % 4 == 3);
    if (trial % 2 == 0) PlainStrings(m.get());  // then printed here, not by protobuf
    const std::string theirs = ToJsonWithProtobuf(*m);
    std::string mine;
    if (ToJsonWithoutProtobuf(*m, &mine)) {
      ++fast;
      std::size_t at = 0;
      while (at < mine.size() && at < theirs.size() && mine[at] == theirs[at]) ++at;
      ASSERT_EQ(mine, theirs) << "trial " << trial << " differs at " << at << ": "
                              << mine.substr(at > 80 ? at - 80 : 0, 160)
                              << " | protobuf: " << theirs.substr(at > 80 ? at - 80 : 0, 160);
    }
    ASSERT_EQ(ToJson(*m), theirs) << "trial " << trial;
    // And it reads back to the same message (when protobuf reads it too).
    auto back = New("Node");
    auto theirs_back = New("Node");
    ASSERT_TRUE(ParseJson(ToJson(*m), back.get()).ok()) << ToJson(*m);
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(ToJson(*m), theirs_back.get()).ok());
    PositiveZeros(back.get());
    PositiveZeros(theirs_back.get());
    ASSERT_EQ(back->SerializeAsString(), theirs_back->SerializeAsString()) << ToJson(*m);
  }
  EXPECT_GE(fast, 200);
}

TEST_F(EveryKind, KindsLeftToProtobufStillPrintAsProtobufDoes) {
  auto other = New("Other");
  std::string mine;
  // A singular float is always printed, so protobuf prints the message.
  EXPECT_FALSE(ToJsonWithoutProtobuf(*other, &mine));
  EXPECT_EQ(ToJson(*other), ToJsonWithProtobuf(*other));
  const google::protobuf::Reflection* r = other->GetReflection();
  const google::protobuf::Descriptor* d = other->GetDescriptor();
  r->AddFloat(other.get(), d->FindFieldByName("fs"), 0.1f);
  r->SetString(other.get(), d->FindFieldByName("raw"), std::string("\x00\xff", 2));
  r->AddString(other.get(), d->FindFieldByName("raws"), "abc");
  r->MutableMessage(other.get(), d->FindFieldByName("when"))
      ->GetReflection()
      ->SetInt64(r->MutableMessage(other.get(), d->FindFieldByName("when")),
                 d->FindFieldByName("when")->message_type()->FindFieldByName("seconds"), 86400);
  EXPECT_EQ(ToJson(*other), ToJsonWithProtobuf(*other));
  EXPECT_THAT(ToJson(*other), HasSubstr("1970-01-02T00:00:00Z"));
  // The reader names the well-known type it does not read.
  EXPECT_THAT(
      ParseJson(R"({"when":"1970-01-02T00:00:00Z"})", other.get()),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("(when): well-known type google.protobuf.Timestamp is not supported")));

  auto with_map = New("WithMap");
  EXPECT_FALSE(ToJsonWithoutProtobuf(*with_map, &mine));  // even empty
  EXPECT_EQ(ToJson(*with_map), ToJsonWithProtobuf(*with_map));
  EXPECT_THAT(
      ParseJson(R"({"m":{"a":1}})", with_map.get()),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(m): map fields are not supported")));
}

TEST_F(EveryKind, TheReaderFindsFieldsByBothNamesAndRejectsASecondOneofMember) {
  auto m = New("Node");
  ASSERT_TRUE(
      ParseJson(R"({"camelCaseName":5,"oStr":"x","opt":"7","kids":[{"i64":"-3"}]})", m.get()).ok());
  EXPECT_EQ(ToJson(*m), ToJsonWithProtobuf(*m));
  EXPECT_THAT(ToJson(*m), HasSubstr(R"("camel_case_name":5)"));
  EXPECT_THAT(ParseJson(R"({"o_int":1,"o_str":"x"})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(o_str): oneof pick already has a value")));
  EXPECT_THAT(ParseJson(R"({"kids":[{},{"child":{"colour":1}}]})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(kids[1].child) colour: Cannot find field.")));
  EXPECT_THAT(ParseJson(R"({"kids":[{},{"child":{"colors":[1,"COLOR_GREEN"]}}]})", m.get()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("(kids[1].child.colors[1]): invalid value \"COLOR_GREEN\" for "
                                 "type type.googleapis.com/jt.Color")));
}

// The plan cache under concurrent first use: threads start together on a cold cache (each
// test runs in its own process under ctest) and print and read every message type of the
// schema; every text must be protobuf's and read back to the same message.
TEST(ToJson, PlansAreSharedSafelyByConcurrentCallers) {
  const google::protobuf::FileDescriptor* file = v1::InterceptTimeResponse::descriptor()->file();
  struct Case {
    std::unique_ptr<google::protobuf::Message> message;
    std::string json;  // protobuf's text
  };
  std::vector<Case> cases;
  std::mt19937_64 rng(99);
  for (int round = 0; round < 3; ++round) {
    for (int t = 0; t < file->message_type_count(); ++t) {
      const google::protobuf::Message* prototype =
          google::protobuf::MessageFactory::generated_factory()->GetPrototype(
              file->message_type(t));
      Case c{std::unique_ptr<google::protobuf::Message>(prototype->New()), ""};
      FillRandomly(c.message.get(), rng, /*escapes=*/false);
      c.json = ToJsonWithProtobuf(*c.message);
      cases.push_back(std::move(c));
    }
  }
  std::atomic<int> ready{0};
  std::atomic<int> mismatches{0};
  constexpr int kThreads = 6;
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      ready.fetch_add(1);
      while (ready.load() < kThreads) {
      }
      for (int pass = 0; pass < 20; ++pass) {
        for (std::size_t k = 0; k < cases.size(); ++k) {
          const Case& c = cases[(k + static_cast<std::size_t>(i) * 7) % cases.size()];
          const std::string json = ToJson(*c.message);
          if (json != c.json) mismatches.fetch_add(1);
          std::unique_ptr<google::protobuf::Message> back(c.message->New());
          if (!ParseJson(json, back.get()).ok() || ToJson(*back) != json) mismatches.fetch_add(1);
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_GT(cases.size(), 30u);
}

}  // namespace
}  // namespace evasion::api
