// SPDX-License-Identifier: Apache-2.0
// The flow control of one ComputeStrategyBatch call (docs/service.md, "Batch stream"),
// apart from its transport: items are numbered as they are read, at most `read_ahead` of
// them are held at once (read and not yet answered), they complete in any order and are
// answered strictly in the order they were read; the item after `max_items` ends the
// call. The gRPC stream (server/grpc_service.cc) and the HTTP batch route
// (server/http_routes.cc) both drive one. Not thread-safe: the caller holds its lock.
#ifndef EVASION_SERVER_BATCH_WINDOW_H_
#define EVASION_SERVER_BATCH_WINDOW_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace evasion::server {

class BatchWindow final {
 public:
  // REQUIRES: read_ahead >= 1, max_items >= 1.
  BatchWindow(int read_ahead, int64_t max_items) : read_ahead_(read_ahead), max_items_(max_items) {}

  // Whether the caller may read (or take) one more item now: the input has not ended and
  // fewer than read_ahead items are held.
  bool CanRead() const { return !closed_ && Held() < read_ahead_; }

  // One more item has arrived: its index (0, 1, ...), or RESOURCE_EXHAUSTED naming
  // --batch-max-items when the call already carried max_items (the window then closes:
  // CanRead() stays false). REQUIRES: CanRead().
  absl::StatusOr<int64_t> Add() {
    if (next_ >= max_items_) {
      closed_ = true;
      return absl::ResourceExhaustedError(
          absl::StrCat("a batch call carries at most ", max_items_,
                       " items (--batch-max-items); split the batch into several calls"));
    }
    done_.push_back(false);
    return next_++;
  }

  // The item at `index` has its answer. REQUIRES: index was returned by Add() and has
  // not been completed or taken.
  void Complete(int64_t index) { done_[static_cast<std::size_t>(index - head_)] = true; }

  // The oldest item held when it has its answer: it is removed (no longer held) and its
  // index returned; otherwise nothing. Indices come out in the order Add() gave them.
  std::optional<int64_t> TakeNext() {
    if (done_.empty() || !done_.front()) return std::nullopt;
    done_.pop_front();
    return head_++;
  }

  // Whether TakeNext() would return an index now.
  bool NextReady() const { return !done_.empty() && done_.front(); }

  // No more items will arrive (the client ended its input, or the call is ending).
  void Close() { closed_ = true; }
  bool closed() const { return closed_; }
  // Items read and not yet taken.
  int Held() const { return static_cast<int>(done_.size()); }
  // Items added so far.
  int64_t added() const { return next_; }
  // Closed and every item taken: the call may finish.
  bool Drained() const { return closed_ && done_.empty(); }

 private:
  int read_ahead_;
  int64_t max_items_;
  int64_t next_ = 0;  // index of the next item Add() numbers
  int64_t head_ = 0;  // index of done_.front()
  std::deque<bool> done_;
  bool closed_ = false;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_BATCH_WINDOW_H_
