// SPDX-License-Identifier: Apache-2.0
#include "evasion/checks.h"

#include <cmath>

#include "evasion/field_error.h"

namespace evasion {
namespace checks_internal {

absl::Status Violation(absl::string_view field, absl::string_view requirement,
                       absl::string_view value) {
  return InvalidFieldError(field,
                           absl::StrCat(field, " must be ", requirement, " (got ", value, ")"));
}

}  // namespace checks_internal

absl::Status RequireFinite(absl::string_view field, double value) {
  if (std::isfinite(value)) return absl::OkStatus();
  return checks_internal::Violation(field, "finite", absl::StrCat(value));
}

absl::Status RequireFiniteAndGreater(absl::string_view field, double value, double min) {
  if (std::isfinite(value) && value > min) return absl::OkStatus();
  return checks_internal::Violation(field, absl::StrCat("finite and > ", min), absl::StrCat(value));
}

}  // namespace evasion
