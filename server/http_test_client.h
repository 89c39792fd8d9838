// SPDX-License-Identifier: Apache-2.0
// A small blocking HTTP/1.1 client for the in-process server tests: one connection per
// request (Connection: close), a read timeout, optional TLS with a client certificate
// (OpenSSL). Deliberately independent of the server's HTTP stack (Beast) so the tests
// check the wire format, not a shared parser. Not thread-safe; one client per thread.
#ifndef EVASION_TESTS_SERVER_HTTP_TEST_CLIENT_H_
#define EVASION_TESTS_SERVER_HTTP_TEST_CLIENT_H_

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace evasion::server::testing {

using HttpHeaders = std::vector<std::pair<std::string, std::string>>;

struct HttpReplyData {
  int status = 0;
  std::string body;
  HttpHeaders headers;
  // Value of the first header called `name` (case-insensitive), or "".
  std::string get_header_value(const std::string& name) const {
    for (const auto& [k, v] : headers) {
      if (strcasecmp(k.c_str(), name.c_str()) == 0) return v;
    }
    return "";
  }
};

// Empty when the request failed (connect, TLS handshake, timeout, reset, bad reply).
class HttpResult {
 public:
  HttpResult() = default;
  explicit HttpResult(HttpReplyData d) : data_(std::move(d)) {}
  explicit operator bool() const { return data_.has_value(); }
  const HttpReplyData* operator->() const { return &*data_; }
  const HttpReplyData& operator*() const { return *data_; }
  std::string error;  // why it failed

 private:
  std::optional<HttpReplyData> data_;
};

struct HttpClientTls {
  std::string ca_file;    // trust anchor for the server's certificate
  std::string cert_file;  // optional client certificate (PEM) ...
  std::string key_file;   // ... and its key
};

class HttpClient {
 public:
  HttpClient(std::string host, int port) : host_(std::move(host)), port_(port) {}
  ~HttpClient() { stop(); }
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  void set_read_timeout(int seconds, int microseconds) {
    timeout_ = timeval{seconds, microseconds};
  }
  void set_tls(HttpClientTls tls) { tls_ = std::move(tls); }
  // Closes the connection of a request in progress in another thread, if any.
  void stop() {
    const int fd = fd_.exchange(-1);
    if (fd >= 0) ::shutdown(fd, SHUT_RDWR);
  }

  HttpResult Get(const std::string& path, const HttpHeaders& headers = {}) {
    return Send("GET", path, headers, nullptr, "");
  }
  HttpResult Post(const std::string& path, const HttpHeaders& headers, const std::string& body,
                  const std::string& content_type) {
    return Send("POST", path, headers, &body, content_type);
  }
  HttpResult Post(const std::string& path, const std::string& body,
                  const std::string& content_type) {
    return Send("POST", path, {}, &body, content_type);
  }

 private:
  void Release(int fd, SSL* ssl, SSL_CTX* ctx) {
    if (ssl != nullptr) SSL_free(ssl);
    if (ctx != nullptr) SSL_CTX_free(ctx);
    int expected = fd;
    fd_.compare_exchange_strong(expected, -1);
    if (fd >= 0) ::close(fd);
  }
  HttpResult Fail(const std::string& why, int fd, SSL* ssl, SSL_CTX* ctx) {
    Release(fd, ssl, ctx);
    HttpResult r;
    r.error = why;
    return r;
  }

  HttpResult Send(const std::string& method, const std::string& path, const HttpHeaders& headers,
                  const std::string* body, const std::string& content_type) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return Fail("socket", -1, nullptr, nullptr);
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout_, sizeof(timeout_));
    setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout_, sizeof(timeout_));
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port_));
    inet_pton(AF_INET, host_.c_str(), &addr.sin_addr);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      return Fail("connect", fd, nullptr, nullptr);
    }
    fd_.store(fd);
    SSL_CTX* ctx = nullptr;
    SSL* ssl = nullptr;
    if (tls_) {
      ctx = SSL_CTX_new(TLS_client_method());
      SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER, nullptr);
      if (SSL_CTX_load_verify_locations(ctx, tls_->ca_file.c_str(), nullptr) != 1) {
        return Fail("load CA", fd, ssl, ctx);
      }
      if (!tls_->cert_file.empty() &&
          (SSL_CTX_use_certificate_chain_file(ctx, tls_->cert_file.c_str()) != 1 ||
           SSL_CTX_use_PrivateKey_file(ctx, tls_->key_file.c_str(), SSL_FILETYPE_PEM) != 1)) {
        return Fail("load client certificate", fd, ssl, ctx);
      }
      ssl = SSL_new(ctx);
      SSL_set_fd(ssl, fd);
      SSL_set1_host(ssl, host_.c_str());
      if (SSL_connect(ssl) != 1) return Fail("TLS handshake", fd, ssl, ctx);
    }
    std::string out = method + " " + path + " HTTP/1.1\r\nHost: " + host_ + ":" +
                      std::to_string(port_) + "\r\nConnection: close\r\n";
    for (const auto& [k, v] : headers) out += k + ": " + v + "\r\n";
    if (body != nullptr) {
      out += "Content-Type: " + content_type +
             "\r\nContent-Length: " + std::to_string(body->size()) + "\r\n\r\n" + *body;
    } else {
      out += "\r\n";
    }
    std::size_t sent = 0;
    while (sent < out.size()) {
      const int n =
          ssl != nullptr
              ? SSL_write(ssl, out.data() + sent, static_cast<int>(out.size() - sent))
              : static_cast<int>(::send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL));
      // The server may answer (413) and stop reading before the whole body is sent.
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    std::string in;
    char buf[16384];
    for (;;) {
      const int n = ssl != nullptr ? SSL_read(ssl, buf, sizeof(buf))
                                   : static_cast<int>(::recv(fd, buf, sizeof(buf), 0));
      if (n <= 0) break;
      in.append(buf, static_cast<std::size_t>(n));
    }
    const std::size_t end = in.find("\r\n\r\n");
    if (in.rfind("HTTP/1.", 0) != 0 || end == std::string::npos) {
      return Fail("no complete reply", fd, ssl, ctx);
    }
    HttpReplyData d;
    d.status = std::stoi(in.substr(9, 3));
    std::size_t line = in.find("\r\n") + 2;
    while (line < end) {
      const std::size_t eol = in.find("\r\n", line);
      const std::string h = in.substr(line, eol - line);
      const std::size_t colon = h.find(':');
      if (colon != std::string::npos) {
        std::size_t v = colon + 1;
        while (v < h.size() && h[v] == ' ') ++v;
        d.headers.emplace_back(h.substr(0, colon), h.substr(v));
      }
      line = eol + 2;
    }
    d.body = in.substr(end + 4);
    const std::string length = d.get_header_value("Content-Length");
    if (!length.empty() && d.body.size() != std::stoul(length)) {
      return Fail("short body", fd, ssl, ctx);
    }
    Release(fd, ssl, ctx);
    return HttpResult(std::move(d));
  }

  std::string host_;
  int port_;
  timeval timeout_{60, 0};
  std::optional<HttpClientTls> tls_;
  std::atomic<int> fd_{-1};
};

}  // namespace evasion::server::testing

#endif  // EVASION_TESTS_SERVER_HTTP_TEST_CLIENT_H_
