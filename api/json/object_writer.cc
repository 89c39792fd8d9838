// SPDX-License-Identifier: Apache-2.0
#include "api/json/object_writer.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"

namespace evasion::api {

std::string JsonQuote(std::string_view s) {
  std::string out = "\"";
  out.reserve(s.size() + 8);
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += absl::StrFormat("\\u%04x", static_cast<unsigned char>(c));
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

void JsonObject::Key(std::string_view key) {
  if (!first_) out_ += style_ == Style::kSpaced ? ", " : ",";
  if (style_ == Style::kPretty) out_ += "\n  ";
  first_ = false;
  out_ += JsonQuote(key);
  out_ += style_ == Style::kCompact ? ":" : ": ";
}

JsonObject& JsonObject::Add(std::string_view key, std::string_view value) {
  Key(key);
  out_ += JsonQuote(value);
  return *this;
}

JsonObject& JsonObject::Add(std::string_view key, int64_t value) {
  Key(key);
  absl::StrAppend(&out_, value);
  return *this;
}

JsonObject& JsonObject::Add(std::string_view key, bool value) {
  Key(key);
  out_ += value ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::AddDouble(std::string_view key, double value, int digits) {
  return AddNumber(key, value, digits, /*fixed=*/false);
}

JsonObject& JsonObject::AddFixed(std::string_view key, double value, int decimals) {
  return AddNumber(key, value, decimals, /*fixed=*/true);
}

JsonObject& JsonObject::AddNumber(std::string_view key, double value, int precision, bool fixed) {
  Key(key);
  if (!std::isfinite(value)) {
    out_ += "null";
  } else if (fixed) {
    absl::StrAppendFormat(&out_, "%.*f", precision, value);
  } else {
    absl::StrAppendFormat(&out_, "%.*g", precision, value);
  }
  return *this;
}

std::string JsonObject::Finish() {
  if (style_ == Style::kPretty && !first_) out_ += "\n";
  out_ += "}";
  return std::move(out_);
}

}  // namespace evasion::api
