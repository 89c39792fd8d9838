// SPDX-License-Identifier: Apache-2.0
// The printable names of the core's enums (AlgorithmName, PursuitName, PlanMethodName,
// CooperationName) from one table each, a row a value. Header-only; thread-safe.
#ifndef EVASION_INTERNAL_ENUM_NAMES_H_
#define EVASION_INTERNAL_ENUM_NAMES_H_

#include <cstddef>

namespace evasion::internal {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `names`; `unknown` for a value no row names (a number cast to E).
template <class E, std::size_t N>
constexpr const char* NameOf(const EnumName<E> (&names)[N], E value, const char* unknown) {
  for (const EnumName<E>& row : names) {
    if (row.value == value) return row.name;
  }
  return unknown;
}

}  // namespace evasion::internal

#endif  // EVASION_INTERNAL_ENUM_NAMES_H_
