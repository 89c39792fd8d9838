// SPDX-License-Identifier: Apache-2.0
// The framing of a JSON batch of requests (POST /v1/strategy:batch, `evasion strategy
// --input`): a JSON array of objects, or newline-delimited JSON (one object a line). This
// only finds where each item's text starts and ends (strings, escapes and nesting are
// followed, nothing is parsed into a message); each item is then read by api::ParseJson,
// so that one bad item is that item's error and not the whole batch's. Pure; thread-safe.
#ifndef EVASION_API_BATCH_JSON_H_
#define EVASION_API_BATCH_JSON_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace evasion::api {

struct BatchItemText {
  std::string_view text;  // the item's JSON value, without surrounding whitespace
  int64_t line = 0;       // 1-based line of the text where the item starts
};

// The elements of the JSON array `body` (whitespace allowed around them). Errors:
// InvalidArgument naming the byte offset and line when the text is not an array of
// well-nested values (unterminated string, unbalanced brackets, missing comma, trailing
// text); ResourceExhausted naming `limit_flag` when it has more than `max_items` elements
// (found before the rest is scanned). An element's own content is not checked here.
absl::StatusOr<std::vector<BatchItemText>> SplitJsonArray(std::string_view body, int64_t max_items,
                                                          std::string_view limit_flag);

// The non-blank lines of newline-delimited JSON `body` (\n or \r\n), each with its line
// number. ResourceExhausted naming `limit_flag` past `max_items` lines.
absl::StatusOr<std::vector<BatchItemText>> SplitJsonLines(std::string_view body, int64_t max_items,
                                                          std::string_view limit_flag);

}  // namespace evasion::api

#endif  // EVASION_API_BATCH_JSON_H_
