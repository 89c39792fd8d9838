// SPDX-License-Identifier: Apache-2.0
// Admission (api/admission.h): each request type is refused past each of its count and
// size limits with the handler's own status (the same code and message, compared with the
// handler's answer to the same request), admitted just inside them, and never refused for
// a field only the handler validates.
#include "api/admission.h"

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "api/budget.h"
#include "api/handlers.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

template <class Request>
void AddEvaders(Request* r, int n) {
  for (int i = 0; i < n; ++i) {
    v1::Point* e = r->add_evaders();
    e->set_x(1.0 + i);
    e->set_y(2.0);
  }
}

// Admit's refusal is the handler's: same code, same message.
template <class Request, class Handler>
void ExpectSameAsHandler(const Request& r, const Limits& l, Handler handler) {
  const absl::Status admitted = Admit(r, l);
  ASSERT_FALSE(admitted.ok());
  const absl::Status handled = handler(r, l).status();
  EXPECT_EQ(admitted.code(), handled.code());
  EXPECT_EQ(admitted.message(), handled.message());
}

// `r` is admitted under `l`; once `past` has moved it (or `l`) one step past a limit,
// Admit refuses it with RESOURCE_EXHAUSTED naming `what`, the handler's own refusal.
template <class Request, class Past, class Handler>
void ExpectAdmittedThenRefused(Request r, Limits l, Past past, const char* what, Handler handler) {
  EXPECT_TRUE(Admit(r, l).ok());
  past(&r, &l);
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr(what)));
  ExpectSameAsHandler(r, l, handler);
}

// A `Request` of `count` evaders is admitted, one more is refused (as above).
template <class Request, class Handler>
void ExpectEvaderLimit(int count, const Limits& l, const char* what, Handler handler) {
  Request r;
  AddEvaders(&r, count);
  ExpectAdmittedThenRefused(
      r, l, [](auto* q, Limits*) { AddEvaders(q, 1); }, what, handler);
}

// A `Request` of `count` evaders is admitted when its budget (`used`, of BudgetOf) is
// exactly the limit `limit`; one byte less refuses it (as above).
template <class Request, class Handler>
void ExpectBudgetEdge(int count, uint64_t Limits::*limit, uint64_t CallBudget::*used,
                      const char* what, Handler handler) {
  Request r;
  AddEvaders(&r, count);
  Limits l;
  l.*limit = BudgetOf(r).*used;
  ExpectAdmittedThenRefused(
      r, l, [limit](auto*, Limits* m) { m->*limit -= 1; }, what, handler);
}

constexpr auto kStrategy = [](const auto& q, const Limits& m) { return ComputeStrategy(q, m); };

TEST(Admit, ComputeStrategyPastMaxEvadersIsTheHandlersRefusal) {
  Limits l;
  l.max_evaders = 3;
  ExpectEvaderLimit<v1::ComputeStrategyRequest>(3, l, "exceeds the limit of 3", kStrategy);
}

TEST(Admit, ComputeStrategyPastTheResponseBudgetNamesTheFlag) {
  ExpectBudgetEdge<v1::ComputeStrategyRequest>(100, &Limits::max_response_bytes,
                                               &CallBudget::response_bytes, "--max-message-bytes",
                                               kStrategy);
}

TEST(Admit, ComputeStrategyPastMaxSeqGrecPassesIsRefused) {
  Limits l;
  v1::ComputeStrategyRequest r;
  AddEvaders(&r, 2);
  r.set_seq_grec_max_passes(l.max_seq_grec_passes);
  ExpectAdmittedThenRefused(
      r, l, [](auto* q, Limits* m) { q->set_seq_grec_max_passes(m->max_seq_grec_passes + 1); },
      "seq_grec_max_passes", kStrategy);
}

TEST(Admit, InterceptTimePastTheMemoryBudgetNamesTheFlag) {
  ExpectBudgetEdge<v1::InterceptTimeRequest>(
      50, &Limits::max_call_memory_bytes, &CallBudget::memory_bytes, "--max-call-memory-bytes",
      [](const auto& q, const Limits& m) { return InterceptTime(q, m); });
}

TEST(Admit, UpperBoundPastMaxBoundNAndTheCurveBudget) {
  Limits l;
  l.max_bound_n = 1000;
  v1::UpperBoundRequest r;
  r.set_area(1.0);
  r.set_n(1001);
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted,
                                    HasSubstr("n: 1001 exceeds the limit of 1000")));
  ExpectSameAsHandler(r, l, [](const auto& q, const Limits& m) { return UpperBound(q, m); });
  r.set_n(1000);
  r.set_include_curve(true);
  l.max_response_bytes = BudgetOf(r).response_bytes - 1;
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted,
                                    HasSubstr("include_curve (n + 1 = 1001 rows)")));
  ExpectSameAsHandler(r, l, [](const auto& q, const Limits& m) { return UpperBound(q, m); });
  r.set_curve_points(10);
  EXPECT_TRUE(Admit(r, l).ok());
}

TEST(Admit, UpperBoundLeavesAnInvalidCurvePointsToTheHandler) {
  Limits l;
  l.max_response_bytes = 1;  // every budget is over it
  v1::UpperBoundRequest r;
  r.set_area(1.0);
  r.set_n(100);
  r.set_include_curve(true);
  r.set_curve_points(1);
  EXPECT_TRUE(Admit(r, l).ok());
  EXPECT_THAT(UpperBound(r, l).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("curve_points")));
}

TEST(Admit, CaptureTourPastMaxTourPointsIsTheHandlersRefusal) {
  Limits l;
  l.max_tour_points = 5;
  ExpectEvaderLimit<v1::CaptureTourRequest>(
      5, l, "for CaptureTour", [](const auto& q, const Limits& m) { return CaptureTour(q, m); });
}

TEST(Admit, PlanCapturePastMaxPlanEvadersAndPursuers) {
  Limits l;
  l.max_plan_evaders = 4;
  l.max_plan_pursuers = 2;
  v1::PlanCaptureRequest r;
  AddEvaders(&r, 4);
  r.add_pursuers();
  r.add_pursuers();
  EXPECT_TRUE(Admit(r, l).ok());
  r.add_pursuers();
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted,
                                    HasSubstr("pursuers: 3 exceeds the limit of 2")));
  ExpectSameAsHandler(r, l, [](const auto& q, const Limits& m) { return PlanCapture(q, m); });
  r.mutable_pursuers()->RemoveLast();
  AddEvaders(&r, 1);
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted,
                                    HasSubstr("evaders: 5 exceeds the limit of 4")));
  ExpectSameAsHandler(r, l, [](const auto& q, const Limits& m) { return PlanCapture(q, m); });
}

TEST(Admit, EmptyEvadersPastTheDefaultLimitAreRefused) {
  Limits l;  // max_evaders = 100000
  v1::ComputeStrategyRequest r;
  for (int i = 0; i < 100'001; ++i) r.add_evaders();
  EXPECT_THAT(Admit(r, l), StatusIs(absl::StatusCode::kResourceExhausted,
                                    HasSubstr("evaders: 100001 exceeds the limit of 100000")));
}

TEST(AdmitWire, EmptyEvadersPastTheLimitAreRefusedFromTheBytesWithAdmitsMessage) {
  Limits l;
  l.max_evaders = 1000;
  v1::ComputeStrategyRequest r;
  for (int i = 0; i < 1001; ++i) r.add_evaders();
  const std::string wire = r.SerializeAsString();
  EXPECT_EQ(wire.size(), 2u * 1001);  // tag and length 0 per evader
  const absl::Status from_bytes = AdmitWire<v1::ComputeStrategyRequest>(wire, l);
  EXPECT_THAT(from_bytes, StatusIs(absl::StatusCode::kResourceExhausted,
                                   HasSubstr("evaders: 1001 exceeds the limit of 1000")));
  EXPECT_EQ(from_bytes.message(), Admit(r, l).message());
  r.mutable_evaders()->RemoveLast();
  EXPECT_TRUE(AdmitWire<v1::ComputeStrategyRequest>(r.SerializeAsString(), l).ok());
}

// Seeded requests of every shape: the count from the bytes is the parsed count, so
// AdmitWire refuses exactly when the count limits of Admit do.
TEST(AdmitWire, AgreesWithTheParsedCountsOverSeededRequests) {
  Limits l;
  l.max_evaders = 40;
  l.max_tour_points = 30;
  l.max_plan_evaders = 20;
  l.max_plan_pursuers = 3;
  uint64_t seed = 12345;
  auto next = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((seed >> 33) % 60);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int n = next();
    v1::InterceptTimeRequest it;
    AddEvaders(&it, n);
    for (int i = 0; i < n; ++i) it.add_speeds(0.5);
    it.set_u_min(0.1);
    it.set_include_intercepts(trial % 2 == 0);
    EXPECT_EQ(AdmitWire<v1::InterceptTimeRequest>(it.SerializeAsString(), l).ok(), n <= 40);
    v1::CaptureTourRequest tour;
    AddEvaders(&tour, n);
    for (int i = 0; i < n; ++i) tour.add_fast(i % 3 == 0);
    tour.mutable_pursuer()->set_x(1.0);
    EXPECT_EQ(AdmitWire<v1::CaptureTourRequest>(tour.SerializeAsString(), l).ok(), n <= 30);
    v1::PlanCaptureRequest plan;
    AddEvaders(&plan, n % 25);
    const int m = next() % 6;
    for (int i = 0; i < m; ++i) plan.add_pursuers()->set_x(i);
    const absl::Status s = AdmitWire<v1::PlanCaptureRequest>(plan.SerializeAsString(), l);
    EXPECT_EQ(s.ok(), n % 25 <= 20 && m <= 3) << n % 25 << " evaders, " << m << " pursuers";
    if (!s.ok()) {
      EXPECT_EQ(s.message(), Admit(plan, l).message());
    }
  }
}

TEST(AdmitWire, BytesThatAreNotWireFormatAreLeftToTheParser) {
  Limits l;
  l.max_evaders = 0;  // any evader would be refused
  const std::string cases[] = {
      std::string("\x12\x05"
                  "ab",
                  4),                  // a length past the end
      std::string("\x12\x00\x13", 3),  // an evader, then a group
      std::string(11, '\xff'),         // a varint longer than 10 bytes
  };
  for (const std::string& junk : cases) {
    EXPECT_TRUE(AdmitWire<v1::ComputeStrategyRequest>(junk, l).ok());
  }
  // The same evader alone is valid wire format, and refused.
  EXPECT_FALSE(AdmitWire<v1::ComputeStrategyRequest>(std::string("\x12\x00", 2), l).ok());
  EXPECT_TRUE(AdmitWire<v1::UpperBoundRequest>(std::string("\x12\x00", 2), l).ok());
}

// The server admits a call once, when it arrives (server/dispatch.h), and tells the
// handler so: the handler then leaves the limits to that admission, and checks them
// itself otherwise (the CLI).
TEST(Admit, AHandlerToldTheCallWasAdmittedDoesNotAdmitAgain) {
  Limits l;
  l.max_evaders = 3;
  v1::ComputeStrategyRequest r;
  AddEvaders(&r, 4);
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  EXPECT_THAT(ComputeStrategy(r, l).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("exceeds the limit of 3")));
  EXPECT_THAT(ComputeStrategy(r, l, nullptr, Admission::kCheck).status(),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("exceeds the limit of 3")));
  const auto done = ComputeStrategy(r, l, nullptr, Admission::kDone);
  ASSERT_TRUE(done.ok()) << done.status();
  EXPECT_EQ(done->speeds_size(), 4);
}

}  // namespace
}  // namespace evasion::api
