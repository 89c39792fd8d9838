// SPDX-License-Identifier: Apache-2.0
// ReleaseMemoryAfter: a trim after a large request only, and at most one per interval.
#include "server/memory_release.h"

#include <chrono>
#include <cstdint>
#include <thread>

#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using std::chrono::milliseconds;

// Waits (bounded) until MemoryReleases() passes `count`.
uint64_t WaitForReleasesAbove(uint64_t count, milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (MemoryReleases() <= count && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(milliseconds(5));
  }
  return MemoryReleases();
}

TEST(ReleaseMemoryAfter, SmallRequestsTrimNothing) {
  const uint64_t before = MemoryReleases();
  for (int i = 0; i < 100; ++i) ReleaseMemoryAfter(kReleaseAfterBytes);
  std::this_thread::sleep_for(kReleaseSettle + milliseconds(100));
  EXPECT_EQ(MemoryReleases(), before);
}

TEST(ReleaseMemoryAfter, ALargeRequestTrimsOnce) {
  const uint64_t before = MemoryReleases();
  ReleaseMemoryAfter(kReleaseAfterBytes + 1);
  EXPECT_EQ(WaitForReleasesAbove(before, milliseconds(2000)), before + 1);
  std::this_thread::sleep_for(kReleaseInterval + milliseconds(50));
  EXPECT_EQ(MemoryReleases(), before + 1);
}

TEST(ReleaseMemoryAfter, AFloodOfLargeRequestsIsRateLimited) {
  std::this_thread::sleep_for(kReleaseInterval + milliseconds(20));
  const uint64_t before = MemoryReleases();
  const auto start = std::chrono::steady_clock::now();
  // 300 ms of large requests, one every millisecond: at most one trim per 100 ms
  // (plus the one that was due at the start).
  while (std::chrono::steady_clock::now() - start < milliseconds(300)) {
    ReleaseMemoryAfter(8 * kReleaseAfterBytes);
    std::this_thread::sleep_for(milliseconds(1));
  }
  const uint64_t during = MemoryReleases() - before;
  EXPECT_GE(during, 1u);
  EXPECT_LE(during, 4u);
}

}  // namespace
}  // namespace evasion::server
