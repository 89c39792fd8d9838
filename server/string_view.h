// SPDX-License-Identifier: Apache-2.0
// ViewAs<To>(s): the same bytes as another string_view type. Three meet in the server:
// std::string_view, absl::string_view (its own type in Debian's abseil, whose
// ABSL_OPTION_USE_STD_STRING_VIEW is 0) and Boost.Beast's string_view. No copy; the view
// lives as long as `s`'s bytes. Header-only; thread-safe.
#ifndef EVASION_SERVER_STRING_VIEW_H_
#define EVASION_SERVER_STRING_VIEW_H_

namespace evasion::server {

template <typename To, typename From>
To ViewAs(const From& s) {
  return To(s.data(), s.size());
}

}  // namespace evasion::server

#endif  // EVASION_SERVER_STRING_VIEW_H_
