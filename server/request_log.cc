#include "server/request_log.h"

#include <atomic>
#include <cstdio>
#include <memory>

#include "absl/strings/str_cat.h"
#include "grpc/support/log.h"
#include "server/status_mapping.h"
#include "spdlog/sinks/stdout_sinks.h"

namespace evasion::server {
namespace {

// Written once by ConfigureLogging before request threads start.
std::atomic<bool> g_json{false};

absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

void AppendValue(std::string& out, const LogField& f, bool json) {
  if (const auto* s = std::get_if<std::string_view>(&f.value)) {
    const bool quote = json || s->empty() || s->find_first_of(" \"=") != s->npos;
    if (quote) {
      absl::StrAppend(&out, "\"", JsonEscape(*s), "\"");
    } else {
      out.append(s->data(), s->size());
    }
  } else if (const auto* i = std::get_if<int64_t>(&f.value)) {
    absl::StrAppend(&out, *i);
  } else {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.3f", std::get<double>(f.value));
    out += buf;
  }
}

// gRPC's own log lines (gpr_log) become events of ours, at our level and in our format.
void GrpcLogToSpdlog(gpr_log_func_args* args) {
  const spdlog::level::level_enum level = args->severity == GPR_LOG_SEVERITY_ERROR
                                              ? spdlog::level::err
                                          : args->severity == GPR_LOG_SEVERITY_INFO
                                              ? spdlog::level::info
                                              : spdlog::level::debug;
  LogEvent(level, "grpc",
           {{"message", args->message == nullptr ? "" : args->message},
            {"file", args->file == nullptr ? "" : args->file},
            {"line", static_cast<int64_t>(args->line)}});
}

}  // namespace

absl::Status ConfigureLogging(std::string_view format, std::string_view level) {
  if (format != "json" && format != "text") {
    return absl::InvalidArgumentError(
        absl::StrCat("--log-format must be json or text (got ", A(format), ")"));
  }
  const auto lvl = spdlog::level::from_str(std::string(level));
  if (lvl == spdlog::level::off && level != "off") {
    return absl::InvalidArgumentError(absl::StrCat("--log-level is unknown (got ", A(level), ")"));
  }
  g_json.store(format == "json");
  auto logger = std::make_shared<spdlog::logger>(
      "evasion", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  if (format == "json") {
    logger->set_pattern(R"({"ts":"%Y-%m-%dT%H:%M:%S.%e%z","level":"%l",%v})");
  } else {
    logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z %l %v");
  }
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
  const bool json = g_json.load(std::memory_order_relaxed);
  std::string line;
  if (json) {
    absl::StrAppend(&line, "\"event\":\"", JsonEscape(event), "\"");
    for (const auto& f : fields) {
      absl::StrAppend(&line, ",\"", JsonEscape(f.key), "\":");
      AppendValue(line, f, true);
    }
  } else {
    absl::StrAppend(&line, "event=", A(event));
    for (const auto& f : fields) {
      absl::StrAppend(&line, " ", A(f.key), "=");
      AppendValue(line, f, false);
    }
  }
  spdlog::default_logger_raw()->log(level, "{}", line);
}

}  // namespace evasion::server
