// SPDX-License-Identifier: Apache-2.0
#include "server/request_log.h"

#include <atomic>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "api/json/object_writer.h"
#include "grpc/support/log.h"
#include "server/status_mapping.h"
#include "server/string_view.h"
#include "spdlog/sinks/stdout_sinks.h"

namespace evasion::server {
namespace {

// Written once by ConfigureLogging before request threads start.
std::atomic<bool> g_json{false};

constexpr int kDecimals = 3;  // doubles (latencies in ms) print with three decimals

// text: key=value, with the value quoted (and escaped) when it holds a space, '"' or '='.
void AppendText(std::string& out, const LogField& f) {
  absl::StrAppend(&out, " ", ViewAs<absl::string_view>(f.key), "=");
  if (const auto* s = std::get_if<std::string_view>(&f.value)) {
    const bool quote = s->empty() || s->find_first_of(" \"=") != s->npos;
    absl::StrAppend(&out, quote ? api::JsonQuote(*s) : std::string(*s));
  } else if (const auto* i = std::get_if<int64_t>(&f.value)) {
    absl::StrAppend(&out, *i);
  } else {
    absl::StrAppendFormat(&out, "%.*f", kDecimals, std::get<double>(f.value));
  }
}

void AddJson(api::JsonObject& line, const LogField& f) {
  if (const auto* s = std::get_if<std::string_view>(&f.value)) {
    line.Add(f.key, *s);
  } else if (const auto* i = std::get_if<int64_t>(&f.value)) {
    line.Add(f.key, *i);
  } else {
    line.AddFixed(f.key, std::get<double>(f.value), kDecimals);
  }
}

// gRPC's own log lines (gpr_log) become events of ours, at our level and in our format.
void GrpcLogToSpdlog(gpr_log_func_args* args) {
  const spdlog::level::level_enum level =
      args->severity == GPR_LOG_SEVERITY_ERROR  ? spdlog::level::err
      : args->severity == GPR_LOG_SEVERITY_INFO ? spdlog::level::info
                                                : spdlog::level::debug;
  LogEvent(level, "grpc",
           {{"message", args->message == nullptr ? "" : args->message},
            {"file", args->file == nullptr ? "" : args->file},
            {"line", static_cast<int64_t>(args->line)}});
}

}  // namespace

absl::Status ConfigureLogging(std::string_view format, std::string_view level) {
  if (format != "json" && format != "text") {
    return absl::InvalidArgumentError(absl::StrCat("--log-format must be json or text (got ",
                                                   ViewAs<absl::string_view>(format), ")"));
  }
  const auto lvl = spdlog::level::from_str(std::string(level));
  if (lvl == spdlog::level::off && level != "off") {
    return absl::InvalidArgumentError(
        absl::StrCat("--log-level is unknown (got ", ViewAs<absl::string_view>(level), ")"));
  }
  g_json.store(format == "json");
  auto logger = std::make_shared<spdlog::logger>("evasion",
                                                 std::make_shared<spdlog::sinks::stderr_sink_mt>());
  // JSON lines are whole objects from api::JsonObject; spdlog adds nothing to them.
  logger->set_pattern(format == "json" ? "%v" : "%Y-%m-%dT%H:%M:%S.%e%z %l %v");
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
  // gRPC formats only what passes its verbosity, so set it from ours too.
  gpr_set_log_verbosity(lvl <= spdlog::level::debug  ? GPR_LOG_SEVERITY_DEBUG
                        : lvl <= spdlog::level::info ? GPR_LOG_SEVERITY_INFO
                                                     : GPR_LOG_SEVERITY_ERROR);
  gpr_set_log_function(GrpcLogToSpdlog);
  return absl::OkStatus();
}

void LogEvent(spdlog::level::level_enum level, std::string_view event,
              std::initializer_list<LogField> fields) {
  if (!spdlog::default_logger_raw()->should_log(level)) return;
  std::string line;
  if (g_json.load(std::memory_order_relaxed)) {
    const spdlog::string_view_t name = spdlog::level::to_string_view(level);
    api::JsonObject json(api::JsonObject::Style::kCompact);
    json.Add("ts", absl::FormatTime("%Y-%m-%dT%H:%M:%E3S%Ez", absl::Now(), absl::LocalTimeZone()))
        .Add("level", ViewAs<std::string_view>(name))
        .Add("event", event);
    for (const auto& f : fields) AddJson(json, f);
    line = json.Finish();
  } else {
    absl::StrAppend(&line, "event=", ViewAs<absl::string_view>(event));
    for (const auto& f : fields) AppendText(line, f);
  }
  spdlog::default_logger_raw()->log(level, "{}", line);
}

}  // namespace evasion::server
