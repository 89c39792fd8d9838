// SPDX-License-Identifier: Apache-2.0
// Shared CLI plumbing: reading --input, exit codes, the one-line error convention and an
// exception that carries an absl::Status out of a CLI11 callback. Thread-compatible.
// Exit codes: 0 ok, 2 bad input (InvalidArgument, OutOfRange, malformed JSON, usage),
// 1 everything else. On error: exactly one line "evasion: <message>" on stderr.
#ifndef EVASION_CLIENT_UTIL_H_
#define EVASION_CLIENT_UTIL_H_

#include <stdexcept>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace evasion::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// InvalidArgument and OutOfRange are the caller's fault (2); everything else is 1.
int ExitCodeFor(const absl::Status& status);

// Throw from any subcommand callback (including `experiment ...`): main() prints
// "evasion: <message>" and exits with ExitCodeFor(status).
class StatusError : public std::runtime_error {
 public:
  explicit StatusError(absl::Status status);
  const absl::Status& status() const { return status_; }

 private:
  absl::Status status_;
};

// Throws StatusError when !status.ok().
void ThrowIfError(const absl::Status& status);

// Reads a whole file, or stdin for "-". Unreadable input is InvalidArgument naming `flag`.
absl::StatusOr<std::string> ReadInput(const std::string& path, const std::string& flag = "--input");

// Writes `contents` to `path` ("-" is stdout). A failed write is Internal (exit 1).
absl::Status WriteOutput(const std::string& path, const std::string& contents);

// Collapses newlines and tabs so an error always fits on one stderr line.
std::string OneLine(std::string message);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_UTIL_H_
