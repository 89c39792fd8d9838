// SPDX-License-Identifier: Apache-2.0
// The binding's validation, limits, defaults and conversion, against the core directly.
#include "api/handlers.h"

#include <cmath>
#include <limits>
#include <random>

#include "absl/status/status.h"
#include "api/test_util.h"
#include "evasion/model.h"
#include "evasion/strategy.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "google/protobuf/arena.h"
#include "gtest/gtest.h"

namespace evasion::api {
namespace {

using ::evasion::testing::HasErrorField;
using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

v1::ComputeStrategyRequest Request(int n, uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  v1::ComputeStrategyRequest r;
  ::evasion::api::testing::FillRandomPositions(rng, n, &r, [](int) {});
  r.set_u_min(0.2);
  r.set_u_max(0.6);
  return r;
}

v1::InterceptTimeRequest TimeRequest(int n, double speed) {
  const v1::ComputeStrategyRequest s = Request(n);
  v1::InterceptTimeRequest r;
  *r.mutable_pursuer() = s.pursuer();
  *r.mutable_evaders() = s.evaders();
  for (int i = 0; i < n; ++i) r.add_speeds(speed);
  return r;
}

TEST(ComputeStrategy, UnspecifiedEnumsMeanExactAndManhattan) {
  auto r = ComputeStrategy(Request(6), Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->algorithm_used(), v1::ALGORITHM_EXACT);
  EXPECT_EQ(r->pursuit(), v1::PURSUIT_MANHATTAN);
  EXPECT_TRUE(r->proven_optimal());
  EXPECT_GE(r->frontier_max(), 1u);
  EXPECT_FALSE(r->optimality_note().empty());
  EXPECT_GE(r->compute_seconds(), 0.0);
  EXPECT_EQ(r->speeds_size(), 6);
  EXPECT_EQ(r->intercepts_size(), 6);
}

TEST(ComputeStrategy, SingleEvaderMatchesTheClosedForm) {
  // Pursuer (0,0), evader (3,4): X leg 3, then the evader is at 4+3v above, so the Y leg
  // takes (4+3v)/(1-v); the maximum over [0.2, 0.5] is at v=0.5: 3 + 5.5/0.5 = 14.
  v1::ComputeStrategyRequest req;
  v1::Point* e = req.add_evaders();
  e->set_x(3);
  e->set_y(4);
  req.set_u_min(0.2);
  req.set_u_max(0.5);
  auto r = ComputeStrategy(req, Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_NEAR(r->total_time(), 14.0, 1e-12);
  ASSERT_EQ(r->intercepts_size(), 1);
  const v1::Intercept& c = r->intercepts(0);
  EXPECT_NEAR(c.time(), 14.0, 1e-12);
  EXPECT_NEAR(c.stage_time(), 14.0, 1e-12);
  EXPECT_NEAR(c.point().x(), 3.0, 1e-12);
  EXPECT_NEAR(c.point().y(), 4.0 + 0.5 * 14.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.speed(), 0.5);
  EXPECT_EQ(c.evader_index(), 0u);
  EXPECT_TRUE(c.above());
}

TEST(ComputeStrategy, ResponseEqualsTheCoreForEveryAlgorithm) {
  const v1::Algorithm algorithms[] = {v1::ALGORITHM_EXACT, v1::ALGORITHM_SEQ_GREC,
                                      v1::ALGORITHM_GREEDY, v1::ALGORITHM_RANDOM_SAMPLING,
                                      v1::ALGORITHM_EXHAUSTIVE};
  const Algorithm core[] = {Algorithm::kExact, Algorithm::kSeqGreC, Algorithm::kGreedy,
                            Algorithm::kRandomSampling, Algorithm::kExhaustive};
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    for (int a = 0; a < 5; ++a) {
      for (v1::Pursuit pursuit : {v1::PURSUIT_MANHATTAN, v1::PURSUIT_EUCLIDEAN}) {
        v1::ComputeStrategyRequest req = Request(1 + static_cast<int>(seed % 9), seed);
        req.set_algorithm(algorithms[a]);
        req.set_pursuit(pursuit);
        req.set_seed(seed);
        auto r = ComputeStrategy(req, Limits{});
        ASSERT_TRUE(r.ok()) << r.status();

        Scenario sc;
        sc.pursuer = {req.pursuer().x(), req.pursuer().y()};
        for (const auto& p : req.evaders()) sc.evaders.push_back({p.x(), p.y()});
        sc.u_min = req.u_min();
        sc.u_max = req.u_max();
        StrategyOptions opt;
        opt.algorithm = core[a];
        opt.pursuit = pursuit == v1::PURSUIT_EUCLIDEAN ? Pursuit::kEuclidean : Pursuit::kManhattan;
        opt.seed = seed;
        auto expected = evasion::ComputeStrategy(sc, opt);
        ASSERT_TRUE(expected.ok()) << expected.status();

        EXPECT_EQ(r->algorithm_used(), algorithms[a]);
        EXPECT_EQ(r->pursuit(), pursuit);
        EXPECT_EQ(r->proven_optimal(), expected->proven_optimal);
        EXPECT_EQ(r->samples(), expected->samples);
        EXPECT_EQ(r->passes(), static_cast<uint32_t>(expected->passes));
        EXPECT_EQ(r->total_time(), expected->schedule.total_time);
        ASSERT_EQ(r->speeds_size(), static_cast<int>(expected->speeds.size()));
        for (int i = 0; i < r->speeds_size(); ++i) EXPECT_EQ(r->speeds(i), expected->speeds[i]);
        for (int i = 0; i < r->intercepts_size(); ++i) {
          const Intercept& e = expected->schedule.intercepts[i];
          EXPECT_EQ(r->intercepts(i).time(), e.time);
          EXPECT_EQ(r->intercepts(i).stage_time(), e.stage_time);
          EXPECT_EQ(r->intercepts(i).point().y(), e.point.y);
          EXPECT_EQ(r->intercepts(i).above(), e.above);
        }
      }
    }
  }
}

TEST(ComputeStrategy, RejectsNoEvaders) {
  v1::ComputeStrategyRequest req = Request(0);
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders must contain at least 1 evader")));
}

TEST(ComputeStrategy, RejectsMoreEvadersThanTheLimit) {
  Limits limits;
  limits.max_evaders = 5;
  EXPECT_THAT(ComputeStrategy(Request(6), limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 6 exceeds the limit of 5")));
}

TEST(ComputeStrategy, RejectsExhaustiveOverItsLimit) {
  v1::ComputeStrategyRequest req = Request(30);
  req.set_algorithm(v1::ALGORITHM_EXHAUSTIVE);
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 30 exceeds the limit of 24 for EXHAUSTIVE")));
  Limits limits;
  limits.max_exhaustive_n = 4;
  req = Request(5);
  req.set_algorithm(v1::ALGORITHM_EXHAUSTIVE);
  EXPECT_THAT(ComputeStrategy(req, limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 5 exceeds the limit of 4 for EXHAUSTIVE")));
}

TEST(ComputeStrategy, RejectsRandomSamplingOverTheWorkLimit) {
  // n=10, delta=0.1: ceil(10*10*ln 20) = 300 samples x 10 = 3000 evaluations.
  v1::ComputeStrategyRequest req = Request(10);
  req.set_algorithm(v1::ALGORITHM_RANDOM_SAMPLING);
  Limits limits;
  limits.max_sampling_work = 2999;
  EXPECT_THAT(
      ComputeStrategy(req, limits),
      StatusIs(absl::StatusCode::kResourceExhausted,
               HasSubstr("300 samples x 10 evaders = 3000 evaluations, over the limit of 2999")));
  limits.max_sampling_work = 3000;
  auto r = ComputeStrategy(req, limits);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->samples(), 300u);
}

TEST(ComputeStrategy, RejectsNonFiniteCoordinates) {
  v1::ComputeStrategyRequest req = Request(4);
  req.mutable_evaders(2)->set_y(kNaN);
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders[2].y must be finite (got nan)")));
  req = Request(4);
  req.mutable_pursuer()->set_x(-kInf);
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("pursuer.x must be finite (got -inf)")));
}

TEST(ComputeStrategy, RejectsBadSpeedRangeWithTheCoreMessage) {
  struct Case {
    double u_min, u_max;
    const char* message;
  } cases[] = {
      {0.0, 0.5, "u_min must be > 0 (got 0)"},       {-0.1, 0.5, "u_min must be > 0 (got -0.1)"},
      {0.2, 1.0, "u_max must be < 1 (got 1)"},       {0.2, 1.2, "u_max must be < 1 (got 1.2)"},
      {0.5, 0.5, "u_min must be < u_max"},           {0.6, 0.5, "u_min must be < u_max"},
      {kNaN, 0.5, "u_min must be finite (got nan)"}, {0.2, kInf, "u_max must be finite (got inf)"},
  };
  for (const Case& c : cases) {
    v1::ComputeStrategyRequest req = Request(3);
    req.set_u_min(c.u_min);
    req.set_u_max(c.u_max);
    EXPECT_THAT(ComputeStrategy(req, Limits{}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)));
    EXPECT_EQ(ComputeStrategy(req, Limits{}).status(), ValidateSpeedRange(c.u_min, c.u_max));
  }
}

TEST(ComputeStrategy, DeltaZeroMeansTheDefaultAndOthersMustLieInZeroOne) {
  v1::ComputeStrategyRequest req = Request(5);
  req.set_algorithm(v1::ALGORITHM_RANDOM_SAMPLING);
  auto r = ComputeStrategy(req, Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->samples(), RandomSampleCount(5, 0.1));
  for (double delta : {1.0, 1.5, -0.2}) {
    req.set_delta(delta);
    EXPECT_THAT(ComputeStrategy(req, Limits{}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("delta must be in (0, 1)")));
  }
  req.set_delta(kNaN);
  EXPECT_THAT(
      ComputeStrategy(req, Limits{}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("delta must be finite (got nan)")));
  req.set_delta(0.5);
  r = ComputeStrategy(req, Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->samples(), RandomSampleCount(5, 0.5));
}

TEST(ComputeStrategy, RejectsUnknownEnumValues) {
  v1::ComputeStrategyRequest req = Request(3);
  req.set_algorithm(static_cast<v1::Algorithm>(17));
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("algorithm must be one of")));
  req = Request(3);
  req.set_pursuit(static_cast<v1::Pursuit>(-3));
  EXPECT_THAT(
      ComputeStrategy(req, Limits{}),
      StatusIs(
          absl::StatusCode::kInvalidArgument,
          HasSubstr(
              "pursuit must be one of PURSUIT_UNSPECIFIED..PURSUIT_EUCLIDEAN (0..2, got -3)")));
}

TEST(ComputeStrategy, RejectsTooManySeqGreCPasses) {
  v1::ComputeStrategyRequest req = Request(3);
  req.set_algorithm(v1::ALGORITHM_SEQ_GREC);
  req.set_seq_grec_max_passes(1001);
  EXPECT_THAT(ComputeStrategy(req, Limits{}),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("seq_grec_max_passes: 1001 exceeds the limit of 1000")));
}

TEST(ComputeStrategy, StopsWhenInterrupted) {
  v1::ComputeStrategyRequest req = Request(20);
  req.set_algorithm(v1::ALGORITHM_EXHAUSTIVE);
  Interrupt cancelled = [] { return absl::CancelledError("client went away"); };
  EXPECT_THAT(ComputeStrategy(req, Limits{}, cancelled),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("client went away")));
}

TEST(ComputeStrategy, ReportsOverflowNamingTheEvader) {
  // Cooperation makes totals grow geometrically: 400 evaders alternating far above/below.
  v1::ComputeStrategyRequest req;
  for (int i = 0; i < 400; ++i) {
    v1::Point* p = req.add_evaders();
    p->set_x(i % 2);
    p->set_y(0);
  }
  req.set_u_min(0.01);
  req.set_u_max(0.99);
  EXPECT_THAT(
      ComputeStrategy(req, Limits{}),
      StatusIs(absl::StatusCode::kOutOfRange, HasSubstr("exceeds the range of double at evader")));
}

TEST(InterceptTime, MatchesEvaluate) {
  v1::InterceptTimeRequest req = TimeRequest(7, 0.3);
  req.set_pursuit(v1::PURSUIT_EUCLIDEAN);
  auto r = InterceptTime(req, Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  std::vector<Point> evaders;
  for (const auto& p : req.evaders()) evaders.push_back({p.x(), p.y()});
  auto expected = Evaluate({req.pursuer().x(), req.pursuer().y()}, evaders,
                           std::vector<double>(7, 0.3), Pursuit::kEuclidean);
  ASSERT_TRUE(expected.ok());
  EXPECT_EQ(r->total_time(), expected->total_time);
  EXPECT_EQ(r->pursuit(), v1::PURSUIT_EUCLIDEAN);
  ASSERT_EQ(r->intercepts_size(), 7);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(r->intercepts(i).time(), expected->intercepts[i].time);
    EXPECT_EQ(r->intercepts(i).point().x(), expected->intercepts[i].point.x);
    EXPECT_EQ(r->intercepts(i).evader_index(), static_cast<uint32_t>(i));
  }
}

TEST(InterceptTime, DefaultPursuitIsManhattan) {
  auto r = InterceptTime(TimeRequest(3, 0.5), Limits{});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->pursuit(), v1::PURSUIT_MANHATTAN);
}

TEST(InterceptTime, RejectsASpeedCountThatDiffersFromTheEvaderCount) {
  v1::InterceptTimeRequest req = TimeRequest(4, 0.5);
  req.add_speeds(0.5);
  EXPECT_THAT(
      InterceptTime(req, Limits{}),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("speeds must have one entry per evader (got 5 speeds for 4 evaders)")));
}

TEST(InterceptTime, RejectsNoEvadersAndTooMany) {
  EXPECT_THAT(InterceptTime(TimeRequest(0, 0.5), Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders must contain at least 1 evader")));
  Limits limits;
  limits.max_evaders = 3;
  EXPECT_THAT(InterceptTime(TimeRequest(4, 0.5), limits),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("evaders: 4 exceeds the limit of 3")));
}

TEST(InterceptTime, RejectsSpeedsOutsideTheUnitInterval) {
  for (double v : {0.0, 1.0, -0.5, 1.5}) {
    v1::InterceptTimeRequest req = TimeRequest(3, 0.5);
    req.set_speeds(1, v);
    EXPECT_THAT(InterceptTime(req, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                       HasSubstr("speeds[1] must be in (0, 1)")));
  }
  v1::InterceptTimeRequest req = TimeRequest(3, 0.5);
  req.set_speeds(2, kNaN);
  EXPECT_THAT(InterceptTime(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("speeds[2] must be finite (got nan)")));
}

TEST(InterceptTime, RejectsSpeedsOutsideTheGivenRange) {
  v1::InterceptTimeRequest req = TimeRequest(3, 0.5);
  req.set_u_min(0.2);
  req.set_u_max(0.4);
  EXPECT_THAT(InterceptTime(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("speeds[0] must be in [u_min, u_max] = [0.2, 0.4] (got 0.5)")));
  req.set_u_max(0.5);  // the bounds themselves are allowed
  EXPECT_TRUE(InterceptTime(req, Limits{}).ok());
  req.set_u_max(1.5);
  EXPECT_THAT(InterceptTime(req, Limits{}), StatusIs(absl::StatusCode::kInvalidArgument,
                                                     HasSubstr("u_max must be < 1 (got 1.5)")));
}

TEST(InterceptTime, RejectsHalfARange) {
  v1::InterceptTimeRequest req = TimeRequest(3, 0.5);
  req.set_u_min(0.2);
  EXPECT_THAT(InterceptTime(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("u_max must be set when u_min is set")));
}

TEST(InterceptTime, RejectsNonFiniteCoordinatesAndUnknownPursuit) {
  v1::InterceptTimeRequest req = TimeRequest(3, 0.5);
  req.mutable_evaders(1)->set_x(kInf);
  EXPECT_THAT(InterceptTime(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("evaders[1].x must be finite (got inf)")));
  req = TimeRequest(3, 0.5);
  req.set_pursuit(static_cast<v1::Pursuit>(5));
  EXPECT_THAT(InterceptTime(req, Limits{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("pursuit")));
}

TEST(InterceptTime, ReportsOverflowAsOutOfRange) {
  v1::InterceptTimeRequest req;
  for (int i = 0; i < 400; ++i) {
    v1::Point* p = req.add_evaders();
    p->set_x(i % 2);
    req.add_speeds(i % 2 == 0 ? 0.99 : 0.01);
  }
  EXPECT_THAT(
      InterceptTime(req, Limits{}),
      StatusIs(absl::StatusCode::kOutOfRange, HasSubstr("exceeds the range of double at evader")));
}

TEST(InterceptTime, HonoursAnExpiredDeadline) {
  Interrupt expired = [] { return absl::DeadlineExceededError("deadline passed"); };
  EXPECT_THAT(InterceptTime(TimeRequest(3, 0.5), Limits{}, expired),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("deadline passed")));
}

// The in-place form on an Arena answers exactly as the returning form, and a reused
// response holds nothing of an earlier call (an error leaves it cleared).
TEST(InterceptTime, InPlaceOnAnArenaMatchesTheReturningForm) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> coord(-50.0, 50.0), speed(0.05, 0.95);
  google::protobuf::Arena arena;
  auto* in_place = google::protobuf::Arena::CreateMessage<v1::InterceptTimeResponse>(&arena);
  for (int trial = 0; trial < 200; ++trial) {
    v1::InterceptTimeRequest req;
    const int n = 1 + trial % 120;
    req.mutable_pursuer()->set_x(coord(rng));
    req.mutable_pursuer()->set_y(coord(rng));
    for (int i = 0; i < n; ++i) {
      v1::Point* p = req.add_evaders();
      p->set_x(coord(rng));
      p->set_y(coord(rng));
      req.add_speeds(speed(rng));
    }
    if (trial % 3 == 0) req.set_pursuit(v1::PURSUIT_EUCLIDEAN);
    absl::StatusOr<v1::InterceptTimeResponse> returned = InterceptTime(req, Limits{});
    ASSERT_TRUE(returned.ok()) << returned.status();
    ASSERT_TRUE(InterceptTime(req, Limits{}, nullptr, in_place).ok());
    in_place->clear_compute_seconds();
    returned->clear_compute_seconds();
    EXPECT_EQ(in_place->SerializeAsString(), returned->SerializeAsString()) << "trial " << trial;
    EXPECT_EQ(in_place->GetArena(), &arena);
    if (trial % 10 == 9) {
      req.set_speeds(0, 1.5);
      EXPECT_THAT(InterceptTime(req, Limits{}, nullptr, in_place),
                  StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speeds[0]")));
      EXPECT_EQ(in_place->ByteSizeLong(), 0u);
    }
  }
}

TEST(Limits, ValidateNamesTheField) {
  EXPECT_TRUE(Limits{}.Validate().ok());
  Limits l;
  l.max_exhaustive_n = 41;
  EXPECT_THAT(l.Validate(), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("max_exhaustive_n must be in [1, 40] (got 41)")));
  l = Limits{};
  l.max_evaders = 0;
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_evaders"));
  l = Limits{};
  l.max_sampling_work = 0;
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_sampling_work"));
  l = Limits{};
  l.max_bound_n = 1;
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_bound_n"));
  l = Limits{};
  l.max_tour_points = 0;
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_tour_points"));
  l = Limits{};
  l.max_seq_grec_passes = 0;
  EXPECT_THAT(std::string(l.Validate().message()), HasSubstr("max_seq_grec_passes"));
}

// The field travels as structure (evasion/field_error.h), for the service to name it in
// google.rpc.BadRequest and in the HTTP body, whichever layer found the error.
TEST(Handlers, ErrorsCarryTheFieldTheyNameAsStructure) {
  v1::ComputeStrategyRequest req = Request(3);
  req.set_u_max(1.2);
  EXPECT_THAT(ComputeStrategy(req, Limits{}), HasErrorField("u_max"));
  req = Request(3);
  req.mutable_evaders(2)->set_y(kNaN);
  EXPECT_THAT(ComputeStrategy(req, Limits{}), HasErrorField("evaders[2].y"));
  req = Request(3);
  req.set_delta(2.0);
  EXPECT_THAT(ComputeStrategy(req, Limits{}), HasErrorField("delta"));
  Limits limits;
  limits.max_evaders = 2;
  EXPECT_THAT(ComputeStrategy(Request(3), limits), HasErrorField("evaders"));
  req = Request(3);
  req.set_algorithm(static_cast<v1::Algorithm>(17));
  EXPECT_THAT(ComputeStrategy(req, Limits{}), HasErrorField("algorithm"));
  v1::InterceptTimeRequest t = TimeRequest(3, 0.5);
  t.set_speeds(1, 1.5);
  EXPECT_THAT(InterceptTime(t, Limits{}), HasErrorField("speeds[1]"));
  t = TimeRequest(3, 0.5);
  t.set_u_min(0.1);
  EXPECT_THAT(InterceptTime(t, Limits{}), HasErrorField("u_max"));
  // Errors about no field carry none.
  Interrupt late = [] { return absl::DeadlineExceededError("late"); };
  EXPECT_THAT(InterceptTime(TimeRequest(3, 0.5), Limits{}, late), HasErrorField(""));
}

}  // namespace
}  // namespace evasion::api
