// SPDX-License-Identifier: Apache-2.0
// Can history-dependent speeds beat the best constant speeds under Manhattan pursuit?
// (docs/model.md, "Constant speeds lose nothing".) The pursuer is deterministic, so any
// history-dependent strategy produces one speed profile v_i(t) per evader; this test
// simulates piecewise-constant profiles exactly (an independent simulator of Definition 1
// with time-varying speeds), then checks the proof's construction: each evader's average
// speed up to its own capture, u_i = (y_i(T_i) - y_i(0)) / T_i, is in [u_min, u_max] and,
// as constant speeds, reproduces every capture time and point (Evaluate). Seeded, bounded:
// a random search and a hill climb over profiles; neither beats EXACT.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "evasion/model.h"
#include "evasion/strategy.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

// Speed w[k] on [t[k], t[k+1]) (t[0] = 0, the last piece never ends).
struct Profile {
  std::vector<double> t, w;
  double Y(double y0, double time) const {
    double y = y0;
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double end = k + 1 < t.size() ? t[k + 1] : INFINITY;
      if (time <= t[k]) break;
      y += w[k] * (std::min(time, end) - t[k]);
    }
    return y;
  }
};

struct Capture {
  double time = 0.0;
  Point point;
};

// Definition 1 with time-varying speeds: X leg, then the Y leg toward the evader; the gap
// is piecewise linear with slope v - 1 (evader above) or -(1 + v) (below), so each piece
// is solved exactly.
std::vector<Capture> Simulate(Point pursuer, const std::vector<Point>& evaders,
                              const std::vector<Profile>& profiles) {
  std::vector<Capture> out;
  double now = 0.0;
  Point p = pursuer;
  for (std::size_t i = 0; i < evaders.size(); ++i) {
    const Profile& pr = profiles[i];
    const double s = now + std::abs(evaders[i].x - p.x);
    const double gap = pr.Y(evaders[i].y, s) - p.y;
    const bool above = gap > 0;
    double a = s, value = std::abs(gap), t_hit = s;
    if (gap != 0.0) {
      for (std::size_t k = 0;; ++k) {
        const double end = k + 1 < pr.t.size() ? pr.t[k + 1] : INFINITY;
        if (end <= a) continue;
        const double rate = above ? 1.0 - pr.w[k] : 1.0 + pr.w[k];  // the gap closes at this rate
        const double hit = a + value / rate;
        if (hit <= end) {
          t_hit = hit;
          break;
        }
        value -= rate * (end - a);
        a = end;
      }
    }
    now = t_hit;
    p = {evaders[i].x, pr.Y(evaders[i].y, now)};
    out.push_back({now, p});
  }
  return out;
}

double Total(const std::vector<Capture>& c) { return c.back().time; }

Profile RandomProfile(std::mt19937_64& rng, double u_min, double u_max, double horizon) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int pieces = 1 + static_cast<int>(rng() % 5);
  Profile pr;
  pr.t.push_back(0.0);
  for (int k = 1; k < pieces; ++k) pr.t.push_back(horizon * unit(rng));
  std::sort(pr.t.begin(), pr.t.end());
  for (int k = 0; k < pieces; ++k) {
    const double r = unit(rng);  // extremes half of the time
    pr.w.push_back(r < 0.25 ? u_min : r < 0.5 ? u_max : u_min + (u_max - u_min) * unit(rng));
  }
  return pr;
}

TEST(HistorySpeeds, AverageSpeedsReproduceEveryPlayAndNothingBeatsExact) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> coord(0.0, 10.0);
  const double ranges[3][2] = {{0.1, 0.5}, {0.2, 0.8}, {0.05, 0.95}};
  int plays = 0;
  double worst_ratio = 0.0, worst_reproduction = 0.0;
  for (int inst = 0; inst < 120; ++inst) {
    const double u_min = ranges[inst % 3][0], u_max = ranges[inst % 3][1];
    const std::size_t n = 2 + inst % 7;
    const Point pursuer{coord(rng), coord(rng)};
    std::vector<Point> evaders(n);
    for (Point& e : evaders) e = {coord(rng), coord(rng)};
    Scenario sc{pursuer, evaders, u_min, u_max};
    StrategyOptions so;  // EXACT, Manhattan
    absl::StatusOr<StrategyResult> exact = ComputeStrategy(sc, so);
    ASSERT_TRUE(exact.ok()) << exact.status();
    const double best = exact->schedule.total_time;
    const double horizon = 1.5 * best;

    auto check = [&](const std::vector<Profile>& profiles) {
      const std::vector<Capture> caps = Simulate(pursuer, evaders, profiles);
      std::vector<double> avg(n);
      for (std::size_t i = 0; i < n; ++i) {
        avg[i] = (caps[i].point.y - evaders[i].y) / caps[i].time;
        EXPECT_GE(avg[i], u_min - 1e-12);
        EXPECT_LE(avg[i], u_max + 1e-12);
        avg[i] = std::clamp(avg[i], u_min, u_max);
      }
      absl::StatusOr<Schedule> s = Evaluate(pursuer, evaders, avg, Pursuit::kManhattan);
      EXPECT_TRUE(s.ok()) << s.status();
      if (!s.ok()) return 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double scale = std::max(1.0, caps[i].time);
        const double d = std::max(std::abs(s->intercepts[i].time - caps[i].time),
                                  std::abs(s->intercepts[i].point.y - caps[i].point.y)) /
                         scale;
        worst_reproduction = std::max(worst_reproduction, d);
        EXPECT_LT(d, 1e-9) << "evader " << i << " of instance " << inst;
      }
      ++plays;
      const double ratio = Total(caps) / best;
      worst_ratio = std::max(worst_ratio, ratio);
      EXPECT_LE(ratio, 1.0 + 1e-9) << "instance " << inst;
      return Total(caps);
    };

    // Random search.
    std::vector<Profile> profiles(n);
    for (int trial = 0; trial < 100; ++trial) {
      for (Profile& pr : profiles) pr = RandomProfile(rng, u_min, u_max, horizon);
      check(profiles);
    }
    // Hill climb from the last profile: redraw one evader's profile, keep improvements.
    double current = check(profiles);
    for (int step = 0; step < 150; ++step) {
      std::vector<Profile> next = profiles;
      next[rng() % n] = RandomProfile(rng, u_min, u_max, horizon);
      const double t = check(next);
      if (t > current) {
        current = t;
        profiles = std::move(next);
      }
    }
  }
  EXPECT_EQ(plays, 120 * 251);
  std::printf(
      "[ history ] %d plays with piecewise-constant speeds (1-5 pieces) on 120 "
      "instances (n = 2..8): best total / EXACT's = %.12f, largest relative "
      "difference between a play and its average-speed replay = %.2e\n",
      plays, worst_ratio, worst_reproduction);
}

}  // namespace
}  // namespace evasion
