// SPDX-License-Identifier: Apache-2.0
// Gives the heap memory of large requests back to the kernel: after a request whose body
// or message was over kReleaseAfterBytes, glibc's malloc_trim(0) runs on a background
// thread of its own, at most once per kReleaseInterval (a flood of large requests cannot
// turn it into a CPU attack). Thread-safe; the thread starts at the first large request.
#ifndef EVASION_SERVER_MEMORY_RELEASE_H_
#define EVASION_SERVER_MEMORY_RELEASE_H_

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace evasion::server {

inline constexpr std::size_t kReleaseAfterBytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr std::chrono::milliseconds kReleaseInterval{100};
// The trim waits this long after being asked for, so the caller can free the buffers.
inline constexpr std::chrono::milliseconds kReleaseSettle{10};

// Call once a request of `request_bytes` has been freed, or is about to be. Cheap (a
// mutex and a notify); a no-op for requests of at most kReleaseAfterBytes.
void ReleaseMemoryAfter(std::size_t request_bytes);

// malloc_trim calls made so far (for tests and the log).
uint64_t MemoryReleases();

}  // namespace evasion::server

#endif  // EVASION_SERVER_MEMORY_RELEASE_H_
