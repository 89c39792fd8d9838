// SPDX-License-Identifier: Apache-2.0
// The gRPC listener's self-check (server/listener_check.h) against local sockets: a
// listener that never calls accept() (the CVE-2023-4785 state: the kernel still completes
// the connect from the backlog) fails the probe, one that answers with HTTP/2 SETTINGS
// passes, one that answers with something else or closes fails, a closed port fails, and
// ListenerCheck turns unhealthy after exactly `failures` failed probes, calling back once.
#include "server/listener_check.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "evasion/testing/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace evasion::server {
namespace {

using ::evasion::testing::StatusIs;
using ::testing::HasSubstr;

// A loopback listener on a free port that accepts only when told to.
class Listener {
 public:
  Listener() {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    EXPECT_EQ(listen(fd_, 16), 0);
    socklen_t len = sizeof(a);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~Listener() {
    if (server_.joinable()) server_.join();
    close(fd_);
  }
  int port() const { return port_; }
  // Accepts one connection, reads the preface, writes `answer` and closes.
  void AnswerOnce(std::string answer) {
    server_ = std::thread([this, answer = std::move(answer)] {
      const int c = accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      char buf[64];
      (void)!read(c, buf, sizeof(buf));
      if (!answer.empty()) (void)!write(c, answer.data(), answer.size());
      close(c);
    });
  }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::thread server_;
};

ListenerProbe ProbeOf(int port, int64_t timeout_ms = 300) {
  ListenerProbe p;
  p.host = "127.0.0.1";
  p.port = port;
  p.timeout_ms = timeout_ms;
  return p;
}

TEST(ProbeListener, ListenerThatNeverAcceptsFailsAlthoughTheConnectSucceeds) {
  Listener l;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ProbeListener(ProbeOf(l.port())),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("did not accept")));
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(290));
}

TEST(ProbeListener, Http2SettingsPasses) {
  Listener l;
  l.AnswerOnce(std::string("\x00\x00\x00\x04\x00\x00\x00\x00\x00", 9));
  EXPECT_TRUE(ProbeListener(ProbeOf(l.port(), 5000)).ok());
}

TEST(ProbeListener, AnswerThatIsNotSettingsFails) {
  Listener l;
  l.AnswerOnce("HTTP/1.1 400 Bad Request\r\n\r\n");
  EXPECT_THAT(ProbeListener(ProbeOf(l.port(), 5000)),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("HTTP/2 SETTINGS")));
}

TEST(ProbeListener, ClosedWithoutAnswerFails) {
  Listener l;
  l.AnswerOnce("");
  EXPECT_THAT(ProbeListener(ProbeOf(l.port(), 5000)),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("closed")));
}

TEST(ProbeListener, ClosedPortFails) {
  int port;
  {
    Listener l;
    port = l.port();
  }
  EXPECT_THAT(ProbeListener(ProbeOf(port)),
              StatusIs(absl::StatusCode::kUnavailable, HasSubstr("failed")));
}

TEST(ProbeListener, TlsProbeWantsAHandshakeRecord) {
  Listener l;
  l.AnswerOnce(std::string("\x16\x03\x03\x00\x02\x02\x00", 7));  // a handshake record
  ListenerProbe p = ProbeOf(l.port(), 5000);
  p.tls = true;
  EXPECT_TRUE(ProbeListener(p).ok());
}

TEST(ProbeHost, WildcardsAreProbedOnLoopback) {
  EXPECT_EQ(ProbeHost("0.0.0.0"), "127.0.0.1");
  EXPECT_EQ(ProbeHost("::"), "::1");
  EXPECT_EQ(ProbeHost("[::]"), "::1");
  EXPECT_EQ(ProbeHost("[::1]"), "::1");
  EXPECT_EQ(ProbeHost("10.1.2.3"), "10.1.2.3");
}

TEST(ListenerCheck, TurnsUnhealthyAfterExactlyTheFailuresAndCallsBackOnce) {
  Listener l;  // never accepts
  std::atomic<int> calls{0};
  ListenerCheck check(ProbeOf(l.port()), 100, 3, [&] { ++calls; });
  check.Start();
  EXPECT_TRUE(check.healthy());
  // Each round: 100 ms wait + 100 ms probe; the third failure comes after ~600 ms.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(check.healthy());  // one failure so far
  for (int i = 0; i < 300 && check.healthy(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(check.healthy());
  EXPECT_FALSE(check.healthy_flag()->load());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(calls.load(), 1);
}

}  // namespace
}  // namespace evasion::server
