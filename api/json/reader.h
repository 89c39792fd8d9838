// SPDX-License-Identifier: Apache-2.0
// The one reader of request JSON: a strict RFC 8259 parser driven by the message's field
// tables, writing each value through Reflection as it is read (one pass over the text, no
// intermediate tree). Stateless functions; thread-safe for distinct messages.
// Internal to api/json (ParseJson in api/json.h is the entry point); implements no lemma.
#ifndef EVASION_API_JSON_READER_H_
#define EVASION_API_JSON_READER_H_

#include <string_view>

#include "absl/status/status.h"
#include "api/json/field_tables.h"
#include "google/protobuf/message.h"

namespace evasion::api::json_internal {

// Reads `text`, one JSON object, into `message` (of the type `table` describes; fields
// already set stay set). Errors: InvalidArgument naming the offset, or the field path
// ("(evaders[3].x): ...") carried as its FieldError field; `message` is then unspecified.
absl::Status ReadJson(std::string_view text, const MessageTable& table,
                      google::protobuf::Message* message);

}  // namespace evasion::api::json_internal

#endif  // EVASION_API_JSON_READER_H_
