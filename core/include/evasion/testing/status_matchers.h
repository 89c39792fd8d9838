// SPDX-License-Identifier: Apache-2.0
// Test-only gMock matchers for absl::Status and absl::StatusOr, after abseil's
// absl/status/status_matchers.h (not in Debian 12's abseil): the one status assertion of
// every test, EXPECT_THAT(s, StatusIs(code, HasSubstr("u_max"))). Header-only.
#ifndef EVASION_TESTING_STATUS_MATCHERS_H_
#define EVASION_TESTING_STATUS_MATCHERS_H_

#include <string>
#include <type_traits>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "evasion/field_error.h"
#include "gmock/gmock.h"

namespace evasion::testing {

namespace internal_status {
inline const absl::Status& GetStatus(const absl::Status& s) { return s; }
template <typename T>
const absl::Status& GetStatus(const absl::StatusOr<T>& s) {
  return s.status();
}
}  // namespace internal_status

// A Status or StatusOr whose code is `code` and whose message matches `message_matcher`.
MATCHER_P2(StatusIs, code, message_matcher, "") {
  const absl::Status& s = internal_status::GetStatus(arg);
  *result_listener << "status " << s;
  return s.code() == code &&
         ::testing::ExplainMatchResult(message_matcher, std::string(s.message()), result_listener);
}

// A Status or StatusOr that carries `field` as structure (evasion::ErrorField).
MATCHER_P(HasErrorField, field, "") {
  const absl::Status& s = internal_status::GetStatus(arg);
  *result_listener << "field '" << ErrorField(s) << "'";
  return ErrorField(s) == field;
}

}  // namespace evasion::testing

#endif  // EVASION_TESTING_STATUS_MATCHERS_H_
