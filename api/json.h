// SPDX-License-Identifier: Apache-2.0
// Strict proto3 JSON for evasion.v1 messages: unknown fields and malformed JSON are
// InvalidArgument errors; output uses the proto3 JSON mapping with original field names
// and always prints fields that hold default values (so "total_time": 0 is visible).
// JsonObject is the one writer of the other JSON the project prints (HTTP error bodies,
// JSON log lines, the CLI's health answer). Thread-safe: the per-type field tables that
// ParseJson and ToJson share are built once under a mutex and then read without locks.
#ifndef EVASION_API_JSON_H_
#define EVASION_API_JSON_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/message.h"

namespace evasion::api {

// Parses `json` into `message` (cleared first). Errors: InvalidArgument
// "request body is not valid JSON for evasion.v1.X: <parser message>".
absl::Status ParseJson(std::string_view json, google::protobuf::Message* message);

// Prints `message` as JSON. `pretty` adds newlines and two-space indentation.
std::string ToJson(const google::protobuf::Message& message, bool pretty = false);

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
  Style style_;
  std::string out_ = "{";
  bool first_ = true;
};

// `s` as a JSON string literal, quotes included.
std::string JsonQuote(std::string_view s);

// The same text as ToJson(message) (not pretty), always from protobuf's own printer:
// slow and memory-hungry for large messages; the reference for tests.
std::string ToJsonWithProtobuf(const google::protobuf::Message& message);

// The printer ToJson tries first (compact only): the same text as protobuf's, written by
// a reflection walk. False when `message` holds something it leaves to protobuf (a float,
// a map, a well-known type, a non-finite double, a string that needs escaping); `out` is
// then unspecified. Exposed for tests.
bool ToJsonWithoutProtobuf(const google::protobuf::Message& message, std::string* out);

}  // namespace evasion::api

#endif  // EVASION_API_JSON_H_
