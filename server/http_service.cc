#include "server/http_service.h"

#include <dirent.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <netinet/in.h>
#include <arpa/inet.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "absl/strings/str_cat.h"
#include "api/json.h"
#include "httplib.h"
#include "server/request_log.h"
#include "server/status_mapping.h"

namespace evasion::server {
namespace {

constexpr std::string_view kJson = "application/json";

absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Port of a sockaddr (IPv4 or IPv6), or -1.
int PortOf(const sockaddr_storage& a) {
  if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
  if (a.ss_family == AF_INET6) {
    return ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
  }
  return -1;
}

// httplib 0.11 does not hand the connection's socket to handlers, so find it: the one
// socket whose local and peer ports are the request's. Runs once per long computation.
int FindConnectionFd(int local_port, int remote_port) {
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  int found = -1;
  while (dirent* e = readdir(dir)) {
    int fd = -1;
    const char* name = e->d_name;
    if (std::from_chars(name, name + std::strlen(name), fd).ec != std::errc() || fd < 0) {
      continue;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    sockaddr_storage local{}, peer{};
    socklen_t local_len = sizeof(local), peer_len = sizeof(peer);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &local_len) != 0) continue;
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &peer_len) != 0) continue;
    if (PortOf(local) == local_port && PortOf(peer) == remote_port) {
      found = fd;
      break;
    }
  }
  closedir(dir);
  return found;
}

// True once the peer has closed (or reset) the connection. Lazily finds the socket and
// polls it at most every 5 ms; safe to call from several threads.
class DisconnectWatch final {
 public:
  DisconnectWatch(int local_port, int remote_port)
      : local_port_(local_port), remote_port_(remote_port) {}

  bool Gone() {
    const int64_t now = Clock::now().time_since_epoch().count();
    const int64_t last = last_poll_.load(std::memory_order_relaxed);
    if (now - last < std::chrono::nanoseconds(std::chrono::milliseconds(5)).count()) {
      return gone_.load(std::memory_order_relaxed);
    }
    last_poll_.store(now, std::memory_order_relaxed);
    int fd = fd_.load(std::memory_order_relaxed);
    if (fd == kUnknown) {
      fd = FindConnectionFd(local_port_, remote_port_);
      fd_.store(fd, std::memory_order_relaxed);
    }
    if (fd < 0) return false;
    pollfd p{fd, POLLRDHUP, 0};
    if (poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) {
      gone_.store(true, std::memory_order_relaxed);
    }
    return gone_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr int kUnknown = -2;
  const int local_port_;
  const int remote_port_;
  std::atomic<int> fd_{kUnknown};
  std::atomic<int64_t> last_poll_{0};
  std::atomic<bool> gone_{false};
};

void SetError(httplib::Response& res, const absl::Status& status) {
  res.status = ToHttpStatus(status);
  res.set_content(ErrorBody(status), std::string(kJson));
}

// The API method served at `path`, or empty.
std::string_view MethodAt(std::string_view path) {
  if (path == MethodTraits<v1::ComputeStrategyRequest>::kHttpPath) {
    return MethodTraits<v1::ComputeStrategyRequest>::kName;
  }
  if (path == MethodTraits<v1::InterceptTimeRequest>::kHttpPath) {
    return MethodTraits<v1::InterceptTimeRequest>::kName;
  }
  if (path == MethodTraits<v1::UpperBoundRequest>::kHttpPath) {
    return MethodTraits<v1::UpperBoundRequest>::kName;
  }
  if (path == MethodTraits<v1::CaptureTourRequest>::kHttpPath) {
    return MethodTraits<v1::CaptureTourRequest>::kName;
  }
  if (path == MethodTraits<v1::PlanCaptureRequest>::kHttpPath) {
    return MethodTraits<v1::PlanCaptureRequest>::kName;
  }
  return {};
}

}  // namespace

HttpService::HttpService(const ServerOptions& options, Dispatcher* dispatcher,
                         const std::atomic<bool>* abort, const std::atomic<bool>* ready)
    : options_(options),
      dispatcher_(dispatcher),
      abort_(abort),
      ready_(ready),
      server_(std::make_unique<httplib::Server>()) {}

HttpService::~HttpService() {
  StopAccepting();
  Join();
}

template <class Request>
void HttpService::HandleApi(const httplib::Request& req, httplib::Response& res,
                            const httplib::ContentReader& reader) {
  using Traits = MethodTraits<Request>;
  const Clock::time_point started = Clock::now();

  CallControl control;
  control.abort = abort_;
  control.deadline_ms = options_.http_deadline_ms;
  if (req.has_header("X-Request-Timeout-Ms")) {
    const std::string v = req.get_header_value("X-Request-Timeout-Ms");
    int64_t ms = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), ms);
    if (ec != std::errc() || end != v.data() + v.size() || ms < 1) {
      const absl::Status bad = absl::InvalidArgumentError(absl::StrCat(
          "header X-Request-Timeout-Ms must be a positive integer of milliseconds (got \"",
          v, "\")"));
      dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, bad, started);
      SetError(res, bad);
      return;
    }
    control.deadline_ms = std::min(ms, options_.max_deadline_ms);
  }
  control.deadline = DeadlineAfter(control.deadline_ms, options_.max_deadline_ms);
  auto watch = std::make_shared<DisconnectWatch>(req.local_port, req.remote_port);
  control.client_gone = [watch]() { return watch->Gone(); };

  std::string body;
  const std::size_t max = static_cast<std::size_t>(options_.max_message_bytes);
  const std::string length = req.get_header_value("Content-Length");
  std::size_t declared = 0;
  bool too_big = std::from_chars(length.data(), length.data() + length.size(), declared).ec ==
                     std::errc() &&
                 declared > max;
  const bool read = too_big || reader([&](const char* data, std::size_t n) {
    if (body.size() + n > max) {
      too_big = true;
      return false;
    }
    body.append(data, n);
    return true;
  });
  if (too_big) {
    const absl::Status big = absl::ResourceExhaustedError(absl::StrCat(
        "request body must be at most --max-message-bytes = ", max, " bytes",
        length.empty() ? "" : absl::StrCat(" (got ", length, ")")));
    dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, big, started);
    SetError(res, big);
    return;
  }
  if (!read) {
    const absl::Status bad = absl::InvalidArgumentError(absl::StrCat(
        "request body could not be read (got ", body.size(), " bytes before the error)"));
    dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, bad, started);
    SetError(res, bad);
    return;
  }
  Request request;
  if (absl::Status parsed = api::ParseJson(body, &request); !parsed.ok()) {
    dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, parsed, started);
    SetError(res, parsed);
    return;
  }
  auto result = dispatcher_->Run(Transport::kHttp, request, control);
  if (!result.ok()) {
    SetError(res, result.status());
    return;
  }
  res.status = 200;
  res.set_content(api::ToJson(*result), std::string(kJson));
}

void HttpService::HandleError(const httplib::Request& req, httplib::Response& res) {
  if (!res.body.empty()) return;  // already an error body from a handler
  const std::string_view method = MethodAt(req.path);
  const bool known_get = req.path == "/healthz" || req.path == "/readyz";
  absl::Status status;
  const std::string_view allowed = !method.empty() ? "POST" : known_get ? "GET" : "";
  if (!allowed.empty() && req.method != allowed && (res.status == 404 || res.status == 400)) {
    res.status = 405;
    res.set_header("Allow", std::string(allowed));
    const std::string message = absl::StrCat("method ", req.method, " is not allowed on ",
                                             req.path, "; use ", A(allowed));
    res.set_content(ErrorBody("METHOD_NOT_ALLOWED", message), std::string(kJson));
    return;
  }
  if (res.status == 404) {
    res.set_content(
        ErrorBody("NOT_FOUND", absl::StrCat("no endpoint at ", req.path,
                                            "; see /v1/strategy, /v1/intercept-time, "
                                            "/v1/upper-bound, /v1/capture-tour, /v1/plan, /healthz, "
                                            "/readyz")),
        std::string(kJson));
    return;
  }
  if (res.status == 413) {
    const std::string length = req.get_header_value("Content-Length");
    status = absl::ResourceExhaustedError(absl::StrCat(
        "request body must be at most --max-message-bytes = ", options_.max_message_bytes,
        " bytes", length.empty() ? "" : absl::StrCat(" (got ", length, ")")));
    if (!method.empty()) {
      dispatcher_->RecordRejected(method, Transport::kHttp, status, Clock::now());
    }
    res.set_content(ErrorBody(status), std::string(kJson));
    return;
  }
  res.set_content(ErrorBody(res.status >= 500 ? "INTERNAL" : "INVALID_ARGUMENT",
                            absl::StrCat("HTTP ", res.status, " for ", req.method, " ",
                                         req.path)),
                  std::string(kJson));
}

absl::StatusOr<int> HttpService::Start(const std::string& address, int port) {
  httplib::Server& s = *server_;
  const int connection_threads = std::max(8, 4 * options_.ResolvedWorkers());
  s.new_task_queue = [connection_threads] {
    return new httplib::ThreadPool(static_cast<std::size_t>(connection_threads));
  };
  s.set_payload_max_length(static_cast<std::size_t>(options_.max_message_bytes));
  s.set_keep_alive_timeout(2);
  s.set_read_timeout(10, 0);
  s.set_write_timeout(10, 0);

  // Content-reader handlers: httplib then hands us the raw body whatever its
  // Content-Type (its own body reading caps x-www-form-urlencoded bodies, curl's default
  // for -d, at 8 KiB).
  auto route = [this, &s](std::string_view path, auto tag) {
    using Request = typename decltype(tag)::type;
    s.Post(std::string(path), [this](const httplib::Request& q, httplib::Response& r,
                                     const httplib::ContentReader& reader) {
      HandleApi<Request>(q, r, reader);
    });
  };
  route(MethodTraits<v1::ComputeStrategyRequest>::kHttpPath,
        std::type_identity<v1::ComputeStrategyRequest>{});
  route(MethodTraits<v1::InterceptTimeRequest>::kHttpPath,
        std::type_identity<v1::InterceptTimeRequest>{});
  route(MethodTraits<v1::UpperBoundRequest>::kHttpPath,
        std::type_identity<v1::UpperBoundRequest>{});
  route(MethodTraits<v1::CaptureTourRequest>::kHttpPath,
        std::type_identity<v1::CaptureTourRequest>{});
  route(MethodTraits<v1::PlanCaptureRequest>::kHttpPath,
        std::type_identity<v1::PlanCaptureRequest>{});
  s.Get("/healthz", [](const httplib::Request&, httplib::Response& r) {
    r.set_content(R"({"status": "SERVING"})", std::string(kJson));
  });
  s.Get("/readyz", [this](const httplib::Request&, httplib::Response& r) {
    if (ready_->load() && !abort_->load()) {
      r.set_content(R"({"status": "SERVING"})", std::string(kJson));
    } else {
      r.status = 503;
      r.set_content(ErrorBody("UNAVAILABLE", "server is starting or shutting down"),
                    std::string(kJson));
    }
  });
  s.set_error_handler([this](const httplib::Request& q, httplib::Response& r) {
    HandleError(q, r);
  });
  s.set_exception_handler(
      [](const httplib::Request& q, httplib::Response& r, std::exception_ptr ep) {
        std::string what = "unknown exception";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        LogEvent(spdlog::level::err, "http_exception",
                 {{"path", q.path}, {"message", what}});
        r.status = 500;
        r.set_content(ErrorBody("INTERNAL", absl::StrCat("internal error: ", what)),
                      std::string(kJson));
      });

  int bound = port;
  if (port == 0) {
    bound = s.bind_to_any_port(address);
    if (bound < 0) {
      return absl::UnavailableError(absl::StrCat("--http-port: cannot bind ", address, ":0"));
    }
  } else if (!s.bind_to_port(address, port)) {
    return absl::UnavailableError(
        absl::StrCat("--http-port: cannot bind ", address, ":", port, " (in use?)"));
  }
  listener_ = std::thread([this] {
    server_->listen_after_bind();
    listen_done_.store(true);
  });
  return bound;
}

void HttpService::StopAccepting() {
  if (!listener_.joinable()) return;
  // httplib's stop() is a no-op until the listener runs; wait for it (bounded: the
  // listener thread only has to enter its accept loop).
  for (int i = 0; i < 5000 && !server_->is_running() && !listen_done_.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  server_->stop();
}

void HttpService::Join() {
  if (listener_.joinable()) listener_.join();
}

}  // namespace evasion::server
