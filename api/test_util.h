// SPDX-License-Identifier: Apache-2.0
// Test-only helpers of the api tests: the oracle that every double of a response is
// finite (the core guarantees it at its entry points; this checks that guarantee from
// outside, by reflection over any message), and seeded random positions for requests.
// Header-only; thread-safe (the caller owns the generator).
#ifndef EVASION_API_TEST_UTIL_H_
#define EVASION_API_TEST_UTIL_H_

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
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
        EVASION_RETURN_IF_ERROR(CheckFiniteRec(reflection->GetMessage(message, field), name));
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

// Writes a pursuer and n evaders uniform in [0, 10)^2, drawn from `rng` in that order,
// into any request with `pursuer` and `evaders`; `after_each(i)` runs after evader i (to
// draw per-evader fields from the same stream).
template <class Request, class AfterEach>
void FillRandomPositions(std::mt19937_64& rng, int n, Request* r, AfterEach after_each) {
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 * 10.0; };
  r->mutable_pursuer()->set_x(u());
  r->mutable_pursuer()->set_y(u());
  for (int i = 0; i < n; ++i) {
    auto* p = r->add_evaders();
    p->set_x(u());
    p->set_y(u());
    after_each(i);
  }
}

}  // namespace evasion::api::testing

#endif  // EVASION_API_TEST_UTIL_H_
