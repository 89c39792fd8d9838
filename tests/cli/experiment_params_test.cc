// SPDX-License-Identifier: Apache-2.0
// `evasion experiment sims|upperbound` against the real binary: every model parameter is a
// flag, changes the result where the model says it must, and is written into every row of
// the CSV (docs/experiments.md, "Parameters").
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/cli/cli_test_util.h"

namespace evasion::cli_test {
namespace {

using ::testing::HasSubstr;

// The CSV as rows of column -> text; fails the test when a row has the wrong width.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& text) {
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) {
    ADD_FAILURE() << "empty CSV";
    return rows;
  }
  const std::vector<std::string> header = absl::StrSplit(lines[0], ',');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = absl::StrSplit(lines[i], ',');
    EXPECT_EQ(cells.size(), header.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

double Num(const std::map<std::string, std::string>& row, const std::string& col) {
  double v = 0.0;
  EXPECT_TRUE(row.count(col) == 1 && absl::SimpleAtod(row.at(col), &v)) << col;
  return v;
}

// Runs `evasion experiment KIND ARGS --out-dir D` and returns KIND.csv's rows.
std::vector<std::map<std::string, std::string>> RunExperiment(const TempDir& dir,
                                                              const std::string& kind,
                                                              const std::string& args) {
  const Result r = RunCli(dir, "experiment " + kind + " " + args + " --out-dir " + dir.Path("o"));
  EXPECT_EQ(r.code, 0) << r.err;
  return ReadCsv(Slurp(dir / ("o/" + kind + ".csv")));
}

// Every row carries the same value of each parameter column.
void ExpectParams(const std::vector<std::map<std::string, std::string>>& rows,
                  const std::map<std::string, std::string>& want) {
  ASSERT_FALSE(rows.empty());
  for (const auto& row : rows) {
    for (const auto& [col, value] : want) {
      ASSERT_EQ(row.count(col), 1u) << "no column " << col;
      EXPECT_EQ(row.at(col), value) << "column " << col << " of n=" << row.at("n");
    }
  }
}

constexpr char kRange[] = "--n-min 6 --n-max 10 --n-step 2";
constexpr char kSims[] = "--n-min 6 --n-max 10 --n-step 2 --trials 6";

TEST(ExperimentParams, SimsWritesItsDefaultsIntoEveryRow) {
  TempDir dir;
  ExpectParams(RunExperiment(dir, "sims", kSims), {{"pursuit", "manhattan"},
                                                   {"u_min", "0.1"},
                                                   {"u_max", "0.5"},
                                                   {"side", "10"},
                                                   {"delta", "0.1"},
                                                   {"seq_grec_passes", "2"},
                                                   {"trials", "6"},
                                                   {"seed", "1"}});
}

// Each flag appears in its column and moves the totals (EXACT's mean at n = 10).
TEST(ExperimentParams, SimsFlagsChangeTheResultAndAreRecorded) {
  TempDir dir;
  const double base = Num(RunExperiment(dir, "sims", kSims)[2], "exact_mean");
  struct Case {
    std::string flags, column, value;
  };
  const Case cases[] = {{"--pursuit euclidean", "pursuit", "euclidean"},
                        {"--u-min 0.2 --u-max 0.8", "u_max", "0.8"},
                        {"--side 20", "side", "20"},
                        {"--area 400", "side", "20"},
                        {"--seed 9", "seed", "9"},
                        {"--trials 7", "trials", "7"}};  // with kRange, not kSims
  for (const Case& c : cases) {
    SCOPED_TRACE(c.flags);
    const std::string base_flags = c.column == "trials" ? kRange : kSims;
    const auto rows = RunExperiment(dir, "sims", base_flags + " " + c.flags);
    ExpectParams(rows, {{c.column, c.value}});
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_GT(std::abs(Num(rows[2], "exact_mean") / base - 1.0), 1e-6);
  }
  // delta sets RANDOM_SAMPLING's sample count ceil(10 n ln(2/delta)): 10 * 10 * ln 200.
  const auto rows = RunExperiment(dir, "sims", std::string(kSims) + " --delta 0.01");
  ExpectParams(rows, {{"delta", "0.01"}});
  EXPECT_EQ(rows[2].at("samples"), "530");
}

// The pass limit is recorded; the result does not depend on it from one pass on, as
// docs/paper-notes.md proves ("a second pass always reproduces the first").
TEST(ExperimentParams, SeqGrecPassesIsRecordedAndOnePassIsAFixedPoint) {
  TempDir dir;
  const auto one =
      RunExperiment(dir, "sims", std::string(kSims) + " --seq-grec-passes 1 --u-max 0.8");
  const auto five =
      RunExperiment(dir, "sims", std::string(kSims) + " --seq-grec-passes 5 --u-max 0.8");
  ExpectParams(one, {{"seq_grec_passes", "1"}});
  ExpectParams(five, {{"seq_grec_passes", "5"}});
  ASSERT_EQ(one.size(), five.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].at("seq_grec_mean"), five[i].at("seq_grec_mean"));
  }
}

TEST(ExperimentParams, BadSimsFlagsAreOneLineErrors) {
  TempDir dir;
  ExpectOneLineError(RunCli(dir, "experiment sims --pursuit taxi --out-dir " + dir.Path("o")), 2,
                     "--pursuit must be one of manhattan, euclidean (got 'taxi')");
  ExpectOneLineError(RunCli(dir, "experiment sims --seq-grec-passes 0 --out-dir " + dir.Path("o")),
                     2, "seq_grec_max_passes must be >= 1 (got 0)");
  ExpectOneLineError(RunCli(dir, "experiment upperbound --area-max -1 --out-dir " + dir.Path("o")),
                     2, "area_max must be finite and >= 0");
}

constexpr char kBound[] = "--n-min 10 --n-max 30 --n-step 10 --trials 8";

// The fixed-choice bound takes --delta-x/--delta-y/--area-max/--area-min; the instance
// bound takes its values from each trial, so those flags leave it (and the tours) alone.
TEST(ExperimentParams, UpperBoundFixedAndInstanceBounds) {
  TempDir dir;
  const auto base = RunExperiment(dir, "upperbound", kBound);
  ExpectParams(base, {{"u_min", "0.1"},
                      {"u_max", "0.5"},
                      {"side", "10"},
                      {"area_max", "100"},
                      {"area_min", "100"},
                      {"delta_x", "0"},
                      {"delta_y", "0"},
                      {"kicks", "1"},
                      {"trials", "8"},
                      {"seed", "1"}});
  const auto moved =
      RunExperiment(dir, "upperbound",
                    std::string(kBound) + " --delta-x 3 --delta-y -4 --area-max 50 --area-min 80");
  ExpectParams(moved,
               {{"area_max", "50"}, {"area_min", "80"}, {"delta_x", "3"}, {"delta_y", "-4"}});
  ASSERT_EQ(base.size(), 3u);
  ASSERT_EQ(moved.size(), 3u);
  for (std::size_t i = 0; i < base.size(); ++i) {
    SCOPED_TRACE(base[i].at("n"));
    EXPECT_NE(base[i].at("bound_star"), moved[i].at("bound_star"));
    EXPECT_EQ(base[i].at("instance_bound_mean"), moved[i].at("instance_bound_mean"));
    EXPECT_EQ(base[i].at("random_mean"), moved[i].at("random_mean"));
    EXPECT_GT(Num(base[i], "instance_bound_mean"), 0.0);
    EXPECT_LE(Num(base[i], "trials_over_instance_bound"), 8.0);
  }
  // The instance bound scales with the side like every time in the model (exactly, up
  // to rounding: the same draws, every length times 2).
  const auto twice = RunExperiment(dir, "upperbound", std::string(kBound) + " --side 20");
  ExpectParams(twice, {{"side", "20"}, {"area_max", "400"}});
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_NEAR(Num(twice[i], "instance_bound_mean") / Num(base[i], "instance_bound_mean"), 2.0,
                1e-6);
  }
}

// The crossover map: the winner columns follow from the ratio columns, the cells of each
// range are `experiment sims`'s rows, and the side changes nothing (scale invariance).
TEST(ExperimentParams, CrossoverIsScaleInvariant) {
  TempDir dir;
  const auto cells = RunExperiment(dir, "crossover",
                                   "--speeds 0.2:0.8 0.4:0.6 --sides 10 100 --n-max 12 --trials 8");
  ASSERT_EQ(cells.size(), 2u * 2u * 6u);
  ExpectParams(cells, {{"pursuit", "manhattan"},
                       {"trials", "8"},
                       {"seed", "1"},
                       {"delta", "0.1"},
                       {"seq_grec_passes", "2"}});
  for (std::size_t i = 0; i < 12; ++i) {
    const auto& a = cells[i];
    const auto& b = cells[i + 12];
    EXPECT_EQ(a.at("side"), "10");
    EXPECT_EQ(b.at("side"), "100");
    for (const char* col : {"u_min", "u_max", "n", "seq_grec_ratio", "random_sampling_ratio",
                            "greedy_ratio", "seq_vs_random", "greedy_vs_seq"}) {
      EXPECT_EQ(a.at(col), b.at(col)) << col << " at n=" << a.at("n");
    }
    const double seq = Num(a, "seq_grec_ratio"), rs = Num(a, "random_sampling_ratio");
    if (std::abs(seq - rs) > 1e-5) {
      EXPECT_EQ(a.at("seq_vs_random"), seq > rs ? "seq_grec" : "random_sampling");
    }
  }
  const auto sims =
      RunExperiment(dir, "sims", "--u-min 0.4 --u-max 0.6 --side 100 --n-max 12 --trials 8");
  ASSERT_EQ(sims.size(), 6u);
  for (std::size_t i = 0; i < sims.size(); ++i) {
    const auto& cell = cells[18 + i];
    ASSERT_EQ(cell.at("u_min"), "0.4");
    EXPECT_EQ(cell.at("trials_seq_grec_optimal"), sims[i].at("trials_seq_grec_optimal"));
    EXPECT_NEAR(Num(cell, "random_sampling_ratio"),
                Num(sims[i], "random_sampling_mean") / Num(sims[i], "exact_mean"), 1e-6);
  }
  ExpectOneLineError(RunCli(dir, "experiment crossover --speeds 0.5 --out-dir " + dir.Path("o")), 2,
                     "--speeds values must look like U_MIN:U_MAX");
  ExpectOneLineError(
      RunCli(dir, "experiment crossover --speeds 0.6:0.2 --out-dir " + dir.Path("o")), 2,
      "--speeds 0.6:0.2: ");
}

// The tsp CSV carries Lemma 4.1's bound (sqrt(2 m) + 3.5 in the unit square, per sqrt(m))
// beside the measured path lengths, which stay below it.
TEST(ExperimentParams, TspWritesLemma41BoundAboveTheMeasuredPaths) {
  TempDir dir;
  const auto rows = RunExperiment(dir, "tsp", "--m 2 50 2000");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    const double m = Num(r, "m");
    EXPECT_NEAR(Num(r, "lemma41_bound_per_sqrt_mA"), (std::sqrt(2 * m) + 3.5) / std::sqrt(m), 1e-5)
        << "m=" << m;
    EXPECT_LT(Num(r, "final_per_sqrt_mA"), Num(r, "lemma41_bound_per_sqrt_mA")) << "m=" << m;
    if (m > 12) {  // the heuristic (Held-Karp below) improves on its construction
      EXPECT_LE(Num(r, "final_per_sqrt_mA"), Num(r, "greedy_per_sqrt_mA")) << "m=" << m;
    }
  }
  EXPECT_EQ(rows[0].at("lemma41_bound_per_sqrt_mA"), "3.88909");  // (2 + 3.5) / sqrt(2)
}

}  // namespace
}  // namespace evasion::cli_test
