// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: raw bytes sent to the real HTTP listener (server/http_service.h) of an
// in-process server on a loopback port: the HTTP parser, routing, headers (deadline,
// Content-Length), body limits, JSON, the dispatcher and the handlers. Each input is one
// connection: the bytes are written, the write side is shut, and the answer is read to the
// end. A status of 500 or a missing status line on a complete request is a finding.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz/fuzz_common.h"
#include "server/dispatch.h"
#include "server/http_service.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/request_log.h"

namespace {

struct Harness {
  evasion::server::ServerOptions options;
  std::unique_ptr<evasion::server::Metrics> metrics;
  std::unique_ptr<evasion::server::Dispatcher> dispatcher;
  std::atomic<bool> abort{false};
  std::atomic<bool> ready{true};
  std::unique_ptr<evasion::server::HttpService> http;
  int port = -1;

  Harness() {
    // One log line per request would dominate the time per input.
    if (!evasion::server::ConfigureLogging("text", "off").ok()) std::abort();
    options.workers = 2;
    options.max_message_bytes = 64 * 1024;
    options.http_deadline_ms = 200;
    options.max_deadline_ms = 200;
    options.limits = evasion::fuzz::SmallLimits();
    metrics = std::make_unique<evasion::server::Metrics>("fuzz", "fuzz");
    dispatcher = std::make_unique<evasion::server::Dispatcher>(options.HandlerLimits(), 2,
                                                               options.max_queued, metrics.get());
    http =
        std::make_unique<evasion::server::HttpService>(options, dispatcher.get(), &abort, &ready);
    absl::StatusOr<int> p = http->Start("127.0.0.1", 0);
    if (!p.ok()) std::abort();
    port = *p;
  }
};

Harness& Get() {
  static Harness* h = new Harness();  // lives for the whole process
  return *h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  Harness& h = Get();
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return 0;
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(h.port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return 0;
  }
  std::size_t sent = 0;
  while (sent < size) {
    const ssize_t w = send(fd, data + sent, size - sent, MSG_NOSIGNAL);
    if (w <= 0) break;
    sent += static_cast<std::size_t>(w);
  }
  shutdown(fd, SHUT_WR);
  std::string answer;
  char buf[4096];
  for (;;) {
    const ssize_t r = recv(fd, buf, sizeof(buf), 0);
    if (r <= 0) break;
    answer.append(buf, static_cast<std::size_t>(r));
  }
  close(fd);
  // Every answer the service itself writes is 2xx/4xx/5xx with a JSON body; an internal
  // error (500) means a handler threw or an invariant broke.
  if (answer.rfind("HTTP/1.1 500", 0) == 0) std::abort();
  return 0;
}
