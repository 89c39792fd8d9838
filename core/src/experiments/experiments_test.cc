// SPDX-License-Identifier: Apache-2.0
#include "evasion/experiments.h"

#include <cmath>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "evasion/testing/status_matchers.h"
#include "evasion/upper_bound.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

// Every number of the rows, at full precision: rows are equal when these are.
std::string Key(const Stat& s) {
  return absl::StrFormat("%.17g,%.17g,%.17g,%.17g;", s.mean, s.sd, s.min, s.max);
}
std::string Key(const std::vector<SimsRow>& rows) {
  std::string out;
  for (const SimsRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", r.seq_grec_optimal, ",", r.random_sampling_optimal, ",",
                    r.greedy_optimal, ",", r.samples, ":", Key(r.seq_grec), Key(r.random_sampling),
                    Key(r.greedy), Key(r.exact), "\n");
  }
  return out;
}
std::string Key(const std::vector<UpperBoundRow>& rows) {
  std::string out;
  for (const UpperBoundRow& r : rows) {
    absl::StrAppend(&out, r.n, ",", r.n_max_star, ",", r.n_max_argmax, ",",
                    absl::StrFormat("%.17g,%.17g,%.17g,%.17g", r.mean_nmax, r.bound_star,
                                    r.bound_argmax, r.max_rel_sim_gap),
                    ":", Key(r.random_nmax), Key(r.at_star), Key(r.at_argmax), "\n");
  }
  return out;
}

ExperimentOptions Small() {
  ExperimentOptions o;
  o.n_min = 2;
  o.n_max = 8;
  o.n_step = 3;
  o.trials = 6;
  o.seed = 77;
  return o;
}

// Bitwise equality of summary rows: the sharded merge must give the unsharded numbers.
bool SameStat(const Stat& a, const Stat& b) { return a.mean == b.mean && a.sd == b.sd; }
bool SameRows(const std::vector<SimsRow>& a, const std::vector<SimsRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const SimsRow &x = a[i], &y = b[i];
    if (x.n != y.n || !SameStat(x.seq_grec, y.seq_grec) ||
        !SameStat(x.random_sampling, y.random_sampling) || !SameStat(x.greedy, y.greedy) ||
        !SameStat(x.exact, y.exact) || x.seq_grec_optimal != y.seq_grec_optimal ||
        x.random_sampling_optimal != y.random_sampling_optimal ||
        x.greedy_optimal != y.greedy_optimal || x.samples != y.samples) {
      return false;
    }
  }
  return true;
}
bool SameRows(const std::vector<UpperBoundRow>& a, const std::vector<UpperBoundRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const UpperBoundRow &x = a[i], &y = b[i];
    if (x.n != y.n || !SameStat(x.random_nmax, y.random_nmax) || x.mean_nmax != y.mean_nmax ||
        !SameStat(x.at_star, y.at_star) || !SameStat(x.at_argmax, y.at_argmax) ||
        x.n_max_star != y.n_max_star || x.bound_star != y.bound_star ||
        x.n_max_argmax != y.n_max_argmax || x.bound_argmax != y.bound_argmax ||
        x.max_rel_sim_gap != y.max_rel_sim_gap) {
      return false;
    }
  }
  return true;
}

TEST(SimsExperiment, RowsAreReproducibleForASeedAndChangeWithIt) {
  absl::StatusOr<std::vector<SimsRow>> a = RunSimsExperiment(Small());
  absl::StatusOr<std::vector<SimsRow>> b = RunSimsExperiment(Small());
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(Key(*a), Key(*b));
  ExperimentOptions other = Small();
  other.seed = 78;
  absl::StatusOr<std::vector<SimsRow>> c = RunSimsExperiment(other);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(Key(*a), Key(*c));
  ASSERT_EQ(a->size(), 3u);  // n = 2, 5, 8
  EXPECT_EQ((*a)[2].n, 8u);
}

TEST(SimsExperiment, RowsDoNotDependOnTheRange) {
  ExperimentOptions one = Small();
  one.n_min = one.n_max = 5;
  absl::StatusOr<std::vector<SimsRow>> a = RunSimsExperiment(Small());
  absl::StatusOr<std::vector<SimsRow>> b = RunSimsExperiment(one);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(Key(std::vector<SimsRow>{(*a)[1]}), Key(*b));
}

// Shards, summarised together in any order, give the unsharded rows bit for bit; every
// trial is in exactly one shard; a missing or repeated trial is named.
TEST(ShardedExperiments, ShardsInAnyOrderGiveTheUnshardedRows) {
  const ExperimentOptions o = Small();
  absl::StatusOr<std::vector<SimsRow>> whole = RunSimsExperiment(o);
  ASSERT_TRUE(whole.ok());
  for (uint32_t count : {1u, 2u, 4u, 7u, 40u}) {
    std::vector<SimsTrial> all;
    for (uint32_t i = count; i-- > 0;) {  // last shard first
      absl::StatusOr<std::vector<SimsTrial>> part = RunSimsTrials(o, Shard{i, count});
      ASSERT_TRUE(part.ok()) << part.status();
      for (const SimsTrial& t : *part) {
        EXPECT_EQ(((t.n - o.n_min) / o.n_step * o.trials + t.trial) % count, i);
      }
      all.insert(all.end(), part->begin(), part->end());
    }
    ASSERT_EQ(all.size(), 3u * o.trials) << count;
    absl::StatusOr<std::vector<SimsRow>> merged = SummariseSims(o, all);
    ASSERT_TRUE(merged.ok()) << merged.status();
    EXPECT_TRUE(SameRows(*merged, *whole)) << count;
  }
  std::vector<SimsTrial> all = *RunSimsTrials(o, Shard{});
  std::vector<SimsTrial> missing(all.begin() + 1, all.end());
  EXPECT_THAT(SummariseSims(o, missing).status().message(),
              HasSubstr("trial (n=2, trial 0) is missing"));
  std::vector<SimsTrial> twice = all;
  twice.push_back(all[7]);
  EXPECT_THAT(SummariseSims(o, twice).status().message(),
              HasSubstr("trial (n=5, trial 1) is repeated or outside the sweep"));
  EXPECT_THAT(RunSimsTrials(o, Shard{3, 3}).status().message(),
              HasSubstr("shard index must be < the shard count 3 (got 3)"));
  EXPECT_THAT(RunSimsTrials(o, Shard{0, 0}).status().message(),
              HasSubstr("shard count must be in [1, 1000000] (got 0)"));
}

TEST(ShardedExperiments, UpperBoundShardsGiveTheUnshardedRows) {
  ExperimentOptions o = Small();
  o.n_min = 4;
  o.n_max = 10;
  o.trials = 3;
  absl::StatusOr<std::vector<UpperBoundRow>> whole = RunUpperBoundExperiment(o);
  ASSERT_TRUE(whole.ok()) << whole.status();
  std::vector<UpperBoundTrial> all;
  for (uint32_t i = 0; i < 3; ++i) {
    absl::StatusOr<std::vector<UpperBoundTrial>> part = RunUpperBoundTrials(o, Shard{i, 3});
    ASSERT_TRUE(part.ok()) << part.status();
    all.insert(all.begin(), part->begin(), part->end());
  }
  absl::StatusOr<std::vector<UpperBoundRow>> merged = SummariseUpperBound(o, all);
  ASSERT_TRUE(merged.ok()) << merged.status();
  EXPECT_TRUE(SameRows(*merged, *whole));
}

TEST(SimsExperiment, ExactIsNeverBeaten) {
  absl::StatusOr<std::vector<SimsRow>> rows = RunSimsExperiment(Small());
  ASSERT_TRUE(rows.ok());
  for (const SimsRow& r : *rows) {
    EXPECT_GE(r.exact.mean, r.seq_grec.mean * (1 - 1e-12)) << r.n;
    EXPECT_GE(r.exact.mean, r.random_sampling.mean * (1 - 1e-12)) << r.n;
    EXPECT_GE(r.exact.mean, r.greedy.mean * (1 - 1e-12)) << r.n;
  }
}

// Each trial's heuristic total is at most EXACT's, so "optimal in every trial" holds
// exactly when the means agree, and a count short of the trials leaves a gap in the mean.
// This ties the counts to the totals they were computed from (and can fail either way).
TEST(SimsExperiment, OptimalCountsAgreeWithTheMeans) {
  ExperimentOptions o = Small();
  o.n_min = 2;
  o.n_max = 14;
  o.n_step = 4;
  absl::StatusOr<std::vector<SimsRow>> rows = RunSimsExperiment(o);
  ASSERT_TRUE(rows.ok()) << rows.status();
  int short_of_all = 0;
  for (const SimsRow& r : *rows) {
    const auto check = [&](const char* name, uint32_t count, const Stat& s) {
      const bool means_agree = std::abs(s.mean - r.exact.mean) <= 1e-9 * r.exact.mean;
      EXPECT_EQ(count == o.trials, means_agree) << name << " n=" << r.n << " count=" << count
                                                << " mean=" << s.mean << " exact=" << r.exact.mean;
      if (count < o.trials) {
        ++short_of_all;
        EXPECT_LT(s.mean, r.exact.mean) << name << " n=" << r.n;
      }
    };
    check("SEQ_GREC", r.seq_grec_optimal, r.seq_grec);
    check("RANDOM_SAMPLING", r.random_sampling_optimal, r.random_sampling);
    check("GREEDY", r.greedy_optimal, r.greedy);
  }
  // The instances are hard enough that some heuristic misses the optimum somewhere, so
  // both directions of the equivalence are exercised.
  EXPECT_GT(short_of_all, 0);
  // n = 2: 2^2 = 4 assignments, ~60 samples: random sampling finds the optimum.
  EXPECT_EQ((*rows)[0].random_sampling_optimal, 6u);
}

TEST(UpperBoundExperiment, IsReproducibleAndToursMatchSimulation) {
  ExperimentOptions o = Small();
  o.n_min = 4;
  o.n_max = 40;
  o.n_step = 18;
  std::size_t calls = 0, last_total = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    last_total = total;
    EXPECT_EQ(done, calls);
  };
  absl::StatusOr<std::vector<UpperBoundRow>> a = RunUpperBoundExperiment(o);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(calls, 18u);
  EXPECT_EQ(last_total, 18u);
  o.progress = nullptr;
  absl::StatusOr<std::vector<UpperBoundRow>> b = RunUpperBoundExperiment(o);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(Key(*a), Key(*b));
  for (const UpperBoundRow& r : *a) {
    EXPECT_LT(r.max_rel_sim_gap, 1e-9);
    EXPECT_GE(r.bound_argmax, r.bound_star);
    EXPECT_GT(r.random_nmax.mean, 0.0);
  }
}

// The fixed-choice bound is the theorem with the flags' values (checked against
// ComputeUpperBound directly); the instance bound ignores them and is positive.
TEST(UpperBoundExperiment, FixedBoundTakesTheOptionsAndInstanceBoundIgnoresThem) {
  ExperimentOptions o = Small();
  o.n_min = 10;
  o.n_max = 20;
  o.n_step = 10;
  absl::StatusOr<std::vector<UpperBoundRow>> base = RunUpperBoundExperiment(o);
  ASSERT_TRUE(base.ok()) << base.status();
  o.area_max = 30.0;
  o.area_min = 70.0;
  o.delta_x = 2.0;
  o.delta_y = -5.0;
  absl::StatusOr<std::vector<UpperBoundRow>> moved = RunUpperBoundExperiment(o);
  ASSERT_TRUE(moved.ok()) << moved.status();
  ASSERT_EQ(base->size(), moved->size());
  for (std::size_t i = 0; i < base->size(); ++i) {
    const UpperBoundRow& r = (*moved)[i];
    UpperBoundParams p;
    p.n = r.n;
    p.u_min = o.u_min;
    p.u_max = o.u_max;
    p.area_max = 30.0;
    p.area_min = 70.0;
    p.delta_x = 2.0;
    p.delta_y = -5.0;
    absl::StatusOr<UpperBoundResult> want = ComputeUpperBound(p, std::nullopt, false);
    ASSERT_TRUE(want.ok()) << want.status();
    EXPECT_EQ(r.n_max_argmax, want->at_argmax.n_max);
    EXPECT_NEAR(r.bound_argmax, want->at_argmax.total, 1e-12 * want->at_argmax.total);
    EXPECT_NE(r.bound_star, (*base)[i].bound_star);
    EXPECT_EQ(r.instance_bound.mean, (*base)[i].instance_bound.mean);
    EXPECT_EQ(r.random_nmax.mean, (*base)[i].random_nmax.mean);
    EXPECT_GT(r.instance_bound.min, 0.0);
    EXPECT_LE(r.over_instance_bound, o.trials);
  }
}

TEST(Experiments, RejectBadOptionsNamingTheField) {
  ExperimentOptions o = Small();
  o.n_max = 1;
  absl::Status s = RunSimsExperiment(o).status();
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument,
                          HasSubstr("n_max must be >= n_min (got n_min=2, n_max=1)")));
  o = Small();
  o.trials = 0;
  EXPECT_THAT(RunSimsExperiment(o).status().message(), HasSubstr("trials must be >= 1 (got 0)"));
  o = Small();
  o.side = -1;
  EXPECT_THAT(RunUpperBoundExperiment(o).status().message(),
              HasSubstr("side must be finite and > 0 (got -1)"));
  o = Small();
  o.n_min = 1;
  EXPECT_THAT(RunUpperBoundExperiment(o).status().message(),
              HasSubstr("n_min must be >= 2 for the upper bound (got 1)"));
  o = Small();
  o.seq_grec_max_passes = 0;
  EXPECT_THAT(RunSimsExperiment(o).status().message(),
              HasSubstr("seq_grec_max_passes must be >= 1 (got 0)"));
  o = Small();
  o.area_min = -2;
  EXPECT_THAT(RunUpperBoundExperiment(o).status().message(),
              HasSubstr("area_min must be finite and >= 0 (0: side^2) (got -2)"));
  o = Small();
  o.interrupt = [] { return absl::CancelledError("stop"); };
  EXPECT_THAT(RunUpperBoundExperiment(o).status(),
              StatusIs(absl::StatusCode::kCancelled, ::testing::_));
}

}  // namespace
}  // namespace evasion
