// SPDX-License-Identifier: Apache-2.0
// Turns a call's deadline, the client's cancellation and the server's forced shutdown into
// the evasion::Interrupt that long computations poll (EXHAUSTIVE, RANDOM_SAMPLING, tours).
// An Interrupt made here is safe to call from the computing thread while the transport
// cancels the call from another thread.
#ifndef EVASION_SERVER_INTERRUPT_H_
#define EVASION_SERVER_INTERRUPT_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>

#include "evasion/strategy.h"

namespace evasion::server {

using Clock = std::chrono::steady_clock;

struct CallControl {
  // When the call must be answered; Clock::time_point::max() means none.
  Clock::time_point deadline = Clock::time_point::max();
  // The deadline as the client asked for it, for messages. 0 if none.
  int64_t deadline_ms = 0;
  // Returns true once the client has gone (cancelled, disconnected). May be empty.
  std::function<bool()> client_gone;
  // A client that goes this close to the deadline is reported as DEADLINE_EXCEEDED: its
  // own deadline timer fires (and cancels the call) before the server's does.
  Clock::duration deadline_slack = std::chrono::milliseconds(50);
  // Set by the server when the drain period of a shutdown has run out. May be null.
  const std::atomic<bool>* abort = nullptr;
  // Calls of this transport that may wait beyond --max-queued (ComputePool::Submit):
  // gRPC's kHealthStreamHeadroom, so that one connection's advertised streams never
  // overflow the queue. 0 for HTTP.
  int extra_queued = 0;
};

// Polled order: abort (UNAVAILABLE), deadline (DEADLINE_EXCEEDED), client gone
// (CANCELLED, or DEADLINE_EXCEEDED within deadline_slack of the deadline). Messages name
// the deadline, e.g. "deadline of 50 ms exceeded".
absl::Status CheckCall(const CallControl& control);

// The deadline `timeout_ms` from now, capped at `max_ms`.
Clock::time_point DeadlineAfter(int64_t timeout_ms, int64_t max_ms);

}  // namespace evasion::server

#endif  // EVASION_SERVER_INTERRUPT_H_
