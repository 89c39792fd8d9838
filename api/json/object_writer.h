// SPDX-License-Identifier: Apache-2.0
// The small JSON writer of everything the project prints that is not an evasion.v1
// message: HTTP error bodies, JSON log lines, the CLI's health answer. A flat object
// built key by key; strings escaped as RFC 8259 asks. A JsonObject is a value used by one
// thread; JsonQuote is a pure function. Its own library (evasion_json_writer), so the
// logger and the error bodies need nothing else of api/. Implements no lemma.
#ifndef EVASION_API_JSON_OBJECT_WRITER_H_
#define EVASION_API_JSON_OBJECT_WRITER_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/str_cat.h"

namespace evasion::api {

// A flat JSON object built key by key, in order: {"code": "X", "message": "..."}.
// Strings are escaped (RFC 8259: quote, backslash, control characters).
class JsonObject {
 public:
  enum class Style {
    kSpaced,   // {"a": 1, "b": "x"}: error bodies
    kCompact,  // {"a":1,"b":"x"}: log lines
    kPretty,   // one member per line, two-space indent: the CLI's --pretty
  };
  explicit JsonObject(Style style = Style::kSpaced) : style_(style) {}

  JsonObject& Add(std::string_view key, std::string_view value);
  JsonObject& Add(std::string_view key, const char* value) {
    return Add(key, std::string_view(value));
  }
  JsonObject& Add(std::string_view key, int64_t value);
  JsonObject& Add(std::string_view key, bool value);
  // `value` with `decimals` digits after the point; non-finite values print as null.
  JsonObject& AddFixed(std::string_view key, double value, int decimals);
  // `value` as %.<digits>g (17 round-trips every double); non-finite values print as null.
  JsonObject& AddDouble(std::string_view key, double value, int digits = 17);
  // An array of integers: "key": [1,2,3] (no spaces inside, in every style).
  template <class Int>
  JsonObject& AddIntegers(std::string_view key, const std::vector<Int>& values) {
    Key(key);
    out_ += '[';
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i > 0) out_ += ',';
      absl::StrAppend(&out_, values[i]);
    }
    out_ += ']';
    return *this;
  }

  // The object, closed. The writer is not used afterwards.
  std::string Finish();

 private:
  void Key(std::string_view key);
  // `value` as %.<precision>f (`fixed`) or %.<precision>g; null when not finite.
  JsonObject& AddNumber(std::string_view key, double value, int precision, bool fixed);
  Style style_;
  std::string out_ = "{";
  bool first_ = true;
};

// `s` as a JSON string literal, quotes included.
std::string JsonQuote(std::string_view s);

}  // namespace evasion::api

#endif  // EVASION_API_JSON_OBJECT_WRITER_H_
