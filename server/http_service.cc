// SPDX-License-Identifier: Apache-2.0
#include "server/http_service.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/json.h"
#include "api/shorten.h"
#include "boost/asio/ip/tcp.hpp"
#include "boost/asio/ssl.hpp"
#include "boost/asio/strand.hpp"
#include "boost/beast/core.hpp"
#include "boost/beast/http.hpp"
#include "boost/beast/ssl.hpp"
#include "server/http_responses.h"
#include "server/memory_release.h"
#include "server/openapi.h"
#include "server/request_log.h"
#include "server/status_mapping.h"
#include "server/string_view.h"

namespace evasion::server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using Millis = std::chrono::milliseconds;
// Each connection runs on a strand of its own, named by its concrete type: beast's
// tcp_stream holds a type-erased any_io_executor, which cost a shared_ptr copy and an
// indirect call for every read, write, timer and post of every request.
using Strand = asio::strand<asio::io_context::executor_type>;
using StrandSocket = tcp::socket::rebind_executor<Strand>::other;
using PlainStream = beast::basic_stream<tcp, Strand>;
using TlsStream = beast::ssl_stream<PlainStream>;

constexpr char kTls12Ciphers[] =
    "ECDHE-ECDSA-AES128-GCM-SHA256:ECDHE-RSA-AES128-GCM-SHA256:"
    "ECDHE-ECDSA-AES256-GCM-SHA384:ECDHE-RSA-AES256-GCM-SHA384:"
    "ECDHE-ECDSA-CHACHA20-POLY1305:ECDHE-RSA-CHACHA20-POLY1305";

// Everything of one request that is not body: request line and header, and for a chunked
// body its chunk-size lines, chunk extensions and trailers.
constexpr std::size_t kFramingBudget = 64 * 1024;
// The most one socket read asks for (as Beast's own reads).
constexpr std::size_t kReadBytes = 64 * 1024;
// A read buffer larger than this is freed when its connection goes idle.
constexpr std::size_t kIdleBufferBytes = 4096;

// --http-max-body-bytes-in-flight, or for 0 min(memory / 8, 256 MiB), where memory is
// MemTotal or the cgroup's memory.max when lower; never below --max-message-bytes.
std::uint64_t BodyBudget(const ServerOptions& o) {
  const auto max_message = static_cast<std::uint64_t>(o.max_message_bytes);
  if (o.http_max_body_bytes_in_flight > 0) {
    return static_cast<std::uint64_t>(o.http_max_body_bytes_in_flight);
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  std::uint64_t memory = pages > 0 && page_size > 0 ? static_cast<std::uint64_t>(pages) *
                                                          static_cast<std::uint64_t>(page_size)
                                                    : std::uint64_t{2} << 30;
  if (std::FILE* f = std::fopen("/sys/fs/cgroup/memory.max", "r")) {
    unsigned long long limit = 0;
    // "max" (no limit) does not scan.
    if (std::fscanf(f, "%llu", &limit) == 1 && limit > 0) {
      memory = std::min<std::uint64_t>(memory, limit);
    }
    std::fclose(f);
  }
  return std::max(std::min<std::uint64_t>(memory / 8, std::uint64_t{256} << 20), max_message);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// The event loop: acceptor, connections (plain or TLS), registry for shutdown.

struct HttpService::Impl {
  struct ConnectionBase {
    virtual ~ConnectionBase() = default;
    // On the connection's strand: close unless a request is being computed or answered.
    virtual void CloseIfReading() = 0;
  };

  Impl(Dispatcher* dispatcher, const ServerOptions& options)
      : dispatcher(dispatcher), options(options) {}

  Dispatcher* dispatcher;
  const ServerOptions& options;
  // --http-max-body-bytes-in-flight, resolved (BodyBudget()), and the bytes reserved
  // against it by the connections' bodies.
  std::uint64_t body_budget = 0;
  std::atomic<std::uint64_t> body_bytes{0};
  std::vector<HttpRoute> routes;
  std::string endpoint_list;  // for the 404 message
  // Declared before `ioc`: connections still queued in it unregister while it is destroyed.
  std::mutex mu;
  std::condition_variable cv;
  std::unordered_map<uint64_t, std::weak_ptr<ConnectionBase>> connections;
  uint64_t next_id = 0;
  std::atomic<bool> draining{false};
  std::optional<ssl::context> tls;  // outlives every TLS stream
  asio::io_context ioc;
  // Keeps the io threads running until Join has seen the last connection go: without it,
  // run() returns as soon as no operation is pending (acceptor closed, last read done),
  // and a handler posted after that (CloseIfReading, a computed reply) holds its
  // connection forever, so Join never returns.
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work;
  std::optional<tcp::acceptor> acceptor;
  std::vector<std::thread> threads;

  uint64_t Register(const std::shared_ptr<ConnectionBase>& c) {
    std::lock_guard<std::mutex> lock(mu);
    connections.emplace(next_id, c);
    return next_id++;
  }
  void Unregister(uint64_t id) {
    std::lock_guard<std::mutex> lock(mu);
    connections.erase(id);
    if (connections.empty()) cv.notify_all();
  }
  bool ReserveBody(std::uint64_t n) {
    std::uint64_t held = body_bytes.load();
    do {
      if (n > body_budget - held) return false;
    } while (!body_bytes.compare_exchange_weak(held, held + n));
    return true;
  }
  void ReleaseBody(std::uint64_t n) { body_bytes.fetch_sub(n); }
  std::size_t Live() {
    std::lock_guard<std::mutex> lock(mu);
    return connections.size();
  }

  const HttpRoute* Find(std::string_view path, std::string_view method,
                        std::string* allowed) const {
    const HttpRoute* found = nullptr;
    allowed->clear();
    for (const HttpRoute& r : routes) {
      if (r.path != path) continue;
      if (r.method == method) found = &r;
      if (!allowed->empty()) allowed->append(", ");
      allowed->append(r.method);
    }
    return found;
  }

  void Accept();
  template <class Stream>
  void StartConnection(StrandSocket socket);
};

namespace {

template <class Stream>
StrandSocket& Socket(Stream& s) {
  return beast::get_lowest_layer(s).socket();
}

template <class Stream>
constexpr bool kIsTls = !std::is_same_v<Stream, PlainStream>;

}  // namespace

template <class Stream>
class Connection final : public HttpService::Impl::ConnectionBase,
                         public std::enable_shared_from_this<Connection<Stream>> {
 public:
  using Impl = HttpService::Impl;

  template <class... Args>
  Connection(Impl* impl, StrandSocket socket, Args&&... args)
      : impl_(impl), stream_(std::move(socket), std::forward<Args>(args)...) {}

  ~Connection() override {
    ReleaseRequest();
    impl_->Unregister(id_);
  }

  void Run(uint64_t id) {
    id_ = id;
    if constexpr (kIsTls<Stream>) {
      beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_header_timeout_ms));
      stream_.async_handshake(ssl::stream_base::server,
                              [self = this->shared_from_this()](beast::error_code ec) {
                                if (ec) return self->Close();
                                self->ReadRequest();
                              });
    } else {
      ReadRequest();
    }
  }

  void CloseIfReading() override {
    asio::post(stream_.get_executor(), [self = this->shared_from_this()] {
      if (self->state_ == State::kReading) self->Close();
    });
  }

 private:
  enum class State { kReading, kServing, kClosed };

  // Waits for the next request: the idle timeout runs until its first byte arrives, the
  // header timeout from then on (a client that dribbles a header is dropped).
  void ReadRequest() {
    state_ = State::kReading;
    ReleaseRequest();
    if (impl_->draining.load()) return Close();
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(kFramingBudget));
    // No body limit while the header is read: OnHeader refuses a declared length over
    // --max-message-bytes itself (naming it), then sets the limit for chunked bodies.
    // Not boost::none: Boost 1.74 (Debian 12) compares `len_ > body_limit_` with an empty
    // optional as true, so every request with a Content-Length failed with body_limit.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    header_deadline_set_ = false;
    consumed_ = 0;
    route_ = nullptr;
    started_ = Clock::now();
    Parse();
  }

  // Reads what the socket has into buffer_; Parse() feeds the parser. The connection reads
  // and parses itself rather than through http::async_read_some, which completes only
  // once the parser has consumed something: Beast consumes nothing of a line (request
  // line, header field, chunk-size line, trailer) until the line is complete, so neither
  // the header timer (armed here at the first byte) nor a bound on the bytes held could
  // run while an endless line dribbles in.
  void ReadMore() {
    auto& tcp_layer = beast::get_lowest_layer(stream_);
    if (!parser_->is_header_done() && !header_deadline_set_) {
      if (buffer_.size() > 0 || parser_->got_some()) {
        header_deadline_set_ = true;
        tcp_layer.expires_after(Millis(impl_->options.http_header_timeout_ms));
      } else {
        tcp_layer.expires_after(Millis(impl_->options.http_idle_timeout_ms));
      }
    }
    // The body's timer was armed once in OnHeader and runs on. Until the header is in,
    // reads fill what the buffer has (512 bytes at first, as Beast's own reads); a body
    // is read kReadBytes at a time (the buffer is shrunk again in ReleaseRequest).
    const std::size_t ask =
        parser_->is_header_done() ? kReadBytes : beast::read_size(buffer_, kReadBytes);
    stream_.async_read_some(buffer_.prepare(ask),
                            [self = this->shared_from_this()](beast::error_code ec, std::size_t n) {
                              if (ec) return self->Close();  // timeout, reset, end of stream
                              self->buffer_.commit(n);
                              self->Parse();
                            });
  }

  // Bytes of this request that are not body: consumed framing plus what waits in buffer_
  // for the end of a line (a header, a chunk-size line and its extensions, trailers).
  std::size_t Framing(bool with_buffered) const {
    const std::size_t body = parser_->is_header_done() ? parser_->get().body().size() : 0;
    return consumed_ - body + (with_buffered ? buffer_.size() : 0);
  }

  void Parse() {
    beast::error_code ec;
    while (buffer_.size() > 0 && !parser_->is_done()) {
      const bool header_was_done = parser_->is_header_done();
      if (header_was_done && !AdmitBody()) return;
      const std::size_t used = parser_->put(buffer_.data(), ec);
      buffer_.consume(used);
      consumed_ += used;
      if (ec == http::error::need_more) {
        ec = {};
        break;
      }
      if (ec) break;
      if (!header_was_done && parser_->is_header_done()) {
        if (Framing(false) > kFramingBudget) return FramingTooLarge();
        return OnHeader();
      }
      if (used == 0) break;
    }
    if (ec) return OnParseError(ec);
    const bool done = parser_->is_done();
    if (Framing(!done) > kFramingBudget) return FramingTooLarge();
    if (done) return Serve();
    ReadMore();
  }

  void OnParseError(beast::error_code ec) {
    if (ec == http::error::header_limit) {
      return Respond(ErrorResponse(absl::InvalidArgumentError(absl::StrCat(
                         "request header must be at most ", kFramingBudget, " bytes"))),
                     false);
    }
    if (ec == http::error::body_limit) return TooLarge("");
    if (!parser_->is_header_done()) {
      // A malformed request line or header: answer 400 and close.
      return Respond(ErrorResponse(absl::InvalidArgumentError(
                         absl::StrCat("malformed HTTP request: ", ec.message()))),
                     false);
    }
    Close();  // malformed chunking
  }

  void FramingTooLarge() {
    const bool header = !parser_->is_header_done();
    const absl::Status bad = absl::InvalidArgumentError(
        header ? absl::StrCat("request header must be at most ", kFramingBudget, " bytes")
               : absl::StrCat("request header, chunk-size lines, chunk extensions and trailers "
                              "must be at most ",
                              kFramingBudget, " bytes together"));
    if (route_ != nullptr && !route_->api_method.empty()) {
      impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp, bad, started_);
    }
    Respond(ErrorResponse(bad), false);
  }

  // Counts this request's body against --http-max-body-bytes-in-flight before its memory
  // is taken: the Content-Length once the header is in; for a chunked body, the string's
  // next capacity, grown here (doubling, at most --max-message-bytes) before the parser
  // appends what buffer_ holds. False once it has answered 503.
  bool AdmitBody() {
    std::uint64_t need = 0;
    if (const auto length = parser_->content_length()) {
      need = *length;
    } else if (parser_->chunked()) {
      std::string& body = parser_->get().body();
      const std::size_t want = body.size() + buffer_.size();
      const auto max = static_cast<std::size_t>(impl_->options.max_message_bytes);
      if (want <= body.capacity() || body.capacity() >= max) return true;
      need = std::min(std::max(want, 2 * body.capacity()), max);
      if (!Reserve(need)) return false;
      body.reserve(static_cast<std::size_t>(need));
      return true;
    }
    return Reserve(need);
  }

  bool Reserve(std::uint64_t need) {
    if (need <= reserved_) return true;
    if (!impl_->ReserveBody(need - reserved_)) {
      const absl::Status busy = absl::UnavailableError(
          absl::StrCat("request bodies in flight would exceed --http-max-body-bytes-in-flight = ",
                       impl_->body_budget, " bytes; retry later"));
      if (route_ != nullptr && !route_->api_method.empty()) {
        impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp, busy, started_);
      }
      Respond(ErrorResponse(busy), false);
      return false;
    }
    reserved_ = need;
    return true;
  }

  // Frees the last request's parser (and its body) and returns its share of the body
  // budget; a large one also gives its heap pages back to the kernel.
  void ReleaseRequest() {
    std::size_t held = 0;
    if (parser_.has_value()) {
      held = parser_->get().body().capacity();
      parser_.reset();
    }
    if (reserved_ > 0) {
      impl_->ReleaseBody(reserved_);
      held = std::max<std::size_t>(held, reserved_);
      reserved_ = 0;
    }
    // A body, a header or a chunk line has grown the read buffer (up to kFramingBudget
    // plus a read): an idle connection keeps none of it.
    if (buffer_.size() == 0 && buffer_.capacity() > kIdleBufferBytes) buffer_.shrink_to_fit();
    ReleaseMemoryAfter(held);
  }

  void OnHeader() {
    started_ = Clock::now();
    auto& req = parser_->get();
    const std::string_view target = ViewAs<std::string_view>(req.target());
    path_ = std::string(target.substr(0, target.find('?')));
    method_ = std::string(ViewAs<std::string_view>(req.method_string()));
    keep_alive_ = req.keep_alive();
    const bool has_body =
        parser_->chunked() || (parser_->content_length() && *parser_->content_length() > 0);
    if (absl::Status framing = CheckTransferEncoding(); !framing.ok()) {
      // RFC 9112 6.3: a request whose last transfer coding is not chunked has no
      // knowable length; what follows cannot be read as a next request.
      return Respond(ErrorResponse(framing), false);
    }

    std::string allowed;
    route_ = impl_->Find(path_, method_, &allowed);
    if (route_ == nullptr) {
      if (!allowed.empty()) {
        // As grpc-gateway answers a wrong method: 405 with code UNIMPLEMENTED (which
        // ToHttpStatus maps to 501 when a handler returns it).
        HttpResponse r = ErrorResponse(absl::UnimplementedError(
            absl::StrCat("method ", api::Shortened(method_), " is not allowed on ",
                         api::Shortened(path_), "; use ", allowed)));
        r.status = 405;
        r.headers.emplace_back("Allow", allowed);
        return Respond(std::move(r), !has_body);
      }
      return Respond(
          ErrorResponse(absl::NotFoundError(absl::StrCat("no endpoint at ", api::Shortened(path_),
                                                         "; see ", impl_->endpoint_list))),
          !has_body);
    }
    const auto& authorize = impl_->options.http_security.authorize;
    // Every /v1 route needs the token except the API's description, which holds no data
    // (docs/security.md).
    if (authorize && path_.rfind("/v1/", 0) == 0 && path_ != kOpenApiPath) {
      const absl::Status s = authorize(ViewAs<std::string_view>(req[http::field::authorization]));
      if (!s.ok()) {
        const absl::Status refused = absl::UnauthenticatedError(s.message());
        if (!route_->api_method.empty()) {
          impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp, refused,
                                            started_);
        }
        HttpResponse r = ErrorResponse(refused);
        r.headers.emplace_back("WWW-Authenticate", "Bearer");
        return Respond(std::move(r), !has_body);
      }
    }
    const auto max = static_cast<std::uint64_t>(impl_->options.max_message_bytes);
    if (parser_->content_length() && *parser_->content_length() > max) {
      return TooLarge(absl::StrCat(" (got ", *parser_->content_length(), ")"));
    }
    if (!has_body) return Serve();
    parser_->body_limit(max);
    if (beast::iequals(req[http::field::expect], "100-continue")) {
      auto cont = std::make_shared<http::response<http::empty_body>>(http::status::continue_,
                                                                     req.version());
      beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_body_timeout_ms));
      return http::async_write(
          stream_, *cont,
          [self = this->shared_from_this(), cont](beast::error_code ec, std::size_t) {
            if (ec) return self->Close();
            self->ReadBody();
          });
    }
    ReadBody();
  }

  // The body (and, chunked, its framing) must arrive within the body timeout.
  void ReadBody() {
    beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_body_timeout_ms));
    parser_->eager(true);
    if (!AdmitBody()) return;
    Parse();
  }

  // Transfer-Encoding, if present, must be exactly "chunked" (over one or more fields).
  absl::Status CheckTransferEncoding() const {
    std::string codings;
    bool present = false;
    const auto fields = parser_->get().equal_range(http::field::transfer_encoding);
    for (auto f = fields.first; f != fields.second; ++f) {
      present = true;
      if (!codings.empty()) codings += ", ";
      codings.append(f->value().data(), f->value().size());
    }
    if (!present) return absl::OkStatus();
    if (!parser_->chunked()) {
      return absl::InvalidArgumentError(
          absl::StrCat("Transfer-Encoding must end with chunked (got \"", api::Shortened(codings),
                       "\"); the request cannot be framed"));
    }
    int count = 0;
    bool only_chunked = true;
    for (const auto& coding : http::token_list(codings)) {
      ++count;
      only_chunked = only_chunked && beast::iequals(coding, "chunked");
    }
    if (count != 1 || !only_chunked) {
      return absl::UnimplementedError(
          absl::StrCat("Transfer-Encoding must be chunked alone (got \"", api::Shortened(codings),
                       "\"); this server decodes no other transfer coding"));
    }
    return absl::OkStatus();
  }

  void TooLarge(const std::string& got) {
    const absl::Status big = absl::ResourceExhaustedError(absl::StrCat(
        "request body must be at most --max-message-bytes = ", impl_->options.max_message_bytes,
        " bytes", got));
    if (route_ != nullptr && !route_->api_method.empty()) {
      impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp, big, started_);
    }
    Respond(ErrorResponse(big), false);
  }

  // The whole request is here: run its route. The reply may come from any thread.
  void Serve() {
    state_ = State::kServing;
    beast::get_lowest_layer(stream_).expires_never();
    client_gone_.store(false);
    request_.method = method_;
    request_.path = path_;
    request_.body = parser_->get().body();
    request_.header = [this](std::string_view name) {
      return ViewAs<std::string_view>(parser_->get()[ViewAs<beast::string_view>(name)]);
    };
    request_.client_gone = &client_gone_;
    // A reply given before the handler returns (a cheap call computed inline, a fixed
    // route, a refusal) is written at once, here on the strand: no post back to the
    // strand (which could wake the other io thread) and no hang-up watch to arm and
    // cancel. Only a reply from another thread (a compute worker) is posted.
    auto self = this->shared_from_this();
    in_handler_ = true;
    route_->handler(request_, [self,
                               strand_thread = std::this_thread::get_id()](HttpResponse response) {
      // Another thread never reads in_handler_: the thread test comes first.
      if (std::this_thread::get_id() == strand_thread && self->in_handler_) {
        self->inline_reply_ = std::move(response);
        return;
      }
      asio::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
        self->Respond(std::move(response), true);
      });
    });
    in_handler_ = false;
    if (inline_reply_.has_value()) {
      HttpResponse response = *std::move(inline_reply_);
      inline_reply_.reset();
      return Respond(std::move(response), true);
    }
    WatchHangUp();
  }

  // While a request computes, the socket is watched for the client's hang-up (FIN or
  // RST). Bytes of a pipelined next request end the watch (they stay unread).
  void WatchHangUp() {
    watching_ = true;
    Socket(stream_).async_wait(
        tcp::socket::wait_read, [self = this->shared_from_this()](beast::error_code ec) {
          self->watching_ = false;
          if (ec) return;  // cancelled: the response is being written
          pollfd p{Socket(self->stream_).native_handle(), POLLRDHUP, 0};
          if (poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) {
            self->client_gone_.store(true);
          }
        });
  }

  void Respond(HttpResponse response, bool keep_alive_ok) {
    if (state_ == State::kClosed) return;
    state_ = State::kServing;
    if (watching_) {
      beast::error_code ignored;
      Socket(stream_).cancel(ignored);
    }
    const bool keep =
        keep_alive_ok && keep_alive_ && !impl_->draining.load() && !client_gone_.load();
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(11);
    res->result(static_cast<unsigned>(response.status));
    res->set(http::field::content_type, response.content_type);
    for (auto& [k, v] : response.headers) res->set(k, v);
    res->body() = std::move(response.body);
    res->keep_alive(keep);
    res->prepare_payload();
    beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_body_timeout_ms));
    http::async_write(
        stream_, *res,
        [self = this->shared_from_this(), res, keep](beast::error_code ec, std::size_t) {
          if (ec) return self->Close();
          if (keep) return self->ReadRequest();
          self->LingeringClose();
        });
  }

  // Closing with unread request bytes makes the kernel send RST, which can destroy the
  // response before the client reads it: stop sending, discard what arrives for a
  // moment, then close.
  void LingeringClose() {
    state_ = State::kClosed;
    ReleaseRequest();
    if constexpr (kIsTls<Stream>) {
      return Close();
    } else {
      beast::error_code ignored;
      Socket(stream_).shutdown(tcp::socket::shutdown_send, ignored);
      beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(2));
      Drain();
    }
  }

  void Drain() {
    stream_.async_read_some(asio::buffer(discard_),
                            [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                              if (ec) return self->Close();
                              self->Drain();
                            });
  }

  void Close() {
    state_ = State::kClosed;
    beast::error_code ignored;
    Socket(stream_).shutdown(tcp::socket::shutdown_both, ignored);
    Socket(stream_).close(ignored);
  }

  Impl* impl_;
  Stream stream_;
  uint64_t id_ = 0;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::size_t consumed_ = 0;    // bytes of this request the parser has consumed
  std::uint64_t reserved_ = 0;  // this request's share of the body budget
  State state_ = State::kReading;
  bool header_deadline_set_ = false;
  bool keep_alive_ = true;
  bool watching_ = false;
  // Serve's handler call is on the stack (strand thread only), and the reply it gave.
  bool in_handler_ = false;
  std::optional<HttpResponse> inline_reply_;
  std::string path_, method_;
  const HttpRoute* route_ = nullptr;
  Clock::time_point started_;
  HttpRequest request_;
  std::atomic<bool> client_gone_{false};
  char discard_[4096];
};

template <class Stream>
void HttpService::Impl::StartConnection(StrandSocket socket) {
  std::shared_ptr<Connection<Stream>> c;
  if constexpr (kIsTls<Stream>) {
    c = std::make_shared<Connection<Stream>>(this, std::move(socket), *tls);
  } else {
    c = std::make_shared<Connection<Stream>>(this, std::move(socket));
  }
  c->Run(Register(c));
}

void HttpService::Impl::Accept() {
  acceptor->async_accept(asio::make_strand(ioc), [this](beast::error_code ec, StrandSocket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor->is_open()) return;
      // EMFILE and friends: log, back off briefly, keep accepting.
      LogEvent(spdlog::level::warn, "http_accept_failed", {{"message", ec.message()}});
      auto timer = std::make_shared<asio::steady_timer>(ioc, Millis(50));
      timer->async_wait([this, timer](beast::error_code) {
        if (acceptor->is_open()) Accept();
      });
      return;
    }
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    if (static_cast<int>(Live()) >= options.http_max_connections) {
      LogEvent(spdlog::level::warn, "http_connection_refused",
               {{"limit", static_cast<int64_t>(options.http_max_connections)}});
      auto s = std::make_shared<StrandSocket>(std::move(socket));
      static const std::string kBusy = absl::StrCat(
          "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
          "Retry-After: 1\r\nConnection: close\r\nContent-Length: ",
          ErrorBody(absl::UnavailableError("too many connections")).size(), "\r\n\r\n",
          ErrorBody(absl::UnavailableError("too many connections")));
      asio::async_write(*s, asio::buffer(kBusy), [s](beast::error_code, std::size_t) {
        beast::error_code e;
        s->shutdown(tcp::socket::shutdown_both, e);
        s->close(e);
      });
    } else if (tls) {
      StartConnection<TlsStream>(std::move(socket));
    } else {
      StartConnection<PlainStream>(std::move(socket));
    }
    Accept();
  });
}

// ---------------------------------------------------------------------------------------

HttpService::HttpService(const ServerOptions& options, Dispatcher* dispatcher,
                         const std::atomic<bool>* abort, const std::atomic<bool>* ready)
    : options_(options), dispatcher_(dispatcher), abort_(abort), ready_(ready) {}

HttpService::~HttpService() {
  StopAccepting();
  Join();
}

absl::StatusOr<int> HttpService::Start(const std::string& address, int port) {
  impl_ = std::make_unique<Impl>(dispatcher_, options_);
  Impl& impl = *impl_;
  impl.body_budget = BodyBudget(options_);
  impl.routes = Routes();
  std::vector<std::string> paths;
  for (const HttpRoute& r : impl.routes) {
    if (std::find(paths.begin(), paths.end(), r.path) == paths.end()) {
      paths.emplace_back(r.path);
    }
  }
  impl.endpoint_list = absl::StrJoin(paths, ", ");

  if (const auto& tls = options_.http_security.tls) {
    try {
      impl.tls.emplace(ssl::context::tls_server);
      impl.tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                            ssl::context::no_sslv3 | ssl::context::no_tlsv1 |
                            ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
      // TLS 1.2: forward-secret AEAD suites only, as the gRPC port (no static RSA key
      // exchange, no CBC); TLS 1.3's suites are all AEAD and stay as OpenSSL sets them.
      // No renegotiation: a client could ask for handshakes (CPU) without limit.
      SSL_CTX* ctx = impl.tls->native_handle();
      SSL_CTX_set_options(ctx, SSL_OP_NO_RENEGOTIATION | SSL_OP_CIPHER_SERVER_PREFERENCE);
      if (SSL_CTX_set_cipher_list(ctx, kTls12Ciphers) != 1) {
        return absl::InternalError("HTTP TLS: OpenSSL accepts none of the TLS 1.2 suites");
      }
      impl.tls->use_certificate_chain(asio::buffer(tls->cert_chain_pem));
      impl.tls->use_private_key(asio::buffer(tls->private_key_pem), ssl::context::pem);
      // Session resumption: OpenSSL refuses to resume (alert 80, internal error) a
      // session of a context that verifies client certificates but has no session id
      // context, so every client that offers a cached session fails its handshake.
      static constexpr unsigned char kSessionIdContext[] = "evasion-https";
      SSL_CTX_set_session_id_context(impl.tls->native_handle(), kSessionIdContext,
                                     sizeof(kSessionIdContext) - 1);
      if (!tls->client_ca_pem.empty()) {
        impl.tls->add_certificate_authority(asio::buffer(tls->client_ca_pem));
        impl.tls->set_verify_mode(ssl::verify_peer | ssl::verify_fail_if_no_peer_cert);
      }
    } catch (const std::exception& e) {
      return absl::InvalidArgumentError(
          absl::StrCat("HTTP TLS certificate, key or client CA is not usable PEM: ", e.what()));
    }
  }

  beast::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("--bind-address is not an IP address (got ", address, ")"));
  }
  impl.acceptor.emplace(impl.ioc);
  const tcp::endpoint endpoint(ip, static_cast<unsigned short>(port));
  impl.acceptor->open(endpoint.protocol(), ec);
  if (!ec) impl.acceptor->set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl.acceptor->bind(endpoint, ec);
  // SOMAXCONN (the kernel caps it at net.core.somaxconn, 4096 on current kernels).
  if (!ec) impl.acceptor->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    return absl::UnavailableError(
        absl::StrCat("--http-port: cannot bind ", address, ":", port, " (", ec.message(), ")"));
  }
  const int bound = impl.acceptor->local_endpoint().port();
  impl.work.emplace(impl.ioc.get_executor());
  impl.Accept();
  const int io_threads = std::clamp(options_.ResolvedWorkers(), 1, 4);
  for (int i = 0; i < io_threads; ++i) {
    impl.threads.emplace_back([&impl] { impl.ioc.run(); });
  }
  return bound;
}

void HttpService::StopAccepting() {
  if (!impl_ || impl_->draining.exchange(true)) return;
  Impl& impl = *impl_;
  asio::post(impl.ioc, [&impl] {
    beast::error_code ignored;
    impl.acceptor->close(ignored);
  });
  std::vector<std::shared_ptr<Impl::ConnectionBase>> live;
  {
    std::lock_guard<std::mutex> lock(impl.mu);
    for (auto& [id, weak] : impl.connections) {
      if (auto c = weak.lock()) live.push_back(std::move(c));
    }
  }
  for (auto& c : live) c->CloseIfReading();
}

void HttpService::Join() {
  if (!impl_) return;
  Impl& impl = *impl_;
  {
    std::unique_lock<std::mutex> lock(impl.mu);
    impl.cv.wait(lock, [&] { return impl.connections.empty(); });
  }
  impl.work.reset();
  impl.ioc.stop();
  for (std::thread& t : impl.threads) {
    if (t.joinable()) t.join();
  }
  impl.threads.clear();
}

}  // namespace evasion::server
