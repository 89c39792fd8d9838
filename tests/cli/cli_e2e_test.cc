// SPDX-License-Identifier: Apache-2.0
// Runs the real `evasion` binary: exit codes 0/1/2 with exactly one stderr line and empty
// stdout on error, generate determinism, a well-formed SVG with one intercept marker per
// evader, tables, and identical answers in-process and through a real evasion-server.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "api/json.h"
#include "evasion/v1/evasion.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/cli/cli_test_util.h"

namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;

using ::evasion::cli_test::ExpectOneLineError;
using ::evasion::cli_test::Lines;
using ::evasion::cli_test::Result;
using ::evasion::cli_test::RunCli;
using ::evasion::cli_test::Slurp;
using ::evasion::cli_test::TempDir;

constexpr char kRequest[] =
    R"({"pursuer":{"x":0,"y":0},"evaders":[{"x":3,"y":4},{"x":-2,"y":1},{"x":5,"y":-3}],)"
    R"("u_min":0.2,"u_max":0.6})";

TEST(Cli, StrategyPrintsTheResponseAsJson) {
  TempDir dir;
  const Result r = RunCli(dir, "strategy --input " + dir.Write("req.json", kRequest));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  evasion::v1::ComputeStrategyResponse resp;
  ASSERT_TRUE(evasion::api::ParseJson(r.out, &resp).ok()) << r.out;
  EXPECT_EQ(resp.intercepts_size(), 3);
  EXPECT_EQ(resp.algorithm_used(), evasion::v1::ALGORITHM_EXACT);
  EXPECT_TRUE(resp.proven_optimal());
  EXPECT_GT(resp.total_time(), 0.0);
  EXPECT_EQ(Lines(r.out), 1);  // compact JSON, one line
}

TEST(Cli, ReadsStdinForDash) {
  TempDir dir;
  const std::string file = dir.Write("req.json", kRequest);
  const Result a = RunCli(dir, "strategy --input -", file);
  const Result b = RunCli(dir, "strategy --input " + file);
  ASSERT_EQ(a.code, 0) << a.err;
  evasion::v1::ComputeStrategyResponse ra, rb;
  ASSERT_TRUE(evasion::api::ParseJson(a.out, &ra).ok());
  ASSERT_TRUE(evasion::api::ParseJson(b.out, &rb).ok());
  EXPECT_EQ(ra.total_time(), rb.total_time());
}

TEST(Cli, PrettyAndTableFormats) {
  TempDir dir;
  const std::string file = dir.Write("req.json", kRequest);
  const Result pretty = RunCli(dir, "strategy --pretty --input " + file);
  ASSERT_EQ(pretty.code, 0) << pretty.err;
  EXPECT_GT(Lines(pretty.out), 10);
  EXPECT_THAT(pretty.out, HasSubstr("\"total_time\": "));
  const Result table = RunCli(dir, "strategy --format table --input " + file);
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("evader"));
  EXPECT_THAT(table.out, HasSubstr("stage_time"));
  EXPECT_THAT(table.out, HasSubstr("total_time"));
  EXPECT_THAT(table.out, HasSubstr("algorithm_used   EXACT"));
  // Header, rule, three intercepts, blank, totals.
  EXPECT_GE(Lines(table.out), 2 + 3 + 1 + 4);
}

TEST(Cli, InterceptTimeEvaluatesGivenSpeeds) {
  TempDir dir;
  // Pursuer (0,0), evader (3,4) at 0.5: 3 + (4 + 1.5)/0.5 = 14.
  const Result r =
      RunCli(dir, "intercept-time --input " +
                      dir.Write("t.json", R"({"evaders":[{"x":3,"y":4}],"speeds":[0.5]})"));
  ASSERT_EQ(r.code, 0) << r.err;
  evasion::v1::InterceptTimeResponse resp;
  ASSERT_TRUE(evasion::api::ParseJson(r.out, &resp).ok());
  EXPECT_NEAR(resp.total_time(), 14.0, 1e-12);
}

TEST(Cli, BadInputExitsTwoWithOneLine) {
  TempDir dir;
  struct Case {
    std::string args;
    std::string json;  // written to the input file when not empty
    std::string substr;
  } cases[] = {
      {"strategy", "{", "not valid JSON for evasion.v1.ComputeStrategyRequest"},
      {"strategy", R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":0.9,"colour":1})", "colour"},
      {"strategy", R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":1.2})",
       "u_max must be < 1 (got 1.2)"},
      {"strategy", R"({"evaders":[{"x":1,"y":"NaN"}],"u_min":0.1,"u_max":0.9})",
       "evaders[0].y must be finite"},
      {"strategy", R"({"evaders":[],"u_min":0.1,"u_max":0.9})", "evaders must contain"},
      {"strategy", R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":0.9,"delta":2})",
       "delta must be in (0, 1)"},
      {"intercept-time", R"({"evaders":[{"x":1,"y":1}],"speeds":[0.5,0.5]})",
       "speeds must have one entry per evader"},
      {"intercept-time", R"({"evaders":[{"x":1,"y":1}],"speeds":[0.5],"u_min":0.1,"u_max":0.4})",
       "speeds[0] must be in [u_min, u_max]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args + " " + c.json);
    const Result r = RunCli(dir, c.args + " --input " + dir.Write("bad.json", c.json));
    ExpectOneLineError(r, 2, c.substr);
  }
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
  TempDir dir;
  const std::string file = dir.Write("req.json", kRequest);
  const std::pair<std::string, std::string> cases[] = {
      {"", "subcommand"},
      {"frobnicate", "unknown subcommand 'frobnicate' (one of: strategy"},
      {"strategy --input x extra", "extra"},
      {"strategy", "--input"},
      {"strategy --input " + file + " --format xml", "--format"},
      {"strategy --input " + file + " --timeout 0", "--timeout must be in"},
      {"strategy --input " + file + " --server nohost", "--server must be HOST:PORT"},
      {"strategy --input /nonexistent/req.json", "cannot open '/nonexistent/req.json'"},
      {"generate --n abc", "--n"},
      {"generate --n 0", "--n must be in [1,"},
      {"generate --n -3", "--n must be in [1, 10000000] (got -3)"},
      {"generate --n 3 --seed -1", "--seed: must be in 0 .. 2^64-1 (got -1)"},
      {"generate --n 3 --u-min 0.5 --u-max 0.4", "u_min must be < u_max"},
      {"generate --n 3 --algorithm fastest", "--algorithm must be one of"},
      {"generate --n 3 --format table", "--format table is not available for generate"},
      {"health", "health needs --server"},
  };
  for (const auto& [args, substr] : cases) {
    SCOPED_TRACE(args);
    ExpectOneLineError(RunCli(dir, args), 2, substr);
  }
}

TEST(Cli, HelpExitsZero) {
  TempDir dir;
  const Result r = RunCli(dir, "--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("strategy"));
  EXPECT_THAT(r.out, HasSubstr("generate"));
}

TEST(Cli, OtherFailuresExitOneWithOneLine) {
  TempDir dir;
  std::string many = R"({"u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_EXHAUSTIVE","evaders":[)";
  for (int i = 0; i < 30; ++i) many += (i ? "," : "") + std::string(R"({"x":1,"y":1})");
  many += "]}";
  ExpectOneLineError(RunCli(dir, "strategy --input " + dir.Write("many.json", many)), 1,
                     "evaders: 30 exceeds the limit of 24 for EXHAUSTIVE");

  // A 2^22 search cannot finish within a microsecond; the core polls the deadline.
  std::string slow = R"({"u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_EXHAUSTIVE","evaders":[)";
  for (int i = 0; i < 22; ++i) {
    slow += (i ? "," : "") + std::string(R"({"x":)") + std::to_string(i % 3) + R"(,"y":1})";
  }
  slow += "]}";
  ExpectOneLineError(
      RunCli(dir, "strategy --timeout 0.000001 --input " + dir.Write("slow.json", slow)), 1,
      "deadline");

  // Nothing listens on port 1 of loopback.
  ExpectOneLineError(RunCli(dir, "strategy --timeout 2 --server 127.0.0.1:1 --input " +
                                     dir.Write("req.json", kRequest)),
                     1, "");
  ExpectOneLineError(RunCli(dir, "health --timeout 2 --server 127.0.0.1:1"), 1, "");
}

TEST(Cli, OverflowIsBadInputNeverInf) {
  TempDir dir;
  std::string req = R"({"speeds":[)";
  std::string ev;
  for (int i = 0; i < 400; ++i) {
    req += (i ? "," : "") + std::string(i % 2 == 0 ? "0.99" : "0.01");
    ev += (i ? "," : "") + std::string(R"({"x":)") + std::to_string(i % 2) + R"(,"y":0})";
  }
  req += R"(],"evaders":[)" + ev + "]}";
  const Result r = RunCli(dir, "intercept-time --input " + dir.Write("big.json", req));
  ExpectOneLineError(r, 2, "exceeds the range of double");
}

TEST(Cli, GenerateIsDeterministicForASeed) {
  TempDir dir;
  const Result a = RunCli(dir, "generate --n 40 --seed 11 --side 50 --u-min 0.2 --u-max 0.7");
  const Result b = RunCli(dir, "generate --n 40 --seed 11 --side 50 --u-min 0.2 --u-max 0.7");
  const Result c = RunCli(dir, "generate --n 40 --seed 12 --side 50 --u-min 0.2 --u-max 0.7");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  evasion::v1::ComputeStrategyRequest req;
  ASSERT_TRUE(evasion::api::ParseJson(a.out, &req).ok());
  EXPECT_EQ(req.evaders_size(), 40);
  EXPECT_EQ(req.u_min(), 0.2);
  for (const auto& p : req.evaders()) {
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE(p.x(), 50.0);
  }
  // The generated request is accepted as is, by every algorithm.
  for (const char* algorithm : {"greedy", "seq-grec", "random-sampling", "exact"}) {
    const Result g = RunCli(dir, std::string("generate --n 12 --seed 5 --algorithm ") + algorithm +
                                     " --out " + (dir / "g.json").string());
    ASSERT_EQ(g.code, 0) << g.err;
    EXPECT_EQ(g.out, "");
    const Result s = RunCli(dir, "strategy --input " + (dir / "g.json").string());
    EXPECT_EQ(s.code, 0) << algorithm << ": " << s.err;
  }
}

int CountInterceptMarkers(const TempDir& dir, const fs::path& svg) {
  const std::string script =
      "import sys, xml.etree.ElementTree as ET\n"
      "root = ET.parse(sys.argv[1]).getroot()\n"
      "assert root.tag == '{http://www.w3.org/2000/svg}svg', root.tag\n"
      "print(sum(1 for e in root.iter('{http://www.w3.org/2000/svg}circle')\n"
      "          if e.get('class') == 'intercept'))\n";
  const std::string py = dir.Write("count.py", script);
  FILE* pipe =
      popen((std::string(EVASION_PYTHON) + " " + py + " " + svg.string() + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[256] = {0};
  std::string out;
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  const int status = pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "SVG did not parse: " << out;
    return -1;
  }
  return std::atoi(out.c_str());
}

TEST(Cli, RenderWritesAWellFormedSvgWithOneMarkerPerEvader) {
  TempDir dir;
  for (const char* pursuit : {"manhattan", "euclidean"}) {
    SCOPED_TRACE(pursuit);
    const Result g = RunCli(dir, std::string("generate --n 17 --seed 3 --pursuit ") + pursuit +
                                     " --out " + (dir / "r.json").string());
    ASSERT_EQ(g.code, 0) << g.err;
    const Result r = RunCli(
        dir, "render --input " + (dir / "r.json").string() + " --out " + (dir / "r.svg").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(CountInterceptMarkers(dir, dir / "r.svg"), 17);
    const std::string svg = Slurp(dir / "r.svg");
    EXPECT_THAT(svg, HasSubstr("total time: "));
    EXPECT_THAT(svg, HasSubstr("algorithm: EXACT"));
  }
  ExpectOneLineError(RunCli(dir, "render --input " + dir.Write("bad.json", "{}") + " --out " +
                                     (dir / "x.svg").string()),
                     2, "evaders must contain");
  EXPECT_FALSE(fs::exists(dir / "x.svg"));
}

TEST(Cli, RenderDrawsEachPursuersPathInItsOwnColour) {
  TempDir dir;
  const std::string req = dir.Write(
      "plan.json", R"({"pursuers":[{"x":0,"y":0},{"x":20,"y":0},{"x":10,"y":-30}],)"
                   R"("evaders":[{"x":1,"y":2},{"x":-2,"y":1},{"x":19,"y":3},{"x":22,"y":-1},)"
                   R"({"x":2,"y":-3},{"x":18,"y":1}],"u_min":0.2,"u_max":0.4})");
  const Result r = RunCli(dir, "render --input " + req + " --out " + (dir / "p.svg").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CountInterceptMarkers(dir, dir / "p.svg"), 6);
  const std::string svg = Slurp(dir / "p.svg");
  EXPECT_THAT(svg, HasSubstr("makespan: "));
  // One path per pursuer that has evaders, each with its own stroke colour.
  std::vector<std::string> colours;
  for (std::size_t at = svg.find("class=\"pursuer-path\""); at != std::string::npos;
       at = svg.find("class=\"pursuer-path\"", at + 1)) {
    const std::size_t c = svg.find("stroke=\"", at);
    colours.push_back(svg.substr(c, 16));
  }
  const Result plan = RunCli(dir, "plan --input " + req);
  ASSERT_EQ(plan.code, 0) << plan.err;
  evasion::v1::PlanCaptureResponse response;
  ASSERT_TRUE(evasion::api::ParseJson(plan.out, &response).ok());
  std::size_t busy = 0;
  for (const auto& p : response.plans()) busy += p.order_size() > 0 ? 1 : 0;
  EXPECT_EQ(colours.size(), busy);
  EXPECT_GE(busy, 2u);
  std::sort(colours.begin(), colours.end());
  EXPECT_EQ(std::unique(colours.begin(), colours.end()), colours.end());
}

// ---- Against the real server ----

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string bin = EVASION_SERVER_BIN;
    if (bin.empty()) GTEST_SKIP() << "evasion-server is not part of this build";
    ASSERT_TRUE(fs::exists(bin)) << bin;
    const int grpc = FreePort(), http = FreePort(), metrics = FreePort();
    ASSERT_GT(grpc, 0);
    target_ = "127.0.0.1:" + std::to_string(grpc);
    const std::string log = (dir_ / "server.log").string();
    pid_ = fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      const std::string g = std::to_string(grpc), h = std::to_string(http),
                        m = std::to_string(metrics);
      execl(bin.c_str(), bin.c_str(), "--grpc-port", g.c_str(), "--http-port", h.c_str(),
            "--metrics-port", m.c_str(), "--bind-address", "127.0.0.1",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    // Bounded wait for SERVING: at most 100 tries over ~20 s.
    for (int i = 0; i < 100; ++i) {
      const Result h = RunCli(dir_, "health --timeout 0.2 --server " + target_);
      if (h.code == 0) return;
      int status;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL() << "server exited: " << Slurp(dir_ / "server.log");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    FAIL() << "server never became healthy: " << Slurp(dir_ / "server.log");
  }

  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      for (int i = 0; i < 200 && waitpid(pid_, &status, WNOHANG) == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (waitpid(pid_, &status, WNOHANG) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
      }
    }
  }

  TempDir dir_;
  std::string target_;
  pid_t pid_ = -1;
};

template <typename Response>
std::string WithoutComputeSeconds(const std::string& json) {
  Response r;
  EXPECT_TRUE(evasion::api::ParseJson(json, &r).ok()) << json;
  r.clear_compute_seconds();
  return evasion::api::ToJson(r);
}

TEST_F(ServerTest, HealthReportsServing) {
  const Result r = RunCli(dir_, "health --server " + target_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(R"("status":"SERVING")"));
  const Result s = RunCli(dir_, "health --service evasion.v1.EvasionService --server " + target_);
  EXPECT_EQ(s.code, 0) << s.err;
}

TEST_F(ServerTest, StrategyIsTheSameInProcessAndRemote) {
  for (const char* algorithm : {"exact", "seq-grec", "greedy", "random-sampling", "exhaustive"}) {
    for (const char* pursuit : {"manhattan", "euclidean"}) {
      SCOPED_TRACE(std::string(algorithm) + " " + pursuit);
      const std::string file = (dir_ / "g.json").string();
      ASSERT_EQ(RunCli(dir_, std::string("generate --n 14 --seed 21 --algorithm ") + algorithm +
                                 " --pursuit " + pursuit + " --out " + file)
                    .code,
                0);
      const Result local = RunCli(dir_, "strategy --input " + file);
      const Result remote = RunCli(dir_, "strategy --server " + target_ + " --input " + file);
      ASSERT_EQ(local.code, 0) << local.err;
      ASSERT_EQ(remote.code, 0) << remote.err;
      EXPECT_EQ(WithoutComputeSeconds<evasion::v1::ComputeStrategyResponse>(local.out),
                WithoutComputeSeconds<evasion::v1::ComputeStrategyResponse>(remote.out));
    }
  }
}

TEST_F(ServerTest, InterceptTimeIsTheSameInProcessAndRemote) {
  const std::string file =
      dir_.Write("t.json", R"({"pursuer":{"x":1,"y":-2},"evaders":[{"x":3,"y":4},{"x":-1,"y":0}],)"
                           R"("speeds":[0.3,0.7],"pursuit":"PURSUIT_EUCLIDEAN"})");
  const Result local = RunCli(dir_, "intercept-time --input " + file);
  const Result remote = RunCli(dir_, "intercept-time --input " + file + " --server " + target_);
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  EXPECT_EQ(WithoutComputeSeconds<evasion::v1::InterceptTimeResponse>(local.out),
            WithoutComputeSeconds<evasion::v1::InterceptTimeResponse>(remote.out));
  const Result table =
      RunCli(dir_, "intercept-time --format table --input " + file + " --server " + target_);
  EXPECT_EQ(table.code, 0);
  EXPECT_THAT(table.out, HasSubstr("total_time"));
}

TEST_F(ServerTest, ErrorsAreTheSameInProcessAndRemote) {
  const std::string cases[] = {
      R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":1.2})",
      R"({"evaders":[],"u_min":0.1,"u_max":0.9})",
      R"({"evaders":[{"x":1,"y":"Infinity"}],"u_min":0.1,"u_max":0.9})",
      R"({"evaders":[{"x":1,"y":1}],"u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_RANDOM_SAMPLING","delta":1.5})",
  };
  for (const std::string& json : cases) {
    SCOPED_TRACE(json);
    const std::string file = dir_.Write("bad.json", json);
    const Result local = RunCli(dir_, "strategy --input " + file);
    const Result remote = RunCli(dir_, "strategy --server " + target_ + " --input " + file);
    ExpectOneLineError(local, 2, "");
    ExpectOneLineError(remote, 2, "");
    EXPECT_EQ(local.err, remote.err);
  }
  // ResourceExhausted (exit 1) both ways.
  std::string many = R"({"u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_EXHAUSTIVE","evaders":[)";
  for (int i = 0; i < 30; ++i) many += (i ? "," : "") + std::string(R"({"x":1,"y":1})");
  many += "]}";
  const std::string file = dir_.Write("many.json", many);
  const Result local = RunCli(dir_, "strategy --input " + file);
  const Result remote = RunCli(dir_, "strategy --server " + target_ + " --input " + file);
  ExpectOneLineError(local, 1, "exceeds the limit of 24 for EXHAUSTIVE");
  ExpectOneLineError(remote, 1, "exceeds the limit of 24 for EXHAUSTIVE");
}

TEST_F(ServerTest, DeadlineGivesTheSameErrorInProcessAndRemote) {
  // 2^24 assignments x 24 stages take far longer than 50 ms on any machine.
  std::string slow = R"({"u_min":0.1,"u_max":0.9,"algorithm":"ALGORITHM_EXHAUSTIVE","evaders":[)";
  for (int i = 0; i < 24; ++i) {
    slow += (i ? "," : "") + std::string(R"({"x":)") + std::to_string(i % 3) + R"(,"y":1})";
  }
  slow += "]}";
  const std::string file = dir_.Write("slow.json", slow);
  const Result local = RunCli(dir_, "strategy --timeout 0.05 --input " + file);
  const Result remote =
      RunCli(dir_, "strategy --timeout 0.05 --server " + target_ + " --input " + file);
  ExpectOneLineError(local, 1, "deadline of 0.05 s (--timeout) exceeded");
  ExpectOneLineError(remote, 1, "deadline");
  // The server stays healthy afterwards (the computation was abandoned, not crashed).
  EXPECT_EQ(RunCli(dir_, "health --server " + target_).code, 0);
}

TEST_F(ServerTest, UpperBoundAndCaptureTourAreTheSameInProcessAndRemote) {
  const std::string bound =
      dir_.Write("ub.json", R"({"n":20,"u_min":0.1,"u_max":0.5,"area":100,"delta_x":1,"delta_y":1,)"
                            R"("include_curve":true})");
  Result local = RunCli(dir_, "upper-bound --input " + bound);
  Result remote = RunCli(dir_, "upper-bound --server " + target_ + " --input " + bound);
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  EXPECT_EQ(WithoutComputeSeconds<evasion::v1::UpperBoundResponse>(local.out),
            WithoutComputeSeconds<evasion::v1::UpperBoundResponse>(remote.out));

  const std::string tour =
      dir_.Write("ct.json", R"({"pursuer":{"x":0,"y":0},"evaders":[{"x":3,"y":4},{"x":-2,"y":1},)"
                            R"({"x":5,"y":-3},{"x":1,"y":1}],"u_min":0.2,"u_max":0.6,)"
                            R"("fast":[true,false,true,false]})");
  local = RunCli(dir_, "capture-tour --input " + tour);
  remote = RunCli(dir_, "capture-tour --server " + target_ + " --input " + tour);
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  EXPECT_EQ(WithoutComputeSeconds<evasion::v1::CaptureTourResponse>(local.out),
            WithoutComputeSeconds<evasion::v1::CaptureTourResponse>(remote.out));
  // --time-limit reaches the handler both ways: a bad value is the same one-line error
  // naming the request field, a good one the same (exact, 2-point groups) answer.
  const Result untimed = local;
  local = RunCli(dir_, "capture-tour --time-limit -1 --input " + tour);
  remote = RunCli(dir_, "capture-tour --time-limit -1 --server " + target_ + " --input " + tour);
  ExpectOneLineError(local, 2, "time_limit_seconds must be in [0, 86400] (got -1)");
  EXPECT_EQ(local.err, remote.err);
  EXPECT_EQ(local.code, remote.code);
  const Result timed = RunCli(dir_, "capture-tour --time-limit 0.5 --input " + tour);
  ASSERT_EQ(timed.code, 0) << timed.err;
  EXPECT_EQ(WithoutComputeSeconds<evasion::v1::CaptureTourResponse>(timed.out),
            WithoutComputeSeconds<evasion::v1::CaptureTourResponse>(untimed.out));

  const std::string bad = dir_.Write("bad.json", R"({"n":1,"u_min":0.1,"u_max":0.5,"area":100})");
  local = RunCli(dir_, "upper-bound --input " + bad);
  remote = RunCli(dir_, "upper-bound --server " + target_ + " --input " + bad);
  ExpectOneLineError(local, 2, "n");
  EXPECT_EQ(local.err, remote.err);
  EXPECT_EQ(local.code, remote.code);
}

TEST_F(ServerTest, PlanIsTheSameInProcessAndRemote) {
  const std::string req = dir_.Write(
      "plan.json", R"({"pursuers":[{"x":0,"y":0},{"x":6,"y":-2}],"evaders":[{"x":3,"y":4},)"
                   R"({"x":-2,"y":1},{"x":5,"y":-3},{"x":1,"y":1},{"x":7,"y":2},{"x":-4,"y":-1}],)"
                   R"("u_min":0.2,"u_max":0.6,"speeds":[0.2,0.3,0.4,0.5,0.6,0.25]})");
  auto strip = [](const std::string& json) {
    evasion::v1::PlanCaptureResponse r;
    EXPECT_TRUE(evasion::api::ParseJson(json, &r).ok()) << json;
    r.clear_compute_seconds();
    r.clear_construction_seconds();
    r.clear_search_seconds();
    r.clear_exact_seconds();
    return evasion::api::ToJson(r);
  };
  Result local = RunCli(dir_, "plan --input " + req);
  Result remote = RunCli(dir_, "plan --server " + target_ + " --input " + req);
  ASSERT_EQ(local.code, 0) << local.err;
  ASSERT_EQ(remote.code, 0) << remote.err;
  EXPECT_EQ(strip(local.out), strip(remote.out));
  evasion::v1::PlanCaptureResponse r;
  ASSERT_TRUE(evasion::api::ParseJson(local.out, &r).ok());
  EXPECT_EQ(r.plans_size(), 2);
  EXPECT_TRUE(r.proven_optimal());
  EXPECT_GE(r.worst_case_ratio(), 1.0);

  const Result table = RunCli(dir_, "plan --format table --server " + target_ + " --input " + req);
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("makespan"));
  EXPECT_THAT(table.out, HasSubstr("worst_case_ratio"));
  EXPECT_THAT(table.out, HasSubstr("pursuer 1:"));

  const std::string bad = dir_.Write(
      "plan_bad.json", R"({"pursuers":[],"evaders":[{"x":1,"y":1}],"u_min":0.2,"u_max":0.6})");
  local = RunCli(dir_, "plan --input " + bad);
  remote = RunCli(dir_, "plan --server " + target_ + " --input " + bad);
  ExpectOneLineError(local, 2, "pursuers");
  EXPECT_EQ(local.err, remote.err);
  EXPECT_EQ(local.code, remote.code);
  const std::string speeds = dir_.Write(
      "plan_speeds.json",
      R"({"pursuers":[{"x":0,"y":0}],"evaders":[{"x":1,"y":1},{"x":2,"y":2}],"u_min":0.2,)"
      R"("u_max":0.6,"speeds":[0.3]})");
  ExpectOneLineError(RunCli(dir_, "plan --server " + target_ + " --input " + speeds), 2, "speeds");
}

TEST_F(ServerTest, RenderThroughTheServerMatchesInProcess) {
  const std::string req = (dir_ / "r.json").string();
  ASSERT_EQ(RunCli(dir_, "generate --n 9 --seed 4 --out " + req).code, 0);
  const Result a = RunCli(dir_, "render --input " + req + " --out " + (dir_ / "a.svg").string());
  const Result b = RunCli(dir_, "render --server " + target_ + " --input " + req + " --out " +
                                    (dir_ / "b.svg").string());
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(Slurp(dir_ / "a.svg"), Slurp(dir_ / "b.svg"));
  EXPECT_EQ(CountInterceptMarkers(dir_, dir_ / "b.svg"), 9);
}

}  // namespace
