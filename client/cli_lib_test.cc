// SPDX-License-Identifier: Apache-2.0
// Unit tests for the CLI's pure pieces: generate determinism, tables, SVG structure.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "api/handlers.h"
#include "client/generate.h"
#include "client/render.h"
#include "client/svg.h"
#include "client/table.h"
#include "client/util.h"
#include "evasion/closed_form.h"
#include "evasion/model.h"
#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::cli {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

TEST(Generate, SameSeedGivesSameRequest) {
  GenerateOptions o;
  o.n = 50;
  o.seed = 7;
  auto a = GenerateRequest(o);
  auto b = GenerateRequest(o);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->SerializeAsString(), b->SerializeAsString());
  o.seed = 8;
  auto c = GenerateRequest(o);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->SerializeAsString(), c->SerializeAsString());
}

TEST(Generate, PointsLieInTheSquareAndSpeedsAreCopied) {
  GenerateOptions o;
  o.n = 2000;
  o.seed = 3;
  o.side = 10.0;
  o.u_min = 0.2;
  o.u_max = 0.7;
  auto r = GenerateRequest(o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->evaders_size(), 2000);
  double mean_x = 0.0;
  for (const auto& p : r->evaders()) {
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE(p.x(), 10.0);
    EXPECT_GE(p.y(), 0.0);
    EXPECT_LE(p.y(), 10.0);
    mean_x += p.x() / 2000.0;
  }
  // Uniform on [0, 10]: mean 5, sd of the mean 10/sqrt(12*2000) ~ 0.065.
  EXPECT_NEAR(mean_x, 5.0, 0.4);
  EXPECT_DOUBLE_EQ(r->u_min(), 0.2);
  EXPECT_DOUBLE_EQ(r->u_max(), 0.7);
}

TEST(Generate, DrawsArePortable) {
  // Pinned against an independent Python MT19937-64 (seed 42: first draws
  // 13930160852258120406, 11788048577503494824, ...), mapped as (draw >> 11) * 2^-53 * side
  // and rounded to 6 decimals. A different generator or mapping changes these.
  GenerateOptions o;
  o.n = 1;
  o.seed = 42;
  auto r = GenerateRequest(o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->pursuer().x(), 75.515553, 1e-9);
  EXPECT_NEAR(r->pursuer().y(), 63.903139, 1e-9);
  EXPECT_NEAR(r->evaders(0).x(), 75.21452, 1e-9);
  EXPECT_NEAR(r->evaders(0).y(), 13.627268, 1e-9);
}

TEST(Generate, RejectsBadOptionsNamingTheFlag) {
  GenerateOptions o;
  o.n = 0;
  EXPECT_THAT(GenerateRequest(o).status().message(), HasSubstr("--n"));
  o.n = 3;
  o.side = -1;
  EXPECT_THAT(GenerateRequest(o).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("--side")));
  o.side = 1;
  o.u_max = 1.2;
  EXPECT_THAT(GenerateRequest(o).status().message(), HasSubstr("u_max"));
}

TEST(Generate, ParsesAlgorithmAndPursuitNames) {
  EXPECT_EQ(*ParseAlgorithmName("seq-grec"), v1::ALGORITHM_SEQ_GREC);
  EXPECT_EQ(*ParseAlgorithmName("RANDOM_SAMPLING"), v1::ALGORITHM_RANDOM_SAMPLING);
  EXPECT_EQ(*ParseAlgorithmName("ALGORITHM_EXHAUSTIVE"), v1::ALGORITHM_EXHAUSTIVE);
  EXPECT_THAT(ParseAlgorithmName("fastest").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
  EXPECT_EQ(*ParsePursuitName("euclidean"), v1::PURSUIT_EUCLIDEAN);
  EXPECT_THAT(ParsePursuitName("taxi").status().message(), HasSubstr("--pursuit"));
}

TEST(ExitCode, BadInputIsTwoOthersOne) {
  EXPECT_EQ(ExitCodeFor(absl::OkStatus()), 0);
  EXPECT_EQ(ExitCodeFor(absl::InvalidArgumentError("x")), 2);
  EXPECT_EQ(ExitCodeFor(absl::OutOfRangeError("x")), 2);
  EXPECT_EQ(ExitCodeFor(absl::ResourceExhaustedError("x")), 1);
  EXPECT_EQ(ExitCodeFor(absl::DeadlineExceededError("x")), 1);
  EXPECT_EQ(ExitCodeFor(absl::UnavailableError("x")), 1);
}

// SVG text and attribute values: the four characters XML gives meaning, each once, in
// any order; the rest as it is.
TEST(Svg, EscapeReplacesTheFourMarkupCharacters) {
  EXPECT_EQ(svg::Escape("a<b & \"c\">&amp;"), "a&lt;b &amp; &quot;c&quot;&gt;&amp;amp;");
  EXPECT_EQ(svg::Escape("plain 'text' 1.5"), "plain 'text' 1.5");
  EXPECT_EQ(svg::Escape(""), "");
}

TEST(OneLine, CollapsesNewlines) {
  EXPECT_EQ(OneLine("a\nb\r\nc\n"), "a b  c");
  EXPECT_EQ(OneLine(""), "unknown error");
}

// A real schedule from the real solver (the in-process handler, EXACT). By hand
// (Manhattan): evader 0 at (3, 1) chased from (0, 0) at 0.5 is caught at t = 8, y = 5
// (X leg 3, then gap 2.5 at closing speed 0.5); at 0.1 at t = 4.44, y = 1.44. Either
// way evader 1 at (-2, 4) at 0.5 is caught at t = 24, y = 16, the best of the four
// extreme assignments (13.33 with 0.1 for evader 1).
v1::ComputeStrategyResponse TwoEvaderResponse(v1::ComputeStrategyRequest* request) {
  request->mutable_pursuer()->set_x(0);
  request->mutable_pursuer()->set_y(0);
  auto* e = request->add_evaders();
  e->set_x(3);
  e->set_y(1);
  e = request->add_evaders();
  e->set_x(-2);
  e->set_y(4);
  request->set_u_min(0.1);
  request->set_u_max(0.5);
  absl::StatusOr<v1::ComputeStrategyResponse> r = api::ComputeStrategy(*request, api::Limits{});
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : v1::ComputeStrategyResponse{};
}

TEST(Fixture, IsTheScheduleComputedByHand) {
  v1::ComputeStrategyRequest request;
  const auto r = TwoEvaderResponse(&request);
  ASSERT_EQ(r.intercepts_size(), 2);
  EXPECT_NEAR(r.total_time(), 24.0, 1e-12);
  EXPECT_NEAR(r.intercepts(1).point().y(), 16.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.intercepts(1).speed(), 0.5);
}

TEST(Table, HasOneRowPerInterceptAndTheTotals) {
  v1::ComputeStrategyRequest request;
  const auto r = TwoEvaderResponse(&request);
  const std::string t = TableFor(r);
  EXPECT_THAT(t, HasSubstr("stage_time"));
  EXPECT_THAT(t, HasSubstr("total_time       24"));
  EXPECT_THAT(t, HasSubstr("algorithm_used   EXACT"));
  EXPECT_THAT(t, HasSubstr(Num(r.intercepts(0).point().y())));
  EXPECT_THAT(t, HasSubstr(Num(r.intercepts(0).time())));
}

TEST(CsvTable, WritesTheColumnsThenOneLinePerRowWithItsFieldsInOrder) {
  CsvTable csv("n,name,ratio");
  EXPECT_EQ(csv.text(), "n,name,ratio\n");
  csv.Row(3, "seq_grec", 0.25);
  csv.Row(uint32_t{40}, std::string("tie"), absl::string_view("1e-9"));
  csv.Row("a,b,c");  // a pre-joined row, as `experiment merge` copies a shard's lines
  EXPECT_EQ(csv.text(), "n,name,ratio\n3,seq_grec,0.25\n40,tie,1e-9\na,b,c\n");
}

TEST(CsvTable, SimsCsvHasAsManyFieldsInEveryRowAsColumns) {
  SimsRow row;
  row.n = 5;
  row.seq_grec = {1.5, 0.25};
  ExperimentOptions o;
  const std::string text = SimsCsv({row, row}, o);
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 3u);
  const auto fields = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',') + 1;
  };
  EXPECT_EQ(fields(lines[1]), fields(lines[0]));
  EXPECT_EQ(fields(lines[2]), fields(lines[0]));
  EXPECT_THAT(lines[1], ::testing::StartsWith("5,0,0,0,0,1.5,0.25,"));
}

TEST(Render, DrawsOneMarkerPerEvaderAndAManhattanPath) {
  v1::ComputeStrategyRequest request;
  const auto r = TwoEvaderResponse(&request);
  auto svg = RenderSvg(request, r);
  ASSERT_TRUE(svg.ok()) << svg.status();
  auto count = [&](const std::string& needle) {
    int k = 0;
    for (std::size_t p = svg->find(needle); p != std::string::npos; p = svg->find(needle, p + 1))
      ++k;
    return k;
  };
  EXPECT_EQ(count("class=\"intercept\""), 2);
  EXPECT_EQ(count("class=\"evader-start\""), 2);
  EXPECT_EQ(count("class=\"track\""), 2);
  EXPECT_EQ(count("class=\"pursuer-path\""), 1);
  EXPECT_THAT(*svg, HasSubstr("total time: 24"));
  // Manhattan: start, X leg end, capture, X leg end, capture = 5 vertices.
  const std::size_t at = svg->find("points=\"");
  const std::size_t end = svg->find('"', at + 8);
  const std::string points = svg->substr(at + 8, end - at - 8);
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), 5);
}

TEST(Render, RejectsAResponseForOtherEvaders) {
  v1::ComputeStrategyRequest request;
  auto r = TwoEvaderResponse(&request);
  r.mutable_intercepts()->RemoveLast();
  EXPECT_THAT(RenderSvg(request, r).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::_));
}

// The cy of each capture marker, in capture order.
std::vector<double> InterceptYs(const std::string& svg) {
  std::vector<double> ys;
  for (std::size_t p = svg.find("class=\"intercept\""); p != std::string::npos;
       p = svg.find("class=\"intercept\"", p + 1)) {
    const std::size_t at = svg.find("cy=\"", p) + 4;
    ys.push_back(std::stod(svg.substr(at, svg.find('"', at) - at)));
  }
  return ys;
}

TEST(Render, SymlogKeepsTheOrderOfHeightsAndLabelsDecades) {
  v1::ComputeStrategyRequest request;
  request.set_u_min(0.1);
  request.set_u_max(0.9);
  v1::ComputeStrategyResponse response;
  const double heights[] = {5.0, 120.0, 3.0e4, 2.0e6};  // spans six decades
  for (int i = 0; i < 4; ++i) {
    v1::Point* e = request.add_evaders();
    e->set_x(i);
    e->set_y(-i);
    v1::Intercept* c = response.add_intercepts();
    c->set_evader_index(i);
    c->mutable_point()->set_x(i);
    c->mutable_point()->set_y(heights[i]);
    c->set_time(heights[i]);
  }
  RenderOptions options;
  options.symlog_y = true;
  auto svg = RenderSvg(request, response, options);
  ASSERT_TRUE(svg.ok()) << svg.status();
  const std::vector<double> ys = InterceptYs(*svg);
  ASSERT_EQ(ys.size(), 4u);
  // SVG y grows downwards: higher captures have smaller cy, strictly.
  for (int i = 1; i < 4; ++i) EXPECT_LT(ys[i], ys[i - 1]);
  // On a log scale each decade takes the same room: 120 -> 3e4 (2.4 decades) and
  // 3e4 -> 2e6 (1.8 decades) are far closer than on a linear scale, where the first
  // three captures would sit within 1.5% of the plot height of each other.
  EXPECT_GT((ys[1] - ys[2]) / (ys[2] - ys[3]), 1.0);
  EXPECT_THAT(*svg, HasSubstr(">1e+06<"));
  EXPECT_THAT(*svg, HasSubstr("y: symlog, linear to"));
  auto linear = RenderSvg(request, response);
  ASSERT_TRUE(linear.ok());
  const std::vector<double> ly = InterceptYs(*linear);
  EXPECT_LT((ly[0] - ly[2]) / (ly[0] - ly[3]), 0.02);
}

TEST(RenderSvg, DrawsEveryPlotSeriesWithItsLegend) {
  Plot plot;
  plot.title = "t <x>";
  PlotSeries a;
  a.name = "alpha";
  a.color = "#123456";
  a.x = {1, 2, 3};
  a.y = {1, 4, 9};
  a.err = {0.5, 0.5, 0.5};
  PlotSeries b = a;
  b.name = "beta";
  b.err.clear();
  b.dashed = true;
  plot.series = {a, b};
  const std::string svg = RenderSvg(plot);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(svg, HasSubstr(">alpha</text>"));
  EXPECT_THAT(svg, HasSubstr(">beta</text>"));
  EXPECT_THAT(svg, HasSubstr("t &lt;x&gt;"));
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
}

// The paper's Fig. 2 map against brute force over speeds: on every cell, cooperation pays
// (some (v1, v2) on a 21 x 21 grid of [u_min, u_max]^2 beats both greedy by > 1e-9
// relative, scored by Evaluate) exactly where the closed forms say case 1 or case 2, and
// the best pair is then the case's extreme pair. Cells within 1e-6 of a boundary of the
// lemma are skipped (rounding decides there), and counted.
TEST(CooperationFigure, RegionMatchesBruteForceOverSpeeds) {
  for (auto [u_min, u_max] : {std::pair{0.2, 0.6}, std::pair{0.1, 0.5}, std::pair{0.05, 0.9}}) {
    CooperationFigureOptions o;
    o.u_min = u_min;
    o.u_max = u_max;
    o.grid = 40;
    o.y1_min = -1.0;
    o.y1_max = 0.2;
    absl::StatusOr<std::vector<CooperationCell>> cells = CooperationGrid(o);
    ASSERT_TRUE(cells.ok()) << cells.status();
    ASSERT_EQ(cells->size(), 1600u);
    int coop = 0, skipped = 0;
    for (const CooperationCell& c : *cells) {
      const Point p{0.0, 0.0}, e1{o.dx1, c.y1}, e2{o.dx1 + o.dx2, c.y2};
      const paper::CooperationCheck check = paper::TwoEvaderCooperation(p, e1, e2, u_min, u_max);
      ASSERT_EQ(check.decision, c.decision);
      if (std::abs(check.slack) < 1e-6) {
        ++skipped;
        continue;
      }
      const Point evaders[2] = {e1, e2};
      auto total = [&](double v1, double v2) {
        const double speeds[2] = {v1, v2};
        absl::StatusOr<Schedule> s = Evaluate(p, evaders, speeds, Pursuit::kManhattan);
        EXPECT_TRUE(s.ok()) << s.status();
        return s.ok() ? s->total_time : 0.0;
      };
      const double v1g = paper::SingleEvaderOptimalSpeed(p, e1, u_min, u_max);
      const double t1 = paper::InterceptTimeE1(p, e1, v1g);
      const double v2g = paper::E2GreedySpeed(e1, e2, v1g, t1, u_min, u_max);
      const double greedy = total(v1g, v2g);
      double best = greedy, best_v1 = v1g, best_v2 = v2g;
      for (int a = 0; a <= 20; ++a) {
        for (int b = 0; b <= 20; ++b) {
          const double v1 = u_min + (u_max - u_min) * a / 20.0;
          const double v2 = u_min + (u_max - u_min) * b / 20.0;
          const double t = total(v1, v2);
          if (t > best) best = t, best_v1 = v1, best_v2 = v2;
        }
      }
      const bool pays = best > greedy * (1 + 1e-9);
      SCOPED_TRACE(::testing::Message() << "u in [" << u_min << ", " << u_max << "], y1 = " << c.y1
                                        << ", y2 = " << c.y2);
      EXPECT_EQ(pays, c.decision != paper::Cooperation::kNone)
          << "best " << best << " at (" << best_v1 << ", " << best_v2 << "), greedy " << greedy;
      if (pays && c.decision != paper::Cooperation::kNone) {
        ++coop;
        const auto [w1, w2] = paper::CooperativeSpeeds(c.decision, u_min, u_max);
        EXPECT_NEAR(total(w1, w2), best, 1e-9 * best);
      }
    }
    EXPECT_GT(coop, 40) << "the map must have a cooperation region to test";
    EXPECT_LT(skipped, 40);
  }
}

TEST(CooperationFigure, RejectsBadOptionsAndDrawsEveryCase) {
  CooperationFigureOptions o;
  o.grid = 1;
  EXPECT_THAT(CooperationGrid(o).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("grid must be in [2, 400]")));
  o = {};
  o.u_max = 1.5;
  EXPECT_THAT(CooperationGrid(o).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("u_max")));
  absl::StatusOr<std::string> svg = RenderCooperationFigure(CooperationFigureOptions{});
  ASSERT_TRUE(svg.ok()) << svg.status();
  for (const char* cls : {"class=\"none\"", "class=\"case1\"", "class=\"case2\""}) {
    EXPECT_THAT(*svg, HasSubstr(cls));
  }
  EXPECT_THAT(*svg, HasSubstr("The paper's Fig. 2"));
}

}  // namespace
}  // namespace evasion::cli
