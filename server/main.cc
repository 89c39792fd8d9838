// SPDX-License-Identifier: Apache-2.0
// evasion-server: the gRPC + HTTP/JSON strategy service. SIGTERM/SIGINT are received by
// a sigwait loop in main (never handled inside a signal handler) and start the graceful
// shutdown; the process then exits 0. SIGHUP reloads --auth-token-file.
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>

#include <cstdio>

#include "CLI/CLI.hpp"
#include "absl/synchronization/mutex.h"
#include "server/options.h"
#include "server/request_log.h"
#include "server/server.h"

int main(int argc, char** argv) {
  // Debian builds abseil without NDEBUG, which leaves absl::Mutex's deadlock detection on:
  // gRPC's mutexes then keep a global lock graph with stack traces (GraphCycles). Off, a
  // health Check costs 53.1 k instead of 58.6 k instructions in the server (callgrind,
  // docs/benchmarks.md). A release server does not pay for a debugging aid; turn it off
  // before any thread exists.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  evasion::server::ServerOptions options;
  CLI::App app{
      "evasion-server: cooperative evasion strategy service (gRPC, HTTP/JSON, "
      "Prometheus metrics)"};
  evasion::server::AddFlags(app, &options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints --help, or the error
    return code == 0 ? 0 : 2;
  }

  if (absl::Status s = options.Validate(); !s.ok()) {
    std::fprintf(stderr, "evasion-server: %s\n", std::string(s.message()).c_str());
    return 2;
  }
  if (absl::Status s = evasion::server::ConfigureLogging(options.log_format, options.log_level);
      !s.ok()) {
    std::fprintf(stderr, "evasion-server: %s\n", std::string(s.message()).c_str());
    return 2;
  }

  // Block the signals before any thread exists so every thread inherits the mask and
  // only sigwait below receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // Every HTTP connection and gRPC connection is a descriptor: raise the soft limit to the
  // hard one, as servers do (docs/deploy.md says what to set the hard limit to).
  // The gRPC listener's self-check (server/listener_check.h) catches what a low limit
  // still does to grpc 1.51's accept loop (CVE-2023-4785).
  rlimit fds{};
  if (getrlimit(RLIMIT_NOFILE, &fds) == 0 && fds.rlim_cur < fds.rlim_max) {
    const rlim_t soft = fds.rlim_cur;
    fds.rlim_cur = fds.rlim_max;
    const bool raised = setrlimit(RLIMIT_NOFILE, &fds) == 0;
    evasion::server::LogEvent(
        raised ? spdlog::level::info : spdlog::level::warn,
        raised ? "fd_limit_raised" : "fd_limit_not_raised",
        {{"from", static_cast<int64_t>(soft)}, {"to", static_cast<int64_t>(fds.rlim_max)}});
  }
  if (getrlimit(RLIMIT_NOFILE, &fds) == 0 &&
      fds.rlim_cur < static_cast<rlim_t>(options.http_max_connections) + 64) {
    evasion::server::LogEvent(
        spdlog::level::warn, "fd_limit_low",
        {{"fd_limit", static_cast<int64_t>(fds.rlim_cur)},
         {"http_max_connections", static_cast<int64_t>(options.http_max_connections)},
         {"message",
          "raise the hard RLIMIT_NOFILE (ulimit -Hn) or lower "
          "--http-max-connections; see docs/deploy.md"}});
  }

  evasion::server::EvasionServer server(options);
  if (absl::Status s = server.Start(); !s.ok()) {
    evasion::server::LogEvent(spdlog::level::critical, "start_failed", {{"message", s.message()}});
    // A flag's file that cannot be read or is not valid is bad input, like a bad flag.
    return s.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  int received = 0;
  // SIGHUP reloads the token file (certificates need a restart); the others stop.
  while (sigwait(&signals, &received) == 0 && received == SIGHUP) {
    evasion::server::LogEvent(spdlog::level::info, "signal", {{"signal", "SIGHUP"}});
    (void)server.ReloadTokens();
  }
  evasion::server::LogEvent(spdlog::level::info, "signal",
                            {{"signal", received == SIGTERM ? "SIGTERM" : "SIGINT"}});
  server.Shutdown();
  return 0;
}
