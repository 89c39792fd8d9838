// Test-only helper of the api tests: the oracle that every double of a response is
// finite (the core guarantees it at its entry points; this checks that guarantee from
// outside, by reflection over any message). Header-only; thread-safe.
#ifndef EVASION_API_TEST_UTIL_H_
#define EVASION_API_TEST_UTIL_H_

#include <cmath>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/testing/status_matchers.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"

namespace evasion::api::testing {
namespace internal_finite {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

inline absl::Status NotFinite(const std::string& path, double value) {
  return absl::OutOfRangeError(
      absl::StrCat(path, " is not finite (", value, "): the result exceeds the range of double"));
}

inline absl::Status CheckFiniteRec(const Message& message, const std::string& prefix) {
  const Reflection* reflection = message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string name =
        prefix.empty() ? field->name() : absl::StrCat(prefix, ".", field->name());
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

}  // namespace internal_finite

// Every double/float field, recursively, is finite. Error: OutOfRange
// "intercepts[3].time is not finite (inf): the result exceeds the range of double".
inline absl::Status CheckAllFinite(const google::protobuf::Message& message) {
  return internal_finite::CheckFiniteRec(message, "");
}

}  // namespace evasion::api::testing

#endif  // EVASION_API_TEST_UTIL_H_
