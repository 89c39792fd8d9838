// SPDX-License-Identifier: Apache-2.0
#include "server/listener_check.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "openssl/ssl.h"
#include "server/request_log.h"

namespace evasion::server {
namespace {

using SteadyClock = std::chrono::steady_clock;

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

int MillisUntil(SteadyClock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
  return left.count() <= 0 ? 0 : static_cast<int>(std::min<int64_t>(left.count(), 1 << 30));
}

// Waits for `events` on `fd` until `deadline`; false on timeout.
bool WaitFor(int fd, short events, SteadyClock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = poll(&p, 1, MillisUntil(deadline));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return false;
  }
}

absl::Status SendAll(int fd, std::string_view bytes, SteadyClock::time_point deadline) {
  while (!bytes.empty()) {
    const ssize_t n = send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (!WaitFor(fd, POLLOUT, deadline)) {
        return absl::UnavailableError("the listener took no bytes within the timeout");
      }
    } else {
      return absl::UnavailableError(absl::StrCat("send failed: ", std::strerror(errno)));
    }
  }
  return absl::OkStatus();
}

// Reads until `want` bytes have come or the deadline passes.
absl::Status ReadAtLeast(int fd, std::size_t want, std::string* out,
                         SteadyClock::time_point deadline, int64_t timeout_ms) {
  char buf[512];
  while (out->size() < want) {
    const ssize_t n = recv(fd, buf, sizeof(buf), 0);
    if (n > 0) {
      out->append(buf, static_cast<std::size_t>(n));
    } else if (n == 0) {
      return absl::UnavailableError("the listener closed the connection before answering");
    } else if (errno == EAGAIN || errno == EINTR) {
      if (!WaitFor(fd, POLLIN, deadline)) {
        return absl::UnavailableError(absl::StrCat(
            "no answer within ", timeout_ms,
            " ms (--listener-check-interval-ms): the connection was made but the server "
            "did not accept it"));
      }
    } else {
      return absl::UnavailableError(absl::StrCat("recv failed: ", std::strerror(errno)));
    }
  }
  return absl::OkStatus();
}

// The bytes of a TLS ClientHello offering h2, made by OpenSSL into a memory BIO.
absl::Status MakeClientHello(std::string* out) {
  SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
  if (ctx == nullptr) return absl::InternalError("SSL_CTX_new failed");
  SSL* ssl = SSL_new(ctx);
  SSL_CTX_free(ctx);  // the SSL holds its own reference
  if (ssl == nullptr) return absl::InternalError("SSL_new failed");
  BIO* rbio = BIO_new(BIO_s_mem());
  BIO* wbio = BIO_new(BIO_s_mem());
  SSL_set_bio(ssl, rbio, wbio);  // owned by ssl from here
  static constexpr unsigned char kAlpn[] = {2, 'h', '2'};
  SSL_set_alpn_protos(ssl, kAlpn, sizeof(kAlpn));
  SSL_set_connect_state(ssl);
  (void)SSL_do_handshake(ssl);  // wants to read: the ClientHello is in wbio
  char* data = nullptr;
  const long size = BIO_get_mem_data(wbio, &data);
  if (size > 0) out->assign(data, static_cast<std::size_t>(size));
  SSL_free(ssl);
  if (out->empty()) return absl::InternalError("OpenSSL wrote no ClientHello");
  return absl::OkStatus();
}

}  // namespace

std::string ProbeHost(const std::string& bind_address) {
  std::string host = bind_address;
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  if (host.empty() || host == "0.0.0.0") return "127.0.0.1";
  if (host == "::") return "::1";
  return host;
}

absl::Status ProbeListener(const ListenerProbe& probe) {
  const auto deadline = SteadyClock::now() + std::chrono::milliseconds(probe.timeout_ms);
  const std::string host = ProbeHost(probe.host);
  // Numeric addresses need no lookup; a name (e.g. localhost) is resolved each probe.
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(probe.port);
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &found);
      rc != 0 || found == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("listener check: --bind-address ", host,
                                                   " does not resolve: ", gai_strerror(rc)));
  }
  sockaddr_storage addr{};
  const socklen_t addr_len = found->ai_addrlen;
  std::memcpy(&addr, found->ai_addr, std::min<std::size_t>(found->ai_addrlen, sizeof(addr)));
  freeaddrinfo(found);
  Fd fd(socket(addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) {
    return absl::ResourceExhaustedError(
        absl::StrCat("listener check: no socket for the probe: ", std::strerror(errno)));
  }
  if (connect(fd.get(), reinterpret_cast<sockaddr*>(&addr), addr_len) != 0) {
    if (errno != EINPROGRESS) {
      return absl::UnavailableError(
          absl::StrCat("connect to ", host, ":", probe.port, " failed: ", std::strerror(errno)));
    }
    if (!WaitFor(fd.get(), POLLOUT, deadline)) {
      return absl::UnavailableError(absl::StrCat("connect to ", host, ":", probe.port,
                                                 " took over ", probe.timeout_ms, " ms"));
    }
    int err = 0;
    socklen_t len = sizeof(err);
    getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) {
      return absl::UnavailableError(
          absl::StrCat("connect to ", host, ":", probe.port, " failed: ", std::strerror(err)));
    }
  }
  std::string hello;
  if (probe.tls) {
    if (absl::Status s = MakeClientHello(&hello); !s.ok()) return s;
  } else {
    // The client connection preface, then an empty SETTINGS frame (RFC 9113 3.4).
    static constexpr char kPreface[] =
        "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\x00\x00\x00\x04\x00\x00\x00\x00\x00";
    hello.assign(kPreface, sizeof(kPreface) - 1);
  }
  if (absl::Status s = SendAll(fd.get(), hello, deadline); !s.ok()) return s;
  std::string answer;
  // TLS: a record header (5 bytes); HTTP/2: a frame header (9 bytes).
  const std::size_t want = probe.tls ? 5 : 9;
  if (absl::Status s = ReadAtLeast(fd.get(), want, &answer, deadline, probe.timeout_ms); !s.ok()) {
    return s;
  }
  const auto type = static_cast<unsigned char>(answer[probe.tls ? 0 : 3]);
  if (probe.tls ? type != 0x16 : type != 0x04) {  // handshake record; SETTINGS frame
    return absl::UnavailableError(
        absl::StrCat("the listener answered, but not with ",
                     probe.tls ? "a TLS handshake record" : "HTTP/2 SETTINGS",
                     " (first byte of interest 0x", absl::Hex(type), ")"));
  }
  return absl::OkStatus();
}

ListenerCheck::ListenerCheck(ListenerProbe probe, int64_t interval_ms, int failures,
                             std::function<void()> on_unhealthy)
    : probe_(std::move(probe)),
      interval_ms_(interval_ms),
      failures_(failures),
      on_unhealthy_(std::move(on_unhealthy)) {}

ListenerCheck::~ListenerCheck() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ListenerCheck::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Loop(); });
}

void ListenerCheck::Loop() {
  int failed = 0;
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    if (cv_.wait_for(lock, std::chrono::milliseconds(interval_ms_), [this] { return stop_; })) {
      return;
    }
    lock.unlock();
    const absl::Status s = ProbeListener(probe_);
    lock.lock();
    if (stop_) return;
    if (s.ok()) {
      if (failed > 0) {
        LogEvent(spdlog::level::info, "grpc_listener_check_passed",
                 {{"after_failures", static_cast<int64_t>(failed)}});
      }
      failed = 0;
      continue;
    }
    if (s.code() == absl::StatusCode::kResourceExhausted ||
        s.code() == absl::StatusCode::kInvalidArgument) {
      // Out of descriptors, or the name did not resolve: no verdict on the listener.
      LogEvent(spdlog::level::warn, "grpc_listener_check_skipped", {{"message", s.message()}});
      continue;
    }
    ++failed;
    LogEvent(spdlog::level::warn, "grpc_listener_check_failed",
             {{"failures", static_cast<int64_t>(failed)},
              {"limit", static_cast<int64_t>(failures_)},
              {"message", s.message()}});
    if (failed >= failures_) {
      healthy_.store(false);
      LogEvent(spdlog::level::critical, "grpc_listener_unhealthy",
               {{"failures", static_cast<int64_t>(failed)},
                {"message",
                 "the gRPC port no longer accepts connections; /healthz, /readyz "
                 "and gRPC health now report not serving: restart the process"}});
      lock.unlock();
      if (on_unhealthy_) on_unhealthy_();
      return;
    }
  }
}

}  // namespace evasion::server
