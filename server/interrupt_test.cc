// SPDX-License-Identifier: Apache-2.0
// CallControl -> Interrupt, and the compute pool a queued call waits in.
#include "server/interrupt.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/compute_pool.h"

namespace evasion::server {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

TEST(CheckCall, OkWithoutDeadlineOrCancellation) { EXPECT_TRUE(CheckCall(CallControl{}).ok()); }

TEST(CheckCall, PastDeadlineIsDeadlineExceededNamingTheDeadline) {
  CallControl c;
  c.deadline = Clock::now() - std::chrono::milliseconds(1);
  c.deadline_ms = 50;
  const absl::Status s = CheckCall(c);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("50 ms")));
}

TEST(CheckCall, ClientGoneIsCancelled) {
  CallControl c;
  c.client_gone = [] { return true; };
  EXPECT_THAT(CheckCall(c), StatusIs(absl::StatusCode::kCancelled, ::testing::_));
}

TEST(CheckCall, ClientGoneJustBeforeTheDeadlineIsADeadline) {
  CallControl c;
  c.deadline = Clock::now() + std::chrono::milliseconds(20);
  c.deadline_ms = 50;
  c.deadline_slack = std::chrono::milliseconds(50);
  c.client_gone = [] { return true; };
  const absl::Status s = CheckCall(c);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("client timed out")));
  c.deadline = Clock::now() + std::chrono::seconds(60);
  EXPECT_THAT(CheckCall(c), StatusIs(absl::StatusCode::kCancelled, ::testing::_));
}

TEST(CheckCall, AbortWinsOverDeadlineAndCancellation) {
  std::atomic<bool> abort{true};
  CallControl c;
  c.abort = &abort;
  c.deadline = Clock::now() - std::chrono::milliseconds(1);
  c.client_gone = [] { return true; };
  const absl::Status s = CheckCall(c);
  EXPECT_THAT(s, StatusIs(absl::StatusCode::kUnavailable, HasSubstr("shutting down")));
}

TEST(DeadlineAfter, IsCappedAtTheMaximum) {
  const auto before = Clock::now();
  const auto d = DeadlineAfter(1'000'000, 100);
  EXPECT_LE(d, Clock::now() + std::chrono::milliseconds(100));
  EXPECT_GE(d, before + std::chrono::milliseconds(100));
}

// A job that blocks its worker until Release(); records the status it was called with.
class Probe {
 public:
  ComputePool::Job Blocking() {
    return [this](const CallControl&, const absl::Status& s) {
      std::unique_lock<std::mutex> lock(mu_);
      statuses_.push_back(s);
      cv_.notify_all();
      cv_.wait(lock, [this] { return released_; });
    };
  }
  ComputePool::Job Recording() {
    return [this](const CallControl&, const absl::Status& s) {
      std::lock_guard<std::mutex> lock(mu_);
      statuses_.push_back(s);
      cv_.notify_all();
    };
  }
  void Release() {
    std::lock_guard<std::mutex> lock(mu_);
    released_ = true;
    cv_.notify_all();
  }
  // Waits (at most 10 s) until `n` jobs have been called; returns their statuses.
  std::vector<absl::Status> WaitFor(std::size_t n) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::seconds(10), [&] { return statuses_.size() >= n; });
    return statuses_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<absl::Status> statuses_;
  bool released_ = false;
};

// Polls (at most 10 s) until the pool's slot can be taken inline; releases it again.
bool SlotBecomesFree(ComputePool& pool) {
  for (int i = 0; i < 1000; ++i) {
    if (pool.TryTakeSlot()) {
      pool.ReleaseSlot();
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ComputePool, QueuedCallGivesUpAtItsDeadline) {
  Probe p;
  ComputePool pool(1, 4);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking()).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);
  CallControl c;
  c.deadline = DeadlineAfter(30, 1000);
  c.deadline_ms = 30;
  ASSERT_TRUE(pool.Submit(std::move(c), p.Recording()).ok());
  // Ends while the only worker is still busy: the watcher, not a worker, ends it.
  const auto statuses = p.WaitFor(2);
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses[1].code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(statuses[1].message(), HasSubstr("30 ms"));
  p.Release();
}

TEST(ComputePool, QueuedCallLeavesWhenClientGoes) {
  Probe p;
  ComputePool pool(1, 4);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking()).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);
  auto gone = std::make_shared<std::atomic<bool>>(false);
  CallControl c;
  c.client_gone = [gone] { return gone->load(); };
  ASSERT_TRUE(pool.Submit(std::move(c), p.Recording()).ok());
  gone->store(true);
  const auto statuses = p.WaitFor(2);
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses[1].code(), absl::StatusCode::kCancelled);
  p.Release();
}

TEST(ComputePool, FreedWorkerRunsTheQueuedCall) {
  Probe p;
  ComputePool pool(1, 4);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking()).ok());
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());
  EXPECT_EQ(p.WaitFor(1).size(), 1u);
  p.Release();
  const auto statuses = p.WaitFor(2);
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_TRUE(statuses[1].ok()) << statuses[1];
}

TEST(ComputePool, SlotTakenInlineCountsAgainstTheWorkers) {
  Probe p;
  ComputePool pool(1, 1);
  ASSERT_TRUE(pool.TryTakeSlot());   // the caller computes on its own thread
  EXPECT_FALSE(pool.TryTakeSlot());  // the only slot is held
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());  // waits for the slot
  CallControl c;
  ComputePool::Job refused = p.Recording();
  EXPECT_EQ(pool.Submit(std::move(c), std::move(refused)).code(), absl::StatusCode::kUnavailable);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(p.WaitFor(0).size(), 0u);  // not run while the inline caller holds the slot
  pool.ReleaseSlot();
  const auto statuses = p.WaitFor(1);
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_TRUE(statuses[0].ok());
  // Nobody waits now: the slot can be taken inline again.
  EXPECT_TRUE(SlotBecomesFree(pool));
}

TEST(ComputePool, PastMaxQueuedIsRefusedAtOnceWithUnavailable) {
  Probe p;
  ComputePool pool(1, 2);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking()).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);  // the worker is busy, nobody waits yet
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());
  CallControl c;
  ComputePool::Job third = p.Recording();
  const absl::Status refused = pool.Submit(std::move(c), std::move(third));
  EXPECT_EQ(refused.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(refused.message(), HasSubstr("--max-queued = 2"));
  EXPECT_THAT(refused.message(), HasSubstr("--workers = 1"));
  // A refused job is handed back to the caller, never run by the pool.
  ASSERT_TRUE(static_cast<bool>(third));
  p.Release();
  const auto statuses = p.WaitFor(3);
  EXPECT_EQ(statuses.size(), 3u);
  for (const auto& s : statuses) EXPECT_TRUE(s.ok()) << s;
}

// A job frees its slot before it answers its client (Dispatcher::Submit), so a client that
// sends its next call on the answer finds room although the worker has not returned yet.
TEST(ComputePool, SlotReleasedByItsJobAdmitsTheNextCallBeforeTheJobReturns) {
  ComputePool pool(1, 0);
  std::promise<void> answered;
  std::promise<void> finish;
  std::shared_future<void> finish_f = finish.get_future().share();
  ASSERT_TRUE(pool.Submit(CallControl{},
                          [&](const CallControl&, const absl::Status&) {
                            pool.ReleaseSlot();
                            pool.ReleaseSlot();  // a second release frees nothing more
                            answered.set_value();
                            finish_f.wait();
                          })
                  .ok());
  answered.get_future().wait();
  Probe p;
  EXPECT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());
  CallControl c;
  ComputePool::Job refused = p.Recording();
  EXPECT_EQ(pool.Submit(std::move(c), std::move(refused)).code(),
            absl::StatusCode::kUnavailable);  // the one slot, not two
  finish.set_value();
  const auto statuses = p.WaitFor(1);
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_TRUE(statuses[0].ok()) << statuses[0];
  EXPECT_TRUE(SlotBecomesFree(pool));
}

// gRPC calls may queue CallControl::extra_queued beyond max_queued (a connection's
// health headroom); HTTP calls (0) may not.
TEST(ComputePool, ExtraQueuedAdmitsThatManyMoreCallsOfItsTransport) {
  Probe p;
  ComputePool pool(1, 1);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking()).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording()).ok());  // the one queued
  CallControl http;
  ComputePool::Job refused = p.Recording();
  EXPECT_EQ(pool.Submit(std::move(http), std::move(refused)).code(),
            absl::StatusCode::kUnavailable);
  for (int i = 0; i < 2; ++i) {
    CallControl grpc;
    grpc.extra_queued = 2;
    EXPECT_TRUE(pool.Submit(std::move(grpc), p.Recording()).ok()) << i;
  }
  CallControl third;
  third.extra_queued = 2;
  ComputePool::Job over = p.Recording();
  const absl::Status s = pool.Submit(std::move(third), std::move(over));
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(s.message(), HasSubstr("--max-queued = 1 (+2 for gRPC)"));
  p.Release();
  EXPECT_EQ(p.WaitFor(4).size(), 4u);
}

TEST(ComputePool, PastMaxQueuedBytesIsRefusedNamingTheFlagAndFreedAsCallsLeave) {
  Probe p;
  ComputePool pool(1, 100, 1000);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking(), 10).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);  // taken by the worker: no longer waiting
  EXPECT_EQ(pool.queued_bytes(), 0);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording(), 600).ok());
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Recording(), 400).ok());  // exactly the budget
  EXPECT_EQ(pool.queued_bytes(), 1000);
  ComputePool::Job refused = p.Recording();
  const absl::Status s = pool.Submit(CallControl{}, std::move(refused), 1);
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(s.message(), HasSubstr("--max-queued-bytes = 1000"));
  EXPECT_THAT(s.message(), HasSubstr("already hold 1000 bytes"));
  ASSERT_TRUE(static_cast<bool>(refused));  // handed back, never run
  // The calls that ran gave their bytes back: a call of the whole budget fits again.
  p.Release();
  EXPECT_EQ(p.WaitFor(3).size(), 3u);
  for (int i = 0; i < 1000 && pool.queued_bytes() != 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(pool.queued_bytes(), 0);
  EXPECT_TRUE(pool.Submit(CallControl{}, p.Recording(), 1000).ok());
  EXPECT_EQ(p.WaitFor(4).size(), 4u);
}

TEST(ComputePool, QueuedCallEndedByTheWatcherReturnsItsBytes) {
  Probe p;
  ComputePool pool(1, 100, 100);
  ASSERT_TRUE(pool.Submit(CallControl{}, p.Blocking(), 0).ok());
  ASSERT_EQ(p.WaitFor(1).size(), 1u);
  CallControl c;
  c.deadline = DeadlineAfter(20, 1000);
  c.deadline_ms = 20;
  ASSERT_TRUE(pool.Submit(std::move(c), p.Recording(), 100).ok());
  EXPECT_EQ(pool.queued_bytes(), 100);
  const auto statuses = p.WaitFor(2);  // the watcher ends it while the worker is busy
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses[1].code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_EQ(pool.queued_bytes(), 0);
  EXPECT_TRUE(pool.Submit(CallControl{}, p.Recording(), 100).ok());
  p.Release();
  EXPECT_EQ(p.WaitFor(3).size(), 3u);
}

}  // namespace
}  // namespace evasion::server
