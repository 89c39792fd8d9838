// SPDX-License-Identifier: Apache-2.0
// Interrupt: the one hook by which long computations of the core are stopped from outside
// (a call's deadline or cancellation, a server's drain). Header-only; an Interrupt must be
// safe to call from the computing thread, and is polled every few thousand steps.
#ifndef EVASION_INTERRUPT_H_
#define EVASION_INTERRUPT_H_

#include <functional>

#include "absl/status/status.h"

namespace evasion {

// Polled by long computations. Returns OK to continue; a non-OK status (Cancelled,
// DeadlineExceeded) stops the computation, which then returns that status.
using Interrupt = std::function<absl::Status()>;

}  // namespace evasion

#endif  // EVASION_INTERRUPT_H_
