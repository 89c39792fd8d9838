// CallControl -> Interrupt, and the compute slots a queued call waits for.
#include "server/interrupt.h"

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/dispatch.h"

namespace evasion::server {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

TEST(CheckCall, OkWithoutDeadlineOrCancellation) {
  EXPECT_TRUE(CheckCall(CallControl{}).ok());
}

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

TEST(MakeInterrupt, SeesCancellationThatHappensLater) {
  auto gone = std::make_shared<std::atomic<bool>>(false);
  CallControl c;
  c.client_gone = [gone] { return gone->load(); };
  const Interrupt interrupt = MakeInterrupt(c);
  EXPECT_TRUE(interrupt().ok());
  gone->store(true);
  EXPECT_THAT(interrupt(), StatusIs(absl::StatusCode::kCancelled, ::testing::_));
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
  EXPECT_THAT(slots.Acquire(c), StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  slots.Release();
  EXPECT_TRUE(slots.Acquire(CallControl{}).ok());
  slots.Release();
}

// Only Release's notify can wake this waiter: its deadline is an hour away and its client
// never leaves. Without the notify, Acquire (a condition-variable wait without polling)
// would sleep for the hour, and the bounded wait below fails.
TEST(ComputeSlots, ReleaseWakesAWaiter) {
  ComputeSlots slots(1);
  ASSERT_TRUE(slots.Acquire(CallControl{}).ok());
  std::atomic<bool> checked{false};
  CallControl c;
  c.deadline = Clock::now() + std::chrono::hours(1);
  c.client_gone = [&checked] {
    checked.store(true);
    return false;
  };
  std::promise<absl::Status> waited;
  std::future<absl::Status> result = waited.get_future();
  std::thread waiter([&] { waited.set_value(slots.Acquire(c)); });
  // The waiter has checked its call (under the slots' lock) and waits; bounded in time.
  for (int i = 0; i < 2000 && !checked.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(result.wait_for(std::chrono::milliseconds(50)), std::future_status::timeout)
      << "Acquire returned while no slot was free";
  slots.Release();
  const bool woke = result.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  EXPECT_TRUE(woke) << "Release did not wake the waiter";
  if (!woke) slots.Release();  // let the thread finish so the test can report
  waiter.join();
  EXPECT_TRUE(result.get().ok());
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
  EXPECT_THAT(waited, StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  slots.Release();
}

}  // namespace
}  // namespace evasion::server
