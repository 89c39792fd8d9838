// SPDX-License-Identifier: Apache-2.0
// Shortened(): how any input a client sent is echoed in an error message or a log line
// (JSON keys and strings, paths, methods, header values), so that a 4 MiB key cannot
// become a 4 MiB error body and log line. Pure function; thread-safe.
#ifndef EVASION_API_SHORTEN_H_
#define EVASION_API_SHORTEN_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace evasion::api {

// Input at most this long is echoed whole.
inline constexpr std::size_t kEchoBytes = 64;

// `text` itself when it has at most kEchoBytes bytes; otherwise its first kEchoBytes bytes
// (cut back to a UTF-8 character boundary) followed by "... (N bytes)", N the full size.
std::string Shortened(std::string_view text);

}  // namespace evasion::api

#endif  // EVASION_API_SHORTEN_H_
