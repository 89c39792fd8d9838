#include "api/json.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::api {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

absl::Status NotFinite(const std::string& path, double value) {
  return absl::OutOfRangeError(absl::StrCat(path, " is not finite (", value,
                                            "): the result exceeds the range of double"));
}

absl::Status CheckFiniteRec(const Message& message, const std::string& prefix) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string name = prefix.empty() ? field->name() : absl::StrCat(prefix, ".", field->name());
    if (field->is_repeated()) {
      const int size = reflection->FieldSize(message, field);
      for (int i = 0; i < size; ++i) {
        const std::string item = absl::StrCat(name, "[", i, "]");
        switch (field->cpp_type()) {
          case FieldDescriptor::CPPTYPE_DOUBLE: {
            const double v = reflection->GetRepeatedDouble(message, field, i);
            if (!std::isfinite(v)) return NotFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_FLOAT: {
            const float v = reflection->GetRepeatedFloat(message, field, i);
            if (!std::isfinite(v)) return NotFinite(item, v);
            break;
          }
          case FieldDescriptor::CPPTYPE_MESSAGE:
            if (absl::Status s =
                    CheckFiniteRec(reflection->GetRepeatedMessage(message, field, i), item);
                !s.ok()) {
              return s;
            }
            break;
          default:
            break;
        }
      }
      continue;
    }
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE: {
        const double v = reflection->GetDouble(message, field);
        if (!std::isfinite(v)) return NotFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_FLOAT: {
        const float v = reflection->GetFloat(message, field);
        if (!std::isfinite(v)) return NotFinite(name, v);
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        if (absl::Status s = CheckFiniteRec(reflection->GetMessage(message, field), name);
            !s.ok()) {
          return s;
        }
        break;
      default:
        break;
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ParseJson(std::string_view json, google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  options.case_insensitive_enum_parsing = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message, options);
  if (!status.ok()) {
    message->Clear();
    std::string detail(status.message().data(), status.message().size());
    if (detail.empty()) detail = "parse error";
    return absl::InvalidArgumentError(absl::StrCat("request body is not valid JSON for ",
                                                   message->GetDescriptor()->full_name(),
                                                   ": ", detail));
  }
  return absl::OkStatus();
}

std::string ToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  options.always_print_enums_as_ints = false;
  std::string out;
  // Printing a valid in-memory message cannot fail in the proto3 JSON mapping.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

absl::Status CheckAllFinite(const google::protobuf::Message& message) {
  return CheckFiniteRec(message, "");
}

}  // namespace evasion::api
