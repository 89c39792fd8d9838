// SPDX-License-Identifier: Apache-2.0
// Doubles as protobuf 3.21's JSON printer writes them (SimpleDtoa: %.15g when that reads
// back as the value, else %.17g), the same text without printf: by exact 128-bit integer
// arithmetic for normal doubles with 10^-11 <= |v| < 2^127, elsewhere from std::to_chars.
// Pure functions; thread-safe. Internal to api/json (the printer); implements no lemma.
#ifndef EVASION_API_JSON_DOUBLE_FORMAT_H_
#define EVASION_API_JSON_DOUBLE_FORMAT_H_

#include <string>

namespace evasion::api::json_internal {

// Appends SimpleDtoa's text of `v` to `out`; false (nothing appended) when `v` is not
// finite (the proto3 JSON mapping prints those as strings, which the printer leaves to
// protobuf).
bool AppendDouble(std::string* out, double v);

// The same text by the integer method alone; false (nothing appended) outside its range
// (zero, subnormals, non-finite values, |v| < 10^-11 or |v| >= 2^127, roughly). Exposed
// for tests.
bool AppendDoubleExactly(std::string* out, double v);

}  // namespace evasion::api::json_internal

#endif  // EVASION_API_JSON_DOUBLE_FORMAT_H_
