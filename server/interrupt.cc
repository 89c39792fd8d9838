// SPDX-License-Identifier: Apache-2.0
#include "server/interrupt.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace evasion::server {

absl::Status CheckCall(const CallControl& c) {
  if (c.abort != nullptr && c.abort->load(std::memory_order_relaxed)) {
    return absl::UnavailableError(
        "server is shutting down and the drain period has passed; retry elsewhere");
  }
  const bool has_deadline = c.deadline != Clock::time_point::max();
  const Clock::time_point now = Clock::now();
  if (has_deadline && now >= c.deadline) {
    return absl::DeadlineExceededError(absl::StrCat("deadline of ", c.deadline_ms, " ms exceeded"));
  }
  if (c.client_gone && c.client_gone()) {
    if (has_deadline && now + c.deadline_slack >= c.deadline) {
      return absl::DeadlineExceededError(
          absl::StrCat("deadline of ", c.deadline_ms, " ms exceeded (client timed out)"));
    }
    return absl::CancelledError("the client cancelled the call or disconnected");
  }
  return absl::OkStatus();
}

Clock::time_point DeadlineAfter(int64_t timeout_ms, int64_t max_ms) {
  return Clock::now() + std::chrono::milliseconds(std::min(timeout_ms, max_ms));
}

}  // namespace evasion::server
