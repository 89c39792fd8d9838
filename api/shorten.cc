// SPDX-License-Identifier: Apache-2.0
#include "api/shorten.h"

#include "absl/strings/str_cat.h"

namespace evasion::api {

std::string Shortened(std::string_view text) {
  if (text.size() <= kEchoBytes) return std::string(text);
  std::size_t keep = kEchoBytes;
  // Never split a multi-byte UTF-8 character: back up over continuation bytes (10xxxxxx).
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
  return absl::StrCat(absl::string_view(text.data(), keep), "... (", text.size(), " bytes)");
}

}  // namespace evasion::api
