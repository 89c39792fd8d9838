// HTTP/JSON transport (cpp-httplib): POST /v1/strategy, /v1/intercept-time,
// /v1/upper-bound, /v1/capture-tour with proto3 JSON bodies, GET /healthz and /readyz.
// Errors are {"code": ..., "message": ...} with the status from status_mapping.h. The
// deadline comes from X-Request-Timeout-Ms or --http-deadline-ms; a client that closes
// its connection cancels the computation. Thread-safe; connection threads are httplib's.
#ifndef EVASION_SERVER_HTTP_SERVICE_H_
#define EVASION_SERVER_HTTP_SERVICE_H_

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "server/auth.h"
#include "server/dispatch.h"
#include "server/options.h"
#include "server/tls.h"

namespace httplib {
class ContentReader;
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace evasion::server {

class HttpService final {
 public:
  // Every pointer must outlive the service. `ready` drives /readyz. With `tls` the port
  // speaks HTTPS only (client certificates required when tls->mutual()); with `tokens`
  // every path but /healthz and /readyz needs `Authorization: Bearer <token>` (401).
  HttpService(const ServerOptions& options, Dispatcher* dispatcher,
              const std::atomic<bool>* abort, const std::atomic<bool>* ready,
              const TlsFiles* tls = nullptr, const TokenSet* tokens = nullptr);
  ~HttpService();
  HttpService(const HttpService&) = delete;
  HttpService& operator=(const HttpService&) = delete;

  // Binds to `address:port` (0 picks a free port) and starts serving; returns the port.
  absl::StatusOr<int> Start(const std::string& address, int port);
  // Stops accepting; in-flight requests continue. Non-blocking.
  void StopAccepting();
  // Blocks until every connection thread has finished. Call after StopAccepting().
  void Join();

 private:
  template <class Request>
  void HandleApi(const httplib::Request& req, httplib::Response& res,
                 const httplib::ContentReader& reader);
  void HandleError(const httplib::Request& req, httplib::Response& res);

  const ServerOptions options_;
  Dispatcher* dispatcher_;
  const std::atomic<bool>* abort_;
  const std::atomic<bool>* ready_;
  const TlsFiles* tls_;
  const TokenSet* tokens_;
  std::unique_ptr<httplib::Server> server_;
  std::thread listener_;
  std::atomic<bool> listen_done_{false};
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_HTTP_SERVICE_H_
