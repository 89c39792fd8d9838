// SPDX-License-Identifier: Apache-2.0
// Server flags: every limit flag reaches api::Limits, and Validate() names the flag.
#include "server/options.h"

#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

ServerOptions Parse(std::vector<std::string> args) {
  ServerOptions o;
  CLI::App app;
  AddFlags(app, &o);
  args.insert(args.begin(), "evasion-server");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return o;
}

TEST(ServerOptions, DefaultsAreValidAndMatchTheIssue) {
  const ServerOptions o = Parse({});
  EXPECT_TRUE(o.Validate().ok());
  EXPECT_EQ(o.grpc_port, 50051);
  EXPECT_EQ(o.http_port, 8080);
  EXPECT_EQ(o.metrics_port, 9464);
  EXPECT_EQ(o.limits.max_exhaustive_n, 24);
  EXPECT_GE(o.ResolvedWorkers(), 2);
}

TEST(ServerOptions, LimitFlagsReachTheHandlerLimits) {
  const ServerOptions o = Parse(
      {"--max-evaders",       "7",    "--max-exhaustive-n", "10",  "--max-sampling-work",   "1000",
       "--max-bound-n",       "99",   "--max-tour-points",  "55",  "--max-seq-grec-passes", "3",
       "--max-message-bytes", "5000", "--http-deadline-ms", "123", "--drain-seconds",       "1.5",
       "--workers",           "3"});
  EXPECT_EQ(o.limits.max_evaders, 7u);
  EXPECT_EQ(o.limits.max_exhaustive_n, 10);
  EXPECT_EQ(o.limits.max_sampling_work, 1000u);
  EXPECT_EQ(o.limits.max_bound_n, 99u);
  EXPECT_EQ(o.limits.max_tour_points, 55u);
  EXPECT_EQ(o.limits.max_seq_grec_passes, 3u);
  EXPECT_EQ(o.max_message_bytes, 5000);
  EXPECT_EQ(o.http_deadline_ms, 123);
  EXPECT_DOUBLE_EQ(o.drain_seconds, 1.5);
  EXPECT_EQ(o.ResolvedWorkers(), 3);
  EXPECT_TRUE(o.Validate().ok());
}

TEST(ServerOptions, ZeroResolvesToTheMachineAndTheHttpDeadline) {
  ServerOptions o;
  EXPECT_EQ(o.ResolvedGrpcDefaultDeadlineMs(), o.http_deadline_ms);
  EXPECT_GE(o.ResolvedMaxQueuedBytes(), int64_t{64} << 20);
  EXPECT_GE(o.ResolvedGrpcMemoryBytes(), int64_t{256} << 20);
  o = Parse({"--grpc-default-deadline-ms", "1234", "--max-queued-bytes", "8388608",
             "--grpc-memory-bytes", "33554432"});
  EXPECT_TRUE(o.Validate().ok());
  EXPECT_EQ(o.ResolvedGrpcDefaultDeadlineMs(), 1234);
  EXPECT_EQ(o.ResolvedMaxQueuedBytes(), 8388608);
  EXPECT_EQ(o.ResolvedGrpcMemoryBytes(), 33554432);
  EXPECT_FALSE(Parse({}).grpc_accept_compression);
  EXPECT_TRUE(Parse({"--grpc-accept-compression"}).grpc_accept_compression);
}

TEST(ServerOptions, ValidateNamesTheFlag) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  for (const Case& c : std::vector<Case>{
           {{"--grpc-port", "70000"}, "--grpc-port must be in [0, 65535] (got 70000)"},
           {{"--http-port", "-2"}, "--http-port"},
           {{"--log-format", "xml"}, "--log-format must be json or text (got xml)"},
           {{"--log-level", "loud"}, "--log-level"},
           {{"--max-message-bytes", "10"}, "--max-message-bytes"},
           {{"--drain-seconds", "-1"}, "--drain-seconds"},
           {{"--http-deadline-ms", "0"}, "--http-deadline-ms"},
           {{"--max-deadline-ms", "10", "--http-deadline-ms", "20"}, "--max-deadline-ms"},
           {{"--http-max-body-bytes-in-flight", "1000"},
            "--http-max-body-bytes-in-flight must be 0 (auto) or in [--max-message-bytes = "
            "4194304, 2^40] (got 1000)"},
           {{"--max-exhaustive-n", "41"}, "max_exhaustive_n"},
           {{"--grpc-default-deadline-ms", "700000"},
            "--grpc-default-deadline-ms must be in [0, --max-deadline-ms = 600000] (got 700000)"},
           {{"--max-queued-bytes", "1000"},
            "--max-queued-bytes must be 0 (auto) or >= --max-message-bytes = 4194304"},
           {{"--grpc-memory-bytes", "1000"}, "--grpc-memory-bytes must be 0 (auto) or >= 16777216"},
           {{"--listener-check-interval-ms", "50"}, "--listener-check-interval-ms"},
           {{"--listener-check-failures", "0"},
            "--listener-check-failures must be in [1, 1000]"}}) {
    const absl::Status s = Parse(c.args).Validate();
    EXPECT_THAT(s, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.needle))) << c.needle;
  }
}

}  // namespace
}  // namespace evasion::server
