// SPDX-License-Identifier: Apache-2.0
// Structured logging for the server on top of spdlog: one line per event with key=value
// fields (text) or one JSON object per line (json). Configure once at startup, before any
// request thread exists; afterwards every function is thread-safe (spdlog _mt sink).
#ifndef EVASION_SERVER_REQUEST_LOG_H_
#define EVASION_SERVER_REQUEST_LOG_H_

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <variant>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "spdlog/spdlog.h"

namespace evasion::server {

struct LogField {
  LogField(std::string_view k, std::string_view v) : key(k), value(v) {}
  LogField(std::string_view k, absl::string_view v)
      : key(k), value(std::string_view(v.data(), v.size())) {}
  LogField(std::string_view k, const char* v) : key(k), value(std::string_view(v)) {}
  LogField(std::string_view k, const std::string& v) : key(k), value(std::string_view(v)) {}
  LogField(std::string_view k, int64_t v) : key(k), value(v) {}
  LogField(std::string_view k, int v) : key(k), value(int64_t{v}) {}
  LogField(std::string_view k, double v) : key(k), value(v) {}

  std::string_view key;
  std::variant<std::string_view, int64_t, double> value;
};

// `format` is "json" or "text"; `level` a spdlog level name. Logs go to stderr.
absl::Status ConfigureLogging(std::string_view format, std::string_view level);

// Logs `event` with `fields`, e.g. text: `event=request method=UpperBound n=10 ...`.
void LogEvent(spdlog::level::level_enum level, std::string_view event,
              std::initializer_list<LogField> fields);

}  // namespace evasion::server

#endif  // EVASION_SERVER_REQUEST_LOG_H_
