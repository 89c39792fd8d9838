// evasion-server: the gRPC + HTTP/JSON strategy service. SIGTERM/SIGINT are received by
// a sigwait loop in main (never handled inside a signal handler) and start the graceful
// shutdown; the process then exits 0. SIGHUP reloads --auth-token-file.
#include <pthread.h>
#include <signal.h>

#include <cstdio>

#include "CLI/CLI.hpp"
#include "server/options.h"
#include "server/request_log.h"
#include "server/server.h"

int main(int argc, char** argv) {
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

  evasion::server::EvasionServer server(options);
  if (absl::Status s = server.Start(); !s.ok()) {
    evasion::server::LogEvent(spdlog::level::critical, "start_failed",
                              {{"message", s.message()}});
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
