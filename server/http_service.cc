#include "server/http_service.h"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <charconv>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/json.h"
#include "boost/asio/ip/tcp.hpp"
#include "boost/asio/ssl.hpp"
#include "boost/asio/strand.hpp"
#include "boost/beast/core.hpp"
#include "boost/beast/http.hpp"
#include "boost/beast/ssl.hpp"
#include "server/openapi.h"
#include "server/request_log.h"
#include "server/status_mapping.h"
#include "server/web_assets.h"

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

absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }
std::string_view S(beast::string_view s) { return std::string_view(s.data(), s.size()); }

HttpResponse ErrorResponse(const absl::Status& status) {
  HttpResponse r;
  r.status = ToHttpStatus(status);
  r.body = ErrorBody(status);
  // Overload and shutdown: tell clients (and gRPC-style retry policies) when to come back.
  if (status.code() == absl::StatusCode::kUnavailable) r.headers.emplace_back("Retry-After", "1");
  return r;
}

// The /healthz and /readyz body, {"status": "SERVING"}.
std::string ServingBody() { return api::JsonObject().Add("status", "SERVING").Finish(); }

HttpResponse JsonResponse(std::string body) {
  HttpResponse r;
  r.body = std::move(body);
  return r;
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

  ~Connection() override { impl_->Unregister(id_); }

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
    if (impl_->draining.load()) return Close();
    parser_.emplace();
    parser_->header_limit(64 * 1024);
    // No body limit while the header is read: OnHeader refuses a declared length over
    // --max-message-bytes itself (naming it), then sets the limit for chunked bodies.
    // Not boost::none: Boost 1.74 (Debian 12) compares `len_ > body_limit_` with an empty
    // optional as true, so every request with a Content-Length failed with body_limit.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    header_deadline_set_ = false;
    ReadHeaderSome();
  }

  void ReadHeaderSome() {
    auto& tcp_layer = beast::get_lowest_layer(stream_);
    if (buffer_.size() > 0 && !header_deadline_set_) {
      header_deadline_set_ = true;
      tcp_layer.expires_after(Millis(impl_->options.http_header_timeout_ms));
    } else if (!header_deadline_set_) {
      tcp_layer.expires_after(Millis(impl_->options.http_idle_timeout_ms));
    }
    http::async_read_some(stream_, buffer_, *parser_,
                          [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                            self->OnHeaderSome(ec);
                          });
  }

  void OnHeaderSome(beast::error_code ec) {
    if (ec == http::error::header_limit) {
      return Respond(ErrorResponse(absl::InvalidArgumentError(
                         "request header must be at most 65536 bytes")),
                     false);
    }
    if (ec) {
      const bool malformed = ec.category() == beast::http::make_error_code(
                                                  http::error::bad_target).category() &&
                             ec != http::error::end_of_stream &&
                             ec != http::error::partial_message;
      if (malformed) {
        // A malformed request line or header: answer 400 and close.
        return Respond(ErrorResponse(absl::InvalidArgumentError(
                           absl::StrCat("malformed HTTP request: ", ec.message()))),
                       false);
      }
      return Close();
    }
    if (!parser_->is_header_done()) {
      if (!header_deadline_set_) {
        header_deadline_set_ = true;
        beast::get_lowest_layer(stream_).expires_after(
            Millis(impl_->options.http_header_timeout_ms));
      }
      return ReadHeaderSome();
    }
    OnHeader();
  }

  void OnHeader() {
    started_ = Clock::now();
    auto& req = parser_->get();
    const std::string_view target = S(req.target());
    path_ = std::string(target.substr(0, target.find('?')));
    method_ = std::string(S(req.method_string()));
    keep_alive_ = req.keep_alive();
    const bool has_body =
        parser_->chunked() || (parser_->content_length() && *parser_->content_length() > 0);

    std::string allowed;
    route_ = impl_->Find(path_, method_, &allowed);
    if (route_ == nullptr) {
      if (!allowed.empty()) {
        // As grpc-gateway answers a wrong method: 405 with code UNIMPLEMENTED (which
        // ToHttpStatus maps to 501 when a handler returns it).
        HttpResponse r = ErrorResponse(absl::UnimplementedError(absl::StrCat(
            "method ", method_, " is not allowed on ", path_, "; use ", allowed)));
        r.status = 405;
        r.headers.emplace_back("Allow", allowed);
        return Respond(std::move(r), !has_body);
      }
      return Respond(ErrorResponse(absl::NotFoundError(absl::StrCat(
                         "no endpoint at ", path_, "; see ", impl_->endpoint_list))),
                     !has_body);
    }
    const auto& authorize = impl_->options.http_security.authorize;
    // Every /v1 route needs the token except the API's description, which holds no data
    // (docs/security.md).
    if (authorize && path_.rfind("/v1/", 0) == 0 && path_ != kOpenApiPath) {
      const absl::Status s = authorize(S(req[http::field::authorization]));
      if (!s.ok()) {
        const absl::Status refused = absl::UnauthenticatedError(s.message());
        if (!route_->api_method.empty()) {
          impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp,
                                                      refused, started_);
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
      return http::async_write(stream_, *cont,
                               [self = this->shared_from_this(), cont](beast::error_code ec,
                                                                       std::size_t) {
                                 if (ec) return self->Close();
                                 self->ReadBody();
                               });
    }
    ReadBody();
  }

  void ReadBody() {
    beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_body_timeout_ms));
    http::async_read(stream_, buffer_, *parser_,
                     [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec == http::error::body_limit) return self->TooLarge("");
                       if (ec) return self->Close();  // timeout, reset, malformed chunking
                       self->Serve();
                     });
  }

  void TooLarge(const std::string& got) {
    const absl::Status big = absl::ResourceExhaustedError(
        absl::StrCat("request body must be at most --max-message-bytes = ",
                     impl_->options.max_message_bytes, " bytes", got));
    if (route_ != nullptr && !route_->api_method.empty()) {
      impl_->dispatcher->RecordRejected(route_->api_method, Transport::kHttp, big,
                                                  started_);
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
      return S(parser_->get()[beast::string_view(name.data(), name.size())]);
    };
    request_.client_gone = &client_gone_;
    // A reply given before the handler returns (a cheap call computed inline, a fixed
    // route, a refusal) is written at once, here on the strand: no post back to the
    // strand (which could wake the other io thread) and no hang-up watch to arm and
    // cancel. Only a reply from another thread (a compute worker) is posted.
    auto self = this->shared_from_this();
    in_handler_ = true;
    route_->handler(request_, [self, strand_thread = std::this_thread::get_id()](
                                  HttpResponse response) {
      // Another thread never reads in_handler_: the thread test comes first.
      if (std::this_thread::get_id() == strand_thread && self->in_handler_) {
        self->inline_reply_ = std::move(response);
        return;
      }
      asio::post(self->stream_.get_executor(),
                 [self, response = std::move(response)]() mutable {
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
    Socket(stream_).async_wait(tcp::socket::wait_read,
                               [self = this->shared_from_this()](beast::error_code ec) {
                                 self->watching_ = false;
                                 if (ec) return;  // cancelled: the response is being written
                                 pollfd p{Socket(self->stream_).native_handle(), POLLRDHUP, 0};
                                 if (poll(&p, 1, 0) > 0 &&
                                     (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) {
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
    const bool keep = keep_alive_ok && keep_alive_ && !impl_->draining.load() &&
                      !client_gone_.load();
    auto res = std::make_shared<http::response<http::string_body>>();
    res->version(11);
    res->result(static_cast<unsigned>(response.status));
    res->set(http::field::content_type, response.content_type);
    for (auto& [k, v] : response.headers) res->set(k, v);
    res->body() = std::move(response.body);
    res->keep_alive(keep);
    res->prepare_payload();
    beast::get_lowest_layer(stream_).expires_after(Millis(impl_->options.http_body_timeout_ms));
    http::async_write(stream_, *res,
                      [self = this->shared_from_this(), res, keep](beast::error_code ec,
                                                                   std::size_t) {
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
                            [self = this->shared_from_this()](beast::error_code ec,
                                                              std::size_t) {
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
  acceptor->async_accept(
      asio::make_strand(ioc), [this](beast::error_code ec, StrandSocket socket) {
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
// Routes.

template <class Request>
void HttpService::HandleApi(const HttpRequest& req, HttpReply reply) {
  using Traits = MethodTraits<Request>;
  using Response = typename Traits::Response;
  const Clock::time_point started = Clock::now();

  CallControl control;
  control.abort = abort_;
  control.deadline_ms = options_.http_deadline_ms;
  if (const std::string_view v = req.header("X-Request-Timeout-Ms"); !v.empty()) {
    int64_t ms = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), ms);
    if (ec != std::errc() || end != v.data() + v.size() || ms < 1) {
      const absl::Status bad = absl::InvalidArgumentError(absl::StrCat(
          "header X-Request-Timeout-Ms must be a positive integer of milliseconds (got \"",
          A(v), "\")"));
      dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, bad, started);
      return reply(ErrorResponse(bad));
    }
    control.deadline_ms = std::min(ms, options_.max_deadline_ms);
  }
  control.deadline = DeadlineAfter(control.deadline_ms, options_.max_deadline_ms);
  // The connection (which owns the flag) lives until `reply` has been called, and the
  // computation ends before that.
  const std::atomic<bool>* gone = req.client_gone;
  if (gone != nullptr) control.client_gone = [gone] { return gone->load(); };

  auto request = std::make_unique<Request>();
  if (absl::Status parsed = api::ParseJson(req.body, request.get()); !parsed.ok()) {
    dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, parsed, started);
    return reply(ErrorResponse(parsed));
  }
  auto response = std::make_unique<Response>();
  const Request* raw_request = request.get();
  Response* raw_response = response.get();
  dispatcher_->Submit(Transport::kHttp, raw_request, raw_response, std::move(control),
                      [request = std::move(request), response = std::move(response),
                       reply = std::move(reply)](const absl::Status& status) mutable {
                        if (!status.ok()) return reply(ErrorResponse(status));
                        reply(JsonResponse(api::ToJson(*response)));
                      });
}

template <class Request>
HttpRoute HttpService::ApiRoute() {
  using Traits = MethodTraits<Request>;
  return {"POST", Traits::kHttpPath, Traits::kName,
          [this](const HttpRequest& q, HttpReply r) { HandleApi<Request>(q, std::move(r)); }};
}

std::function<void(const HttpRequest&, HttpReply)> HttpService::Fixed(std::string content_type,
                                                                      std::string body) {
  return [content_type = std::move(content_type), body = std::move(body)](const HttpRequest&,
                                                                          HttpReply r) {
    HttpResponse response;
    response.content_type = content_type;
    response.body = body;
    r(std::move(response));
  };
}

// The gRPC listener's self-check failed (server/listener_check.h).
constexpr char kListenerDown[] =
    "the gRPC port no longer accepts connections (--listener-check-failures probes in a "
    "row failed); restart the process";

bool HttpService::GrpcListenerOk() const {
  return options_.grpc_listener_ok == nullptr || options_.grpc_listener_ok->load();
}

std::vector<HttpRoute> HttpService::Routes() {
  std::vector<HttpRoute> routes = {
      ApiRoute<v1::ComputeStrategyRequest>(),
      ApiRoute<v1::InterceptTimeRequest>(),
      ApiRoute<v1::UpperBoundRequest>(),
      ApiRoute<v1::CaptureTourRequest>(),
      ApiRoute<v1::PlanCaptureRequest>(),
      {"GET", "/healthz", "",
       [this](const HttpRequest&, HttpReply r) {
         if (GrpcListenerOk()) return r(JsonResponse(ServingBody()));
         r(ErrorResponse(absl::UnavailableError(kListenerDown)));
       }},
      // The OpenAPI description generated from evasion.proto's google.api.http annotations.
      {"GET", kOpenApiPath, "", Fixed("application/json", std::string(OpenApiJson()))},
      {"GET", "/readyz", "",
       [this](const HttpRequest&, HttpReply r) {
         if (!GrpcListenerOk()) return r(ErrorResponse(absl::UnavailableError(kListenerDown)));
         if (ready_->load() && !abort_->load()) return r(JsonResponse(ServingBody()));
         r(ErrorResponse(absl::UnavailableError("server is starting or shutting down")));
       }},
  };
  // The web playground (web/, embedded): GET of each of its files (server/web_assets.h).
  for (const WebAsset& a : AllWebAssets()) {
    routes.push_back({"GET", a.path, "", [&a](const HttpRequest&, HttpReply r) {
                        HttpResponse response{200, std::string(a.body),
                                              std::string(a.content_type), {}};
                        for (const auto& [k, v] : a.headers) response.headers.emplace_back(k, v);
                        r(std::move(response));
                      }});
  }
  return routes;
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
      impl.tls->use_certificate_chain(asio::buffer(tls->cert_chain_pem));
      impl.tls->use_private_key(asio::buffer(tls->private_key_pem), ssl::context::pem);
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
    return absl::UnavailableError(absl::StrCat("--http-port: cannot bind ", address, ":",
                                               port, " (", ec.message(), ")"));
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
