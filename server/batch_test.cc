// SPDX-License-Identifier: Apache-2.0
// ComputeStrategyBatch: the flow control (BatchWindow) against a brute-force model under
// seeded random completion orders, and the gRPC stream in process against a real
// EvasionServer on loopback: order, error items with their BadRequest field, the count
// limit, the deadline of an idle stream, and the items' metrics.
#include <algorithm>
#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "api/handlers.h"
#include "evasion/v1/evasion.grpc.pb.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "prometheus/metric_family.h"
#include "server/batch_window.h"
#include "server/metrics.h"
#include "server/request_log.h"
#include "server/server.h"
#include "server/server_test_util.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;

TEST(BatchWindow, HoldsAtMostReadAheadAndAnswersInOrderUnderRandomCompletions) {
  std::mt19937_64 rng(1221);
  for (int trial = 0; trial < 200; ++trial) {
    const int read_ahead = 1 + static_cast<int>(rng() % 8);
    const int64_t total = static_cast<int64_t>(rng() % 60);
    BatchWindow w(read_ahead, 1'000'000);
    // The model: which indices were added and completed, and the next one to take.
    std::vector<bool> completed;
    std::vector<int64_t> pending;  // added, not completed
    std::vector<int64_t> taken;
    int64_t model_next_take = 0;
    while (static_cast<int64_t>(taken.size()) < total) {
      const bool add = w.CanRead() && w.added() < total && (pending.empty() || rng() % 2 == 0);
      if (add) {
        const absl::StatusOr<int64_t> i = w.Add();
        ASSERT_TRUE(i.ok());
        ASSERT_EQ(*i, static_cast<int64_t>(completed.size()));
        completed.push_back(false);
        pending.push_back(*i);
        if (w.added() == total) w.Close();
      } else if (!pending.empty()) {
        const std::size_t k = rng() % pending.size();
        w.Complete(pending[k]);
        completed[static_cast<std::size_t>(pending[k])] = true;
        pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(k));
      }
      while (const std::optional<int64_t> t = w.TakeNext()) taken.push_back(*t);
      // Brute force: everything completed from the model's head on is taken.
      while (model_next_take < static_cast<int64_t>(completed.size()) &&
             completed[static_cast<std::size_t>(model_next_take)]) {
        ++model_next_take;
      }
      ASSERT_EQ(static_cast<int64_t>(taken.size()), model_next_take);
      ASSERT_LE(w.Held(), read_ahead);
      ASSERT_EQ(w.Held(), static_cast<int>(w.added() - model_next_take));
    }
    for (int64_t i = 0; i < total; ++i) ASSERT_EQ(taken[static_cast<std::size_t>(i)], i);
    EXPECT_TRUE(w.Drained() || total == 0);
  }
}

TEST(BatchWindow, TheItemPastMaxItemsClosesItNamingTheFlag) {
  BatchWindow w(4, 2);
  ASSERT_TRUE(w.Add().ok());
  ASSERT_TRUE(w.Add().ok());
  const absl::StatusOr<int64_t> third = w.Add();
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(third.status().message(), HasSubstr("at most 2 items (--batch-max-items)"));
  EXPECT_FALSE(w.CanRead());
  EXPECT_FALSE(w.Drained());  // two items still held
  w.Complete(1);
  EXPECT_FALSE(w.TakeNext().has_value());  // 0 first
  w.Complete(0);
  EXPECT_EQ(w.TakeNext(), 0);
  EXPECT_EQ(w.TakeNext(), 1);
  EXPECT_TRUE(w.Drained());
}

// A real server on loopback and a stream on it.
class BatchStreamTest : public ::testing::Test {
 protected:
  void Start(int64_t max_items, int64_t default_deadline_ms = 0) {
    ServerOptions o = testing::TestOptions();
    o.batch_read_ahead = 3;
    o.batch_max_items = max_items;
    o.grpc_default_deadline_ms = default_deadline_ms;
    server_ = testing::StartServer(o);
    ASSERT_FALSE(HasFailure());  // StartServer checks logging and Start
    stub_ = v1::EvasionService::NewStub(grpc::CreateChannel(
        "127.0.0.1:" + std::to_string(server_->grpc_port()), grpc::InsecureChannelCredentials()));
  }

  static v1::ComputeStrategyRequest Scenario(int i) {
    v1::ComputeStrategyRequest r;
    r.set_u_max(0.3 + 0.1 * (i % 5));
    r.set_u_min(0.2);
    for (int k = 0; k < 1 + i % 4; ++k) {
      v1::Point* p = r.add_evaders();
      p->set_x(1.0 + k + 0.01 * i);
      p->set_y(2.0 - k);
    }
    return r;
  }

  double Items(const std::string& code) const {
    double total = 0;
    for (const prometheus::MetricFamily& f : server_->metrics().registry()->Collect()) {
      if (f.name != "evasion_batch_items_total") continue;
      for (const prometheus::ClientMetric& m : f.metric) {
        bool match = false;
        for (const auto& l : m.label) match |= l.name == "code" && l.value == code;
        if (match) total += m.counter.value;
      }
    }
    return total;
  }

  std::unique_ptr<EvasionServer> server_;
  std::unique_ptr<v1::EvasionService::Stub> stub_;
};

TEST_F(BatchStreamTest, AnswersEveryItemInOrderWithAnErrorItemNamingTheField) {
  Start(1000);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto stream = stub_->ComputeStrategyBatch(&ctx);
  constexpr int kItems = 200;
  constexpr int kBad = 77;
  for (int i = 0; i < kItems; ++i) {
    v1::ComputeStrategyRequest r = Scenario(i);
    if (i == kBad) r.set_u_min(0.95);  // u_min > u_max: invalid
    ASSERT_TRUE(stream->Write(r));
  }
  ASSERT_TRUE(stream->WritesDone());
  v1::ComputeStrategyBatchItem item;
  int read = 0;
  while (stream->Read(&item)) {
    ASSERT_EQ(item.index(), static_cast<uint64_t>(read));
    // The other way: the same scenario through the unary call.
    if (read == kBad) {
      ASSERT_TRUE(item.has_error());
      EXPECT_EQ(item.error().code(), grpc::StatusCode::INVALID_ARGUMENT);
      ASSERT_EQ(item.error().details_size(), 1);
      google::rpc::BadRequest bad;
      ASSERT_TRUE(item.error().details(0).UnpackTo(&bad));
      ASSERT_EQ(bad.field_violations_size(), 1);
      EXPECT_EQ(bad.field_violations(0).field(), "u_min");
    } else {
      ASSERT_TRUE(item.has_result()) << read << ": " << item.error().message();
      grpc::ClientContext unary;
      v1::ComputeStrategyResponse expected;
      ASSERT_TRUE(stub_->ComputeStrategy(&unary, Scenario(read), &expected).ok());
      v1::ComputeStrategyResponse got = item.result();
      got.clear_compute_seconds();  // the one field that differs between two runs
      expected.clear_compute_seconds();
      EXPECT_EQ(got.SerializeAsString(), expected.SerializeAsString()) << read;
    }
    ++read;
  }
  EXPECT_EQ(read, kItems);
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_EQ(Items("OK"), kItems - 1);
  EXPECT_EQ(Items("INVALID_ARGUMENT"), 1);
}

TEST_F(BatchStreamTest, TheItemPastTheLimitEndsTheCallAfterTheHeldItems) {
  Start(5);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto stream = stub_->ComputeStrategyBatch(&ctx);
  for (int i = 0; i < 8; ++i) stream->Write(Scenario(i));  // the last ones may fail: ended
  stream->WritesDone();
  v1::ComputeStrategyBatchItem item;
  int read = 0;
  while (stream->Read(&item)) {
    EXPECT_EQ(item.index(), static_cast<uint64_t>(read++));
    EXPECT_TRUE(item.has_result());
  }
  EXPECT_EQ(read, 5);
  const grpc::Status s = stream->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("--batch-max-items"));
}

TEST_F(BatchStreamTest, AnIdleStreamEndsAtTheServersDeadline) {
  Start(1000, /*default_deadline_ms=*/300);
  grpc::ClientContext ctx;  // no deadline of its own: the server's default applies
  auto stream = stub_->ComputeStrategyBatch(&ctx);
  ASSERT_TRUE(stream->Write(Scenario(1)));
  v1::ComputeStrategyBatchItem item;
  ASSERT_TRUE(stream->Read(&item));
  EXPECT_TRUE(item.has_result());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(stream->Read(&item));  // the client sends nothing more and never closes
  const grpc::Status s = stream->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

}  // namespace
}  // namespace evasion::server
