// CallControl -> Interrupt, and the compute slots a queued call waits for.
#include "server/interrupt.h"

#include <thread>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/dispatch.h"

namespace evasion::server {
namespace {

using ::testing::HasSubstr;

TEST(CheckCall, OkWithoutDeadlineOrCancellation) {
  EXPECT_TRUE(CheckCall(CallControl{}).ok());
}

TEST(CheckCall, PastDeadlineIsDeadlineExceededNamingTheDeadline) {
  CallControl c;
  c.deadline = Clock::now() - std::chrono::milliseconds(1);
  c.deadline_ms = 50;
  const absl::Status s = CheckCall(c);
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(s.message()), HasSubstr("50 ms"));
}

TEST(CheckCall, ClientGoneIsCancelled) {
  CallControl c;
  c.client_gone = [] { return true; };
  EXPECT_EQ(CheckCall(c).code(), absl::StatusCode::kCancelled);
}

TEST(CheckCall, ClientGoneJustBeforeTheDeadlineIsADeadline) {
  CallControl c;
  c.deadline = Clock::now() + std::chrono::milliseconds(20);
  c.deadline_ms = 50;
  c.deadline_slack = std::chrono::milliseconds(50);
  c.client_gone = [] { return true; };
  const absl::Status s = CheckCall(c);
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_THAT(std::string(s.message()), HasSubstr("client timed out"));
  c.deadline = Clock::now() + std::chrono::seconds(60);
  EXPECT_EQ(CheckCall(c).code(), absl::StatusCode::kCancelled);
}

TEST(CheckCall, AbortWinsOverDeadlineAndCancellation) {
  std::atomic<bool> abort{true};
  CallControl c;
  c.abort = &abort;
  c.deadline = Clock::now() - std::chrono::milliseconds(1);
  c.client_gone = [] { return true; };
  const absl::Status s = CheckCall(c);
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(std::string(s.message()), HasSubstr("shutting down"));
}

TEST(MakeInterrupt, SeesCancellationThatHappensLater) {
  auto gone = std::make_shared<std::atomic<bool>>(false);
  CallControl c;
  c.client_gone = [gone] { return gone->load(); };
  const Interrupt interrupt = MakeInterrupt(c);
  EXPECT_TRUE(interrupt().ok());
  gone->store(true);
  EXPECT_EQ(interrupt().code(), absl::StatusCode::kCancelled);
}

TEST(DeadlineAfter, IsCappedAtTheMaximum) {
  const auto before = Clock::now();
  const auto d = DeadlineAfter(1'000'000, 100);
  EXPECT_LE(d, Clock::now() + std::chrono::milliseconds(100));
  EXPECT_GE(d, before + std::chrono::milliseconds(100));
}

TEST(ComputeSlots, QueuedCallGivesUpAtItsDeadline) {
  ComputeSlots slots(1);
  ASSERT_TRUE(slots.Acquire(CallControl{}).ok());
  CallControl c;
  c.deadline = DeadlineAfter(30, 1000);
  c.deadline_ms = 30;
  EXPECT_EQ(slots.Acquire(c).code(), absl::StatusCode::kDeadlineExceeded);
  slots.Release();
  EXPECT_TRUE(slots.Acquire(CallControl{}).ok());
  slots.Release();
}

TEST(ComputeSlots, ReleaseWakesAWaiter) {
  ComputeSlots slots(1);
  ASSERT_TRUE(slots.Acquire(CallControl{}).ok());
  absl::Status waited = absl::UnknownError("not run");
  std::thread waiter([&] { waited = slots.Acquire(CallControl{}); });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  slots.Release();
  waiter.join();
  EXPECT_TRUE(waited.ok()) << waited;
  slots.Release();
}

TEST(ComputeSlots, QueuedCallLeavesWhenClientGoes) {
  ComputeSlots slots(1);
  ASSERT_TRUE(slots.Acquire(CallControl{}).ok());
  auto gone = std::make_shared<std::atomic<bool>>(false);
  CallControl c;
  c.client_gone = [gone] { return gone->load(); };
  absl::Status waited = absl::UnknownError("not run");
  std::thread waiter([&] { waited = slots.Acquire(c); });
  gone->store(true);
  waiter.join();
  EXPECT_EQ(waited.code(), absl::StatusCode::kCancelled);
  slots.Release();
}

}  // namespace
}  // namespace evasion::server
