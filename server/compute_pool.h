// SPDX-License-Identifier: Apache-2.0
// ComputePool: the compute slots of the server as `workers` threads and a bounded queue.
// Transports submit a call and return at once; a worker runs it, or the queue's watcher
// ends it with its deadline, cancellation or shutdown status while it waits, or Submit
// refuses it with UNAVAILABLE when `max_queued` calls, or `max_queued_bytes` bytes of
// requests, already wait. Thread-safe.
#ifndef EVASION_SERVER_COMPUTE_POOL_H_
#define EVASION_SERVER_COMPUTE_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/functional/any_invocable.h"
#include "absl/status/status.h"
#include "server/interrupt.h"

namespace evasion::server {

class ComputePool final {
 public:
  // Called exactly once per accepted call: with OK on a worker thread (compute now; the
  // CallControl lives until the job returns), or with the call's error (deadline passed,
  // client gone, drain over) when it ended while queued, on the watcher or a worker.
  using Job = absl::AnyInvocable<void(const CallControl&, const absl::Status&)>;

  // REQUIRES: workers >= 1, max_queued >= 0, max_queued_bytes >= 0.
  ComputePool(int workers, int max_queued, int64_t max_queued_bytes = INT64_MAX);
  // Runs what is still queued (their checks fail fast once the server aborts), then joins.
  ~ComputePool();
  ComputePool(const ComputePool&) = delete;
  ComputePool& operator=(const ComputePool&) = delete;

  // Accepts the call (OK; `control` and `job` are moved from) or refuses it at once with
  // UNAVAILABLE naming the limits, leaving `control` and `job` untouched for the caller,
  // when every worker is busy and `max_queued` + `control.extra_queued` calls already
  // wait, or when `bytes` (the request's size) would take the bytes of the waiting calls
  // past `max_queued_bytes`.
  absl::Status Submit(CallControl&& control, Job&& job, int64_t bytes = 0);

  // Takes a compute slot for the calling thread when one is free and nobody waits (true):
  // the caller then computes at once, without a hand-off, and must call ReleaseSlot().
  // For calls whose cost is bounded small (see MethodTraits::kInline), so a transport
  // thread is held for microseconds only.
  bool TryTakeSlot();
  // Frees the compute slot the calling thread holds (a worker running its job, or an
  // inline caller after TryTakeSlot); a no-op when it holds none (the watcher, or a second
  // call). A job calls it before it answers its client, so that a client which sends its
  // next call on receiving an answer never finds the answered call's slot still taken.
  void ReleaseSlot();

  int workers() const { return static_cast<int>(threads_.size()); }
  int max_queued() const { return max_queued_; }
  int64_t max_queued_bytes() const { return max_queued_bytes_; }
  // Bytes of the calls waiting now (a snapshot, for tests and metrics).
  int64_t queued_bytes() const;

 private:
  struct Entry {
    CallControl control;
    Job job;
    int64_t bytes = 0;
  };
  void WorkerLoop();
  void WatcherLoop();

  const int max_queued_;
  const int64_t max_queued_bytes_;
  mutable std::mutex mu_;
  std::condition_variable work_cv_;   // workers: an entry arrived, or stop
  std::condition_variable watch_cv_;  // watcher: the queue became non-empty, or stop
  std::deque<Entry> queue_;
  int64_t queued_bytes_ = 0;  // sum of queue_'s Entry::bytes
  int free_slots_;            // compute slots not held by a worker or an inline caller
  bool stop_ = false;
  std::vector<std::thread> threads_;
  std::thread watcher_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_COMPUTE_POOL_H_
