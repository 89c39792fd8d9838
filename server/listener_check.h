// SPDX-License-Identifier: Apache-2.0
// ListenerCheck: proves, every interval, that the gRPC listener still accepts. A TCP
// connect alone proves nothing (the kernel completes it from the listen backlog even when
// the process no longer calls accept: grpc 1.51 stops accepting for good after one
// "Failed accept4" on EMFILE, CVE-2023-4785), so a probe must get the server's first
// bytes: its HTTP/2 SETTINGS after the client preface (plaintext), or a TLS handshake
// record after a ClientHello. After `failures` failed probes in a row the check turns
// unhealthy for good (logged; the process should be restarted) and calls `on_unhealthy`
// once. Thread-safe: one thread of its own; healthy() may be read from any thread.
#ifndef EVASION_SERVER_LISTENER_CHECK_H_
#define EVASION_SERVER_LISTENER_CHECK_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "absl/status/status.h"

namespace evasion::server {

struct ListenerProbe {
  // Address to connect to (IPv4, IPv6 with or without brackets, or a name); a wildcard
  // bind address (0.0.0.0, ::) is probed on loopback. Default: 127.0.0.1.
  std::string host = "127.0.0.1";
  int port = 0;
  // Send a TLS ClientHello instead of the HTTP/2 client preface. Default: false.
  bool tls = false;
  // Time allowed for the connect and the first bytes. Default: 2 s.
  int64_t timeout_ms = 2'000;
};

// One probe. OK when the server's first bytes came in time; UNAVAILABLE saying what
// failed (refused, no answer within timeout_ms, closed, not HTTP/2 / TLS);
// RESOURCE_EXHAUSTED when this process could not make the socket (EMFILE) and
// INVALID_ARGUMENT when the host does not resolve: no verdict on the listener.
absl::Status ProbeListener(const ListenerProbe& probe);

// The address a probe of a listener bound to `bind_address` connects to.
std::string ProbeHost(const std::string& bind_address);

class ListenerCheck final {
 public:
  // REQUIRES: interval_ms >= 1, failures >= 1. The probe's timeout is the interval.
  ListenerCheck(ListenerProbe probe, int64_t interval_ms, int failures,
                std::function<void()> on_unhealthy);
  // Stops and joins the thread.
  ~ListenerCheck();
  ListenerCheck(const ListenerCheck&) = delete;
  ListenerCheck& operator=(const ListenerCheck&) = delete;

  void Start();
  bool healthy() const { return healthy_.load(); }
  // The flag healthy() reads, for the HTTP port's /healthz and /readyz.
  const std::atomic<bool>* healthy_flag() const { return &healthy_; }

 private:
  void Loop();

  const ListenerProbe probe_;
  const int64_t interval_ms_;
  const int failures_;
  std::function<void()> on_unhealthy_;
  std::atomic<bool> healthy_{true};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_LISTENER_CHECK_H_
