// SPDX-License-Identifier: Apache-2.0
// Printing of responses in protobuf's own JSON format without protobuf's printer: a
// reflection walk over the message's field tables that writes the same text as protobuf
// 3.21's compact output (original field names, default values printed), or declines.
// Stateless functions; thread-safe. Internal to api/json (ToJson in api/json.h is the
// entry point); implements no lemma.
#ifndef EVASION_API_JSON_PRINTER_H_
#define EVASION_API_JSON_PRINTER_H_

#include <string>

#include "api/json/field_tables.h"
#include "google/protobuf/message.h"

namespace evasion::api::json_internal {

// Writes `message` (of the type `table` describes) to `out` (cleared first) as protobuf's
// compact JSON. False when `message` holds something left to protobuf (a float, a map, a
// well-known type, a non-finite double, a string that needs escaping); `out` is then
// unspecified.
bool PrintJson(const google::protobuf::Message& message, const MessageTable& table,
               std::string* out);

}  // namespace evasion::api::json_internal

#endif  // EVASION_API_JSON_PRINTER_H_
