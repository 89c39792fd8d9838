// SPDX-License-Identifier: Apache-2.0
// Runs the real `evasion path` binary: JSON and TSPLIB input (same answer), stdin, a fixed
// end, Held-Karp-optimal answers on small sets checked against brute force, lengths checked
// against a recomputation from the printed order, the generator's output piped in with a
// time limit, the table format, and exit 2 with one stderr line for each kind of bad input.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "tests/cli/cli_test_util.h"

namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;

struct Pt {
  double x, y;
};

using ::evasion::cli_test::Lines;
using ::evasion::cli_test::Result;
using ::evasion::cli_test::RunCli;
using ::evasion::cli_test::Slurp;

// `evasion path` refuses bad input with exit 2.
void ExpectOneLineError(const Result& r, const std::string& substr) {
  ::evasion::cli_test::ExpectOneLineError(r, 2, substr);
}

struct TempDir : ::evasion::cli_test::TempDir {
  TempDir() : ::evasion::cli_test::TempDir("evasion_path_test") {}
};

std::vector<Pt> RandomPoints(uint64_t seed, std::size_t m, double side) {
  std::mt19937_64 rng(seed);
  std::vector<Pt> pts(m);
  for (Pt& p : pts) {
    p.x = side * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    p.y = side * static_cast<double>(rng() >> 11) * 0x1.0p-53;
  }
  return pts;
}

std::string ToJson(const std::vector<Pt>& pts) {
  std::string s = "{\"points\": [";
  char buf[96];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s{\"x\": %.17g, \"y\": %.17g}", i ? ", " : "", pts[i].x,
                  pts[i].y);
    s += buf;
  }
  return s + "]}\n";
}

std::string ToTsplib(const std::vector<Pt>& pts) {
  std::string s = "NAME : test\nTYPE : TSP\nDIMENSION : " + std::to_string(pts.size()) +
                  "\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n";
  char buf[96];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu %.17g %.17g\n", i + 1, pts[i].x, pts[i].y);
    s += buf;
  }
  return s + "EOF\n";
}

struct Answer {
  std::vector<std::size_t> order;
  double length = 0, ratio = 0, seconds = 0, kicks = 0, lemma41 = 0;
};

Answer Parse(const std::string& out) {
  google::protobuf::Struct s;
  Answer a;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(out, &s).ok()) << out;
  const auto& f = s.fields();
  for (const auto& v : f.at("order").list_value().values()) {
    a.order.push_back(static_cast<std::size_t>(v.number_value()));
  }
  a.length = f.at("length").number_value();
  a.ratio = f.at("length_over_sqrt_mA").number_value();
  a.seconds = f.at("seconds").number_value();
  a.kicks = f.at("kicks").number_value();
  a.lemma41 = f.at("lemma41_bound").number_value();
  return a;
}

double Length(const std::vector<Pt>& pts, const std::vector<std::size_t>& order) {
  double l = 0;
  for (std::size_t i = 1; i < order.size(); ++i) {
    l += std::hypot(pts[order[i]].x - pts[order[i - 1]].x, pts[order[i]].y - pts[order[i - 1]].y);
  }
  return l;
}

void ExpectPath(const Answer& a, const std::vector<Pt>& pts, std::size_t start, long end) {
  ASSERT_EQ(a.order.size(), pts.size());
  std::vector<std::size_t> sorted = a.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  EXPECT_EQ(a.order.front(), start);
  if (end >= 0) {
    EXPECT_EQ(a.order.back(), static_cast<std::size_t>(end));
  }
  EXPECT_NEAR(a.length, Length(pts, a.order), 1e-9 * a.length);
}

double BruteForce(const std::vector<Pt>& pts, std::size_t start, long end) {
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i != start && static_cast<long>(i) != end) rest.push_back(i);
  }
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<std::size_t> order{start};
    order.insert(order.end(), rest.begin(), rest.end());
    if (end >= 0) order.push_back(static_cast<std::size_t>(end));
    best = std::min(best, Length(pts, order));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

TEST(CliPath, SmallSetsAreOptimalWithFreeAndFixedEnds) {
  TempDir dir;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const std::vector<Pt> pts = RandomPoints(seed, 8, 10.0);
    const std::string file = dir.Write("p.json", ToJson(pts));
    const std::size_t start = seed % 8;
    const long end = static_cast<long>((seed + 3) % 8);
    Result r = RunCli(dir, "path --input " + file + " --start " + std::to_string(start));
    ASSERT_EQ(r.code, 0) << r.err;
    Answer a = Parse(r.out);
    ExpectPath(a, pts, start, -1);
    EXPECT_NEAR(a.length, BruteForce(pts, start, -1), 1e-9);
    r = RunCli(dir, "path --input " + file + " --start " + std::to_string(start) + " --end " +
                        std::to_string(end));
    ASSERT_EQ(r.code, 0) << r.err;
    a = Parse(r.out);
    ExpectPath(a, pts, start, end);
    EXPECT_NEAR(a.length, BruteForce(pts, start, end), 1e-9);
  }
}

TEST(CliPath, TsplibAndJsonAndStdinGiveTheSameAnswer) {
  TempDir dir;
  const std::vector<Pt> pts = RandomPoints(11, 600, 1000.0);
  const std::string json = dir.Write("p.json", ToJson(pts));
  const std::string tsp = dir.Write("p.tsp", ToTsplib(pts));
  const Result a = RunCli(dir, "path --input " + json + " --start 5 --end 17 --seed 3");
  const Result b = RunCli(dir, "path --input " + tsp + " --start 5 --end 17 --seed 3");
  const Result c = RunCli(dir, "path --input - --start 5 --end 17 --seed 3", tsp);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  const Answer pa = Parse(a.out), pb = Parse(b.out), pc = Parse(c.out);
  ExpectPath(pa, pts, 5, 17);
  EXPECT_EQ(pa.order, pb.order);
  EXPECT_EQ(pb.order, pc.order);
  EXPECT_EQ(pa.length, pb.length);
  // Uniform points: L / sqrt(m A) is near the BHH constant (0.7124 asymptotically, plus a
  // boundary term that is still a few per cent at m = 600).
  EXPECT_GT(pa.ratio, 0.65);
  EXPECT_LT(pa.ratio, 0.85);
}

TEST(CliPath, GeneratorOutputWithATimeLimitAndKickCounts) {
  TempDir dir;
  const std::string gen = dir.Path("g.json");
  ASSERT_EQ(RunCli(dir, "generate --n 3000 --seed 4 --side 1 --out " + gen).code, 0);
  const Result timed = RunCli(dir, "path --input " + gen + " --time-limit 0.5");
  ASSERT_EQ(timed.code, 0) << timed.err;
  const Answer t = Parse(timed.out);
  EXPECT_EQ(t.order.size(), 3000u);
  EXPECT_GT(t.kicks, 0);
  const Result none = RunCli(dir, "path --input " + gen + " --kicks-per-point 0");
  const Result some = RunCli(dir, "path --input " + gen + " --kicks-per-point 2");
  ASSERT_EQ(none.code, 0) << none.err;
  ASSERT_EQ(some.code, 0) << some.err;
  const Answer n = Parse(none.out), s = Parse(some.out);
  EXPECT_EQ(n.kicks, 0);
  EXPECT_EQ(s.kicks, 6000);  // an explicit count is honoured, not capped
  // Kicks are undone unless they shorten the path.
  EXPECT_LE(s.length, n.length + 1e-9);
}

// Lemma 4.1 for the points' bounding box (l its shorter side), computed here from the
// points themselves, and no path the CLI finds is longer.
TEST(CliPath, ReportsLemma41BoundOfTheBoundingBoxAndStaysBelowIt) {
  TempDir dir;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const std::size_t m = 20 + 40 * seed;
    std::vector<Pt> pts = RandomPoints(seed, m, 10.0);
    for (Pt& p : pts) p.y *= 0.25 * static_cast<double>(seed);  // boxes of several shapes
    double xmin = pts[0].x, xmax = xmin, ymin = pts[0].y, ymax = ymin;
    for (const Pt& p : pts) {
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    const double l = std::min(xmax - xmin, ymax - ymin);
    const double h = std::max(xmax - xmin, ymax - ymin);
    const double expected = std::sqrt(2.0 * l * h * static_cast<double>(m)) + h + 2.5 * l;
    const std::string file = dir.Write("p.json", ToJson(pts));
    const Result r = RunCli(dir, "path --input " + file + " --kicks-per-point 1");
    ASSERT_EQ(r.code, 0) << r.err;
    const Answer a = Parse(r.out);
    EXPECT_NEAR(a.lemma41, expected, 1e-9 * expected) << "seed " << seed;
    EXPECT_LT(a.length, a.lemma41) << "seed " << seed;
  }
}

TEST(CliPath, TableFormat) {
  TempDir dir;
  const std::string file = dir.Write("p.json", ToJson(RandomPoints(2, 20, 5.0)));
  const Result r = RunCli(dir, "path --format table --input " + file + " --start 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("length/sqrt(mA)"));
  EXPECT_THAT(r.out, HasSubstr("point"));
  EXPECT_GE(Lines(r.out), 9 + 2 + 20);
}

TEST(CliPath, BadInputExitsTwoWithOneLine) {
  TempDir dir;
  const std::string good = dir.Write("good.json", ToJson(RandomPoints(3, 5, 1.0)));
  ExpectOneLineError(RunCli(dir, "path --input " + dir.Write("a.json", "{\"pts\": []}")),
                     "\"points\"");
  ExpectOneLineError(
      RunCli(dir, "path --input " + dir.Write("b.json", "{\"points\": [{\"x\": 1}]}")),
      "points[0].y must be a number");
  ExpectOneLineError(RunCli(dir, "path --input " + dir.Write("c.json", "{\"points\": [")),
                     "not valid JSON");
  ExpectOneLineError(RunCli(dir, "path --input " + dir.Write("d.txt", "hello\n")), "neither JSON");
  ExpectOneLineError(RunCli(dir, "path --input " + dir.Write("e.json", "{\"points\": []}")),
                     "no points");
  ExpectOneLineError(
      RunCli(dir, "path --input " +
                      dir.Write("f.tsp", "EDGE_WEIGHT_TYPE : ATT\nNODE_COORD_SECTION\n1 0 0\n")),
      "EDGE_WEIGHT_TYPE must be EUC_2D (got 'ATT'");
  ExpectOneLineError(
      RunCli(dir, "path --input " +
                      dir.Write("g.tsp", "DIMENSION : 3\nNODE_COORD_SECTION\n1 0 0\n2 1 1\n")),
      "DIMENSION is 3 but NODE_COORD_SECTION has 2");
  ExpectOneLineError(
      RunCli(dir, "path --input " + dir.Write("h.tsp", "NODE_COORD_SECTION\n1 0 zero\n")),
      "line 2 must be 'id x y'");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --start 5"),
                     "--start must be < the number of points (5, got 5)");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --end 9"),
                     "--end must be < the number of points (5, got 9)");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --start 2 --end 2"),
                     "--end must differ from --start");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --time-limit -1"),
                     "--time-limit must be in (0, 86400]");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --kicks-per-point 101"),
                     "--kicks-per-point must be in [0, 100] (got 101)");
  ExpectOneLineError(RunCli(dir, "path --input " + good + " --time-limit 1 --kicks-per-point 2"),
                     "exclude each other");
  ExpectOneLineError(RunCli(dir, "path --input " + dir.Path("missing.json")), "cannot open");
}

}  // namespace
