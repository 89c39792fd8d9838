// SPDX-License-Identifier: Apache-2.0
#include "api/json.h"

#include <string>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "api/json/field_tables.h"
#include "api/json/printer.h"
#include "api/json/reader.h"
#include "evasion/field_error.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::api {
namespace {

// protobuf indents by one space; the documented output uses two.
std::string DoubleIndent(const std::string& json) {
  std::string out;
  out.reserve(json.size() * 5 / 4);
  bool line_start = true;
  for (char c : json) {
    if (line_start && c == ' ') {
      out += "  ";
      continue;
    }
    line_start = c == '\n';
    out += c;
  }
  return out;
}

}  // namespace

absl::Status ParseJson(std::string_view json, google::protobuf::Message* message) {
  message->Clear();
  const absl::Status s = json_internal::WithTable(
      message->GetDescriptor(), [&](const json_internal::MessageTable& table) {
        return json_internal::ReadJson(json, table, message);
      });
  if (!s.ok()) {
    message->Clear();
    // Keeps the field an error names (AtField), for the body's "field" and BadRequest.
    return InvalidFieldError(
        ErrorField(s), absl::StrCat("request body is not valid JSON for ",
                                    message->GetDescriptor()->full_name(), ": ", s.message()));
  }
  return absl::OkStatus();
}

std::string ToJsonWithProtobuf(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

bool ToJsonWithoutProtobuf(const google::protobuf::Message& message, std::string* out) {
  return json_internal::WithTable(message.GetDescriptor(),
                                  [&](const json_internal::MessageTable& table) {
                                    return json_internal::PrintJson(message, table, out);
                                  });
}

std::string ToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  options.always_print_enums_as_ints = false;
  std::string out;
  if (!pretty && ToJsonWithoutProtobuf(message, &out)) return out;
  out.clear();
  // Printing a valid in-memory message cannot fail in the proto3 JSON mapping.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return pretty ? DoubleIndent(out) : out;
}

}  // namespace evasion::api
