// SPDX-License-Identifier: Apache-2.0
// The one form of a range check: RequireAtLeast(field, value, min) and its siblings return
// OK, or InvalidArgument "FIELD must be >= MIN (got VALUE)" carrying FIELD as its
// FieldError field (evasion/field_error.h), the wording every validator of the core, the
// api and their tests share. Each check fails for NaN (it tests that the condition holds,
// not that its negation fails). EVASION_RETURN_IF_ERROR(expr) is the early return of a
// non-OK status. Pure functions; thread-safe. Implements no lemma: plumbing for Validate().
#ifndef EVASION_CHECKS_H_
#define EVASION_CHECKS_H_

#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

// Evaluates `expr` (an absl::Status) once and returns it from the enclosing function
// (which returns absl::Status or absl::StatusOr<T>) when it is not OK.
#define EVASION_RETURN_IF_ERROR(expr)                                     \
  do {                                                                    \
    if (::absl::Status evasion_status_ = (expr); !evasion_status_.ok()) { \
      return evasion_status_;                                             \
    }                                                                     \
  } while (false)

namespace evasion {
namespace checks_internal {

// InvalidFieldError(field, "FIELD must be REQUIREMENT (got VALUE)").
absl::Status Violation(absl::string_view field, absl::string_view requirement,
                       absl::string_view value);

// a < b without the usual conversions between signed and unsigned integers.
template <class A, class B>
constexpr bool Less(A a, B b) {
  if constexpr (std::is_integral_v<A> && std::is_integral_v<B>) {
    return std::cmp_less(a, b);
  } else {
    return a < b;
  }
}

// Whether `v` is a floating-point NaN (never, for integers).
template <class T>
constexpr bool IsNaN(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isnan(v);
  } else {
    return false;
  }
}

// `bound` as the message shows it: `shown` when given, else absl::StrCat's text.
template <class B>
std::string Shown(B bound, absl::string_view shown) {
  return shown.empty() ? absl::StrCat(bound) : std::string(shown);
}

}  // namespace checks_internal

// "FIELD must be >= MIN (got VALUE)" unless value >= min. `shown_min` replaces MIN's text
// ("1 MiB" for 1048576).
template <class T, class B>
absl::Status RequireAtLeast(absl::string_view field, T value, B min,
                            absl::string_view shown_min = {}) {
  if (!checks_internal::Less(value, min) && !checks_internal::IsNaN(value)) return absl::OkStatus();
  return checks_internal::Violation(
      field, absl::StrCat(">= ", checks_internal::Shown(min, shown_min)), absl::StrCat(value));
}

// "FIELD must be > MIN (got VALUE)" unless value > min.
template <class T, class B>
absl::Status RequireGreater(absl::string_view field, T value, B min) {
  if (checks_internal::Less(min, value)) return absl::OkStatus();
  return checks_internal::Violation(field, absl::StrCat("> ", min), absl::StrCat(value));
}

// "FIELD must be <= MAX (got VALUE)" unless value <= max.
template <class T, class B>
absl::Status RequireAtMost(absl::string_view field, T value, B max) {
  if (!checks_internal::Less(max, value) && !checks_internal::IsNaN(value)) return absl::OkStatus();
  return checks_internal::Violation(field, absl::StrCat("<= ", max), absl::StrCat(value));
}

// "FIELD must be < MAX (got VALUE)" unless value < max.
template <class T, class B>
absl::Status RequireLess(absl::string_view field, T value, B max) {
  if (checks_internal::Less(value, max)) return absl::OkStatus();
  return checks_internal::Violation(field, absl::StrCat("< ", max), absl::StrCat(value));
}

// "FIELD must be in [LO, HI] (got VALUE)" unless lo <= value <= hi. `shown_range`
// replaces "[LO, HI]" ("[1, 2^32 - 16]").
template <class T, class L, class H>
absl::Status RequireInRange(absl::string_view field, T value, L lo, H hi,
                            absl::string_view shown_range = {}) {
  if (!checks_internal::Less(value, lo) && !checks_internal::Less(hi, value) &&
      !checks_internal::IsNaN(value)) {
    return absl::OkStatus();
  }
  return checks_internal::Violation(
      field,
      absl::StrCat("in ", shown_range.empty() ? absl::StrCat("[", lo, ", ", hi, "]")
                                              : std::string(shown_range)),
      absl::StrCat(value));
}

// "FIELD must be in (LO, HI) (got VALUE)" unless lo < value < hi.
template <class T, class L, class H>
absl::Status RequireInOpenRange(absl::string_view field, T value, L lo, H hi) {
  if (checks_internal::Less(lo, value) && checks_internal::Less(value, hi)) {
    return absl::OkStatus();
  }
  return checks_internal::Violation(field, absl::StrCat("in (", lo, ", ", hi, ")"),
                                    absl::StrCat(value));
}

// "FIELD must be finite (got VALUE)" when value is NaN or infinite.
absl::Status RequireFinite(absl::string_view field, double value);

// "FIELD must be finite and > MIN (got VALUE)" unless value is finite and > min.
absl::Status RequireFiniteAndGreater(absl::string_view field, double value, double min);

}  // namespace evasion

#endif  // EVASION_CHECKS_H_
