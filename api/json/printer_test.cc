// SPDX-License-Identifier: Apache-2.0
// The printer (through ToJson and ToJsonWithoutProtobuf): proto field names, defaults
// printed, and the same text as protobuf's own printer on seeded random messages of every
// response type.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "api/json.h"
#include "api/json/json_test_util.h"
#include "api/test_util.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::api::testing::AwkwardDouble;
using ::evasion::api::testing::DoublesOfEveryKind;
using ::evasion::api::testing::FillRandomly;
using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::Not;

// protobuf 3.21's SimpleDtoa, written out with printf and strtod (double_format_test tests
// the formatting itself on many more doubles).
std::string SimpleDtoaByPrintf(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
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

// Doubles in a message print as SimpleDtoa, and protobuf's own printer agrees (its text,
// spaces and all, differs only in layout, so the values are compared through the compact
// form).
TEST(ToJson, DoublesPrintAsProtobufsSimpleDtoa) {
  for (double v : DoublesOfEveryKind(2'000, 7)) {
    v1::Point p;
    p.set_x(v);
    p.set_y(-v);
    std::string mine;
    ASSERT_TRUE(ToJsonWithoutProtobuf(p, &mine));
    EXPECT_EQ(mine, "{\"x\":" + SimpleDtoaByPrintf(v) + ",\"y\":" + SimpleDtoaByPrintf(-v) + "}");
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

}  // namespace
}  // namespace evasion::api
