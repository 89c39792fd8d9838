// SPDX-License-Identifier: Apache-2.0
// HTTP/JSON transport on Boost.Beast/Asio (event-driven: a few I/O threads serve every
// connection; computations run on the Dispatcher's compute slots). Routes come from one
// table (Routes() in http_service.cc): POST /v1/strategy, /v1/strategy:batch,
// /v1/intercept-time, /v1/upper-bound, /v1/capture-tour, /v1/plan with proto3 JSON bodies (the
// google.api.http annotations of evasion.proto), GET /healthz, /readyz, /v1/openapi.json and the
// playground. Errors are {"code": ..., "message": ...} from status_mapping.h. Keep-alive with
// TCP_NODELAY; header, body and idle timeouts; a connection limit; a 64 KiB budget per
// request for header and chunk framing; a server-wide budget for bodies in flight
// (--http-max-body-bytes-in-flight); a client that closes its connection cancels its
// computation (seen by the server's own event loop).
// Optional TLS / mutual TLS and an authorization hook (http_security.h). Thread-safe.
#ifndef EVASION_SERVER_HTTP_SERVICE_H_
#define EVASION_SERVER_HTTP_SERVICE_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/functional/any_invocable.h"
#include "absl/status/statusor.h"
#include "server/dispatch.h"
#include "server/options.h"

namespace evasion::server {

// A request as a route handler sees it: the body has been read in full (at most
// --max-message-bytes). Valid until the handler's reply has been called.
struct HttpRequest {
  std::string_view method;  // "GET", "POST", ...
  std::string_view path;    // without the query string
  std::string_view body;
  // Value of header `name` (case-insensitive), or "" when absent.
  std::function<std::string_view(std::string_view name)> header;
  // Becomes true once the client has closed its connection while the request runs.
  const std::atomic<bool>* client_gone = nullptr;
};

struct HttpResponse {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;  // extra headers
};

// Sends the response; call exactly once, from any thread.
using HttpReply = absl::AnyInvocable<void(HttpResponse)>;

struct HttpRoute {
  std::string_view method;  // "GET" or "POST"
  std::string_view path;
  // The API method name for metrics and logs ("ComputeStrategy"), or "" for other routes.
  std::string_view api_method;
  std::function<void(const HttpRequest&, HttpReply)> handler;
};

class HttpService final {
 public:
  // Every pointer must outlive the service. `ready` drives /readyz.
  HttpService(const ServerOptions& options, Dispatcher* dispatcher, const std::atomic<bool>* abort,
              const std::atomic<bool>* ready);
  ~HttpService();
  HttpService(const HttpService&) = delete;
  HttpService& operator=(const HttpService&) = delete;

  // Binds to `address:port` (0 picks a free port) and starts serving; returns the port.
  // Bad TLS material in options.http_security is INVALID_ARGUMENT.
  absl::StatusOr<int> Start(const std::string& address, int port);
  // Stops accepting and closes connections that wait for or are sending a request;
  // requests being computed or answered continue. Non-blocking.
  void StopAccepting();
  // Blocks until every connection has closed and the I/O threads have stopped. Call
  // after StopAccepting().
  void Join();

  // The route table (method, path, handler); the server has no route outside it.
  std::vector<HttpRoute> Routes();

  // A handler that always answers 200 with `body` (a page, a schema document).
  static std::function<void(const HttpRequest&, HttpReply)> Fixed(std::string content_type,
                                                                  std::string body);

  struct Impl;

 private:
  template <class Request>
  HttpRoute ApiRoute();
  template <class Request>
  void HandleApi(const HttpRequest& req, HttpReply reply);
  // POST /v1/strategy:batch (docs/service.md, "Batch stream").
  void HandleBatch(const HttpRequest& req, HttpReply reply);
  // The call's deadline (X-Request-Timeout-Ms or --http-deadline-ms) and client watch;
  // InvalidArgument for a bad header.
  absl::StatusOr<CallControl> ControlFor(const HttpRequest& req) const;

  // False once the gRPC listener's self-check has failed (ServerOptions::grpc_listener_ok).
  bool GrpcListenerOk() const;
  const ServerOptions options_;
  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  const std::atomic<bool>* ready_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_HTTP_SERVICE_H_
