// SPDX-License-Identifier: Apache-2.0
#include "server/memory_release.h"

#include <malloc.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace evasion::server {
namespace {

// Never destroyed: the thread may still wait on it while static destructors run at exit.
struct Releaser {
  std::mutex mu;
  std::condition_variable cv;
  bool pending = false;
  std::atomic<uint64_t> releases{0};

  Releaser() {
    std::thread([this] { Loop(); }).detach();
  }

  void Loop() {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      cv.wait(lock, [this] { return pending; });
      lock.unlock();
      // Let the caller finish freeing the request's buffers (the gRPC call is destroyed
      // after the dispatcher's done callback returns).
      std::this_thread::sleep_for(kReleaseSettle);
      lock.lock();
      pending = false;
      lock.unlock();
      // Returns free pages at the top of every arena and, since glibc 2.8, madvise()s
      // the free pages inside them: the 4 MiB bodies that stay on the heap once glibc's
      // dynamic mmap threshold has grown past them.
      malloc_trim(0);
      releases.fetch_add(1, std::memory_order_relaxed);
      // The rate limit: requests arriving meanwhile set `pending` and get one trim after.
      std::this_thread::sleep_for(kReleaseInterval);
      lock.lock();
    }
  }
};

Releaser& Instance() {
  static Releaser* r = new Releaser();
  return *r;
}

}  // namespace

void ReleaseMemoryAfter(std::size_t request_bytes) {
  if (request_bytes <= kReleaseAfterBytes) return;
  Releaser& r = Instance();
  {
    std::lock_guard<std::mutex> lock(r.mu);
    if (r.pending) return;
    r.pending = true;
  }
  r.cv.notify_one();
}

uint64_t MemoryReleases() { return Instance().releases.load(std::memory_order_relaxed); }

}  // namespace evasion::server
