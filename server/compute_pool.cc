// SPDX-License-Identifier: Apache-2.0
#include "server/compute_pool.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"

namespace evasion::server {
namespace {

// The pool whose compute slot this thread holds, if any (see ReleaseSlot).
thread_local const ComputePool* t_slot_of = nullptr;

}  // namespace

ComputePool::ComputePool(int workers, int max_queued, int64_t max_queued_bytes)
    : max_queued_(max_queued), max_queued_bytes_(max_queued_bytes), free_slots_(workers) {
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { WorkerLoop(); });
  watcher_ = std::thread([this] { WatcherLoop(); });
}

ComputePool::~ComputePool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  work_cv_.notify_all();
  watch_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
  watcher_.join();
}

absl::Status ComputePool::Submit(CallControl&& control, Job&& job, int64_t bytes) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    // Free slots take entries at once, so only the excess over them waits.
    if (stop_ ||
        static_cast<int>(queue_.size()) >= max_queued_ + control.extra_queued + free_slots_) {
      return absl::UnavailableError(absl::StrCat(
          "server overloaded: all --workers = ", threads_.size(),
          " compute slots are busy and --max-queued = ", max_queued_,
          control.extra_queued > 0 ? absl::StrCat(" (+", control.extra_queued, " for gRPC)")
                                   : std::string(),
          " calls already wait; retry later or on another replica"));
    }
    // An entry a free slot takes at once counts too: it is held in memory all the same.
    if (bytes > max_queued_bytes_ - queued_bytes_) {
      return absl::UnavailableError(absl::StrCat(
          "server overloaded: the calls waiting for a compute slot already hold ", queued_bytes_,
          " bytes of requests; this one (", bytes, " bytes) would pass --max-queued-bytes = ",
          max_queued_bytes_, "; retry later or on another replica"));
    }
    queued_bytes_ += bytes;
    queue_.push_back(Entry{std::move(control), std::move(job), bytes});
  }
  work_cv_.notify_one();
  watch_cv_.notify_one();
  return absl::OkStatus();
}

int64_t ComputePool::queued_bytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return queued_bytes_;
}

bool ComputePool::TryTakeSlot() {
  std::lock_guard<std::mutex> lock(mu_);
  if (stop_ || free_slots_ == 0 || !queue_.empty()) return false;
  --free_slots_;
  t_slot_of = this;
  return true;
}

void ComputePool::ReleaseSlot() {
  if (t_slot_of != this) return;
  t_slot_of = nullptr;
  bool waiting;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++free_slots_;
    waiting = !queue_.empty();
  }
  if (waiting) work_cv_.notify_one();
}

void ComputePool::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    work_cv_.wait(
        lock, [this] { return (!queue_.empty() && free_slots_ > 0) || (stop_ && queue_.empty()); });
    if (queue_.empty()) return;  // stop_ and nothing left
    --free_slots_;
    Entry e = std::move(queue_.front());
    queue_.pop_front();
    queued_bytes_ -= e.bytes;
    lock.unlock();
    t_slot_of = this;
    // A call that expired or lost its client while queued ends here without computing.
    const absl::Status s = CheckCall(e.control);
    e.job(e.control, s);  // may free the slot itself (ReleaseSlot) before it answers
    e = Entry{};          // destroy the job (and what it holds) outside the lock
    lock.lock();
    if (t_slot_of == this) {
      t_slot_of = nullptr;
      ++free_slots_;
    }
  }
}

void ComputePool::WatcherLoop() {
  // Queued calls are re-checked every kTick: a deadline or a client that leaves ends the
  // call while it waits instead of when a worker reaches it (possibly seconds later).
  constexpr auto kTick = std::chrono::milliseconds(5);
  std::unique_lock<std::mutex> lock(mu_);
  std::vector<std::pair<Entry, absl::Status>> ended;
  while (!stop_) {
    if (queue_.empty()) {
      watch_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      continue;
    }
    watch_cv_.wait_for(lock, kTick);
    for (auto it = queue_.begin(); it != queue_.end();) {
      absl::Status s = CheckCall(it->control);
      if (s.ok()) {
        ++it;
      } else {
        queued_bytes_ -= it->bytes;
        ended.emplace_back(std::move(*it), std::move(s));
        it = queue_.erase(it);
      }
    }
    if (ended.empty()) continue;
    lock.unlock();
    for (auto& [entry, status] : ended) entry.job(entry.control, status);
    ended.clear();
    lock.lock();
  }
}

}  // namespace evasion::server
