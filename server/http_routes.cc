// SPDX-License-Identifier: Apache-2.0
// The HTTP front's routes (server/http_service.h): the five /v1 methods and
// POST /v1/strategy:batch (JSON array or ndjson, answered in request order through the
// dispatcher, one window of --batch-read-ahead items), /healthz, /readyz, the OpenAPI
// description and the playground's files. Transport and policy only: each request is parsed
// by api/json.h and computed by the dispatcher. The event loop and connections are in
// http_service.cc.
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/batch_json.h"
#include "api/json.h"
#include "api/shorten.h"
#include "server/batch_window.h"
#include "server/http_responses.h"
#include "server/http_service.h"
#include "server/openapi.h"
#include "server/status_mapping.h"
#include "server/web_assets.h"

namespace evasion::server {
namespace {

// The /healthz and /readyz body, {"status": "SERVING"}.
std::string ServingBody() { return api::JsonObject().Add("status", "SERVING").Finish(); }

}  // namespace

// ---------------------------------------------------------------------------------------
// Routes.

absl::StatusOr<CallControl> HttpService::ControlFor(const HttpRequest& req) const {
  CallControl control;
  control.abort = abort_;
  control.deadline_ms = options_.http_deadline_ms;
  if (const std::string_view v = req.header("X-Request-Timeout-Ms"); !v.empty()) {
    int64_t ms = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), ms);
    if (ec != std::errc() || end != v.data() + v.size() || ms < 1) {
      return absl::InvalidArgumentError(absl::StrCat(
          "header X-Request-Timeout-Ms must be a positive integer of milliseconds (got \"",
          api::Shortened(v), "\")"));
    }
    control.deadline_ms = std::min(ms, options_.max_deadline_ms);
  }
  control.deadline = DeadlineAfter(control.deadline_ms, options_.max_deadline_ms);
  // The connection (which owns the flag) lives until `reply` has been called, and the
  // computation ends before that.
  const std::atomic<bool>* gone = req.client_gone;
  if (gone != nullptr) control.client_gone = [gone] { return gone->load(); };
  return control;
}

template <class Request>
void HttpService::HandleApi(const HttpRequest& req, HttpReply reply) {
  using Traits = MethodTraits<Request>;
  using Response = typename Traits::Response;
  const Clock::time_point started = Clock::now();

  absl::StatusOr<CallControl> made = ControlFor(req);
  if (!made.ok()) {
    dispatcher_->RecordRejected(Traits::kName, Transport::kHttp, made.status(), started);
    return reply(ErrorResponse(made.status()));
  }
  CallControl control = *std::move(made);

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

namespace {

// One POST /v1/strategy:batch: its parsed items, their answers' JSON, and the pump that
// keeps at most read_ahead of them in the dispatcher (docs/service.md, "Batch stream").
// Shared by the handler and the items' completions; `mu` guards everything below it.
struct HttpBatch {
  Dispatcher* dispatcher = nullptr;
  CallControl control;
  bool ndjson = false;
  Clock::time_point started;
  HttpReply reply;
  std::vector<v1::ComputeStrategyRequest> requests;
  std::vector<absl::Status> parsed;  // per item: OK, or why its text is no request

  std::mutex mu;
  BatchWindow window{1, 1};
  std::vector<std::string> answers;  // per item: its JSON line once answered
  absl::Status ended;                // deadline passed, client gone, or answer too large
  std::size_t answer_bytes = 0;
  std::size_t max_answer_bytes = 0;
  std::size_t next = 0;  // next item to submit
  bool pumping = false;  // one thread submits at a time (no recursion)
  bool again = false;    // an item finished while another thread pumped
  bool replied = false;
};

bool EndsTheCall(const absl::Status& s) {
  return s.code() == absl::StatusCode::kDeadlineExceeded ||
         s.code() == absl::StatusCode::kCancelled;
}

// The item's line: {"index": "i", "result": {...}} or {"index": "i", "error": {code,
// message, field}} (the schema's Error, as every HTTP error body).
std::string ItemJson(std::size_t index, const absl::Status& status,
                     v1::ComputeStrategyResponse* response) {
  if (status.ok()) {
    v1::ComputeStrategyBatchItem item;
    item.set_index(index);
    item.mutable_result()->Swap(response);
    return api::ToJson(item);
  }
  return absl::StrCat("{\"index\":\"", index, "\",\"error\":", ErrorBody(status), "}");
}

void PumpBatch(const std::shared_ptr<HttpBatch>& b);

// Item `i` is answered (any thread).
void BatchItemDone(const std::shared_ptr<HttpBatch>& b, std::size_t i, const absl::Status& status,
                   v1::ComputeStrategyResponse* response) {
  std::string line;
  if (!EndsTheCall(status)) line = ItemJson(i, status, response);
  b->dispatcher->mutable_metrics()->RecordBatchItem(static_cast<int>(Transport::kHttp),
                                                    status.code());
  {
    std::lock_guard<std::mutex> lock(b->mu);
    if (EndsTheCall(status) && b->ended.ok()) b->ended = status;
    b->answer_bytes += line.size();
    if (b->answer_bytes > b->max_answer_bytes && b->ended.ok()) {
      b->ended = absl::ResourceExhaustedError(absl::StrCat(
          "the batch's answer would pass ", b->max_answer_bytes,
          " bytes (16 x --max-message-bytes); send fewer items per request, or use the gRPC "
          "stream ComputeStrategyBatch, which is flow-controlled"));
    }
    b->answers[i] = std::move(line);
    b->window.Complete(static_cast<int64_t>(i));
    while (b->window.TakeNext()) {
    }
  }
  PumpBatch(b);
}

// Submits items while fewer than read_ahead are held, then answers once all are done.
void PumpBatch(const std::shared_ptr<HttpBatch>& b) {
  std::unique_lock<std::mutex> lock(b->mu);
  if (b->pumping) {
    b->again = true;
    return;
  }
  b->pumping = true;
  do {
    b->again = false;
    while (b->window.CanRead() && b->next < b->requests.size()) {
      if (!b->ended.ok()) {
        b->window.Close();  // the rest would only fail the same way
        break;
      }
      const std::size_t i = b->next++;
      b->window.Add().IgnoreError();  // within max_items: counted when split
      lock.unlock();
      if (!b->parsed[i].ok()) {
        b->dispatcher->RecordRejected(MethodTraits<v1::ComputeStrategyRequest>::kName,
                                      Transport::kHttp, b->parsed[i], Clock::now());
        BatchItemDone(b, i, b->parsed[i], nullptr);
      } else {
        auto response = std::make_unique<v1::ComputeStrategyResponse>();
        v1::ComputeStrategyResponse* raw = response.get();
        b->dispatcher->Submit(Transport::kHttp, &b->requests[i], raw, b->control,
                              [b, i, response = std::move(response)](const absl::Status& s) {
                                BatchItemDone(b, i, s, response.get());
                              });
      }
      lock.lock();
    }
  } while (b->again);
  b->pumping = false;
  if (b->next == b->requests.size()) b->window.Close();
  if (b->replied || !(b->window.Drained() || (!b->ended.ok() && b->window.Held() == 0))) return;
  b->replied = true;
  const absl::Status ended = b->ended;
  std::vector<std::string> answers = std::move(b->answers);
  lock.unlock();
  b->dispatcher->RecordCall("ComputeStrategyBatch", Transport::kHttp, b->requests.size(), ended,
                            b->started);
  if (!ended.ok()) return b->reply(ErrorResponse(ended));
  std::string body;
  std::size_t size = 2;
  for (const std::string& a : answers) size += a.size() + 1;
  body.reserve(size);
  if (!b->ndjson) body += '[';
  for (std::size_t i = 0; i < answers.size(); ++i) {
    if (!b->ndjson && i > 0) body += ',';
    body += answers[i];
    if (b->ndjson) body += '\n';
  }
  if (!b->ndjson) body += ']';
  HttpResponse response = JsonResponse(std::move(body));
  if (b->ndjson) response.content_type = "application/x-ndjson";
  b->reply(std::move(response));
}

bool IsNdjson(std::string_view content_type) {
  const std::size_t semicolon = content_type.find(';');
  std::string_view type = content_type.substr(0, semicolon);
  while (!type.empty() && type.back() == ' ') type.remove_suffix(1);
  return type == "application/x-ndjson";
}

}  // namespace

void HttpService::HandleBatch(const HttpRequest& req, HttpReply reply) {
  constexpr std::string_view kMethod = "ComputeStrategyBatch";
  const Clock::time_point started = Clock::now();
  absl::StatusOr<CallControl> control = ControlFor(req);
  if (!control.ok()) {
    dispatcher_->RecordRejected(kMethod, Transport::kHttp, control.status(), started);
    return reply(ErrorResponse(control.status()));
  }
  auto b = std::make_shared<HttpBatch>();
  b->ndjson = IsNdjson(req.header("Content-Type"));
  const absl::StatusOr<std::vector<api::BatchItemText>> items =
      b->ndjson ? api::SplitJsonLines(req.body, options_.batch_max_items, "--batch-max-items")
                : api::SplitJsonArray(req.body, options_.batch_max_items, "--batch-max-items");
  if (!items.ok()) {
    dispatcher_->RecordRejected(kMethod, Transport::kHttp, items.status(), started);
    return reply(ErrorResponse(items.status()));
  }
  b->dispatcher = dispatcher_;
  b->control = *std::move(control);
  b->started = started;
  b->reply = std::move(reply);
  b->requests.resize(items->size());
  b->parsed.reserve(items->size());
  for (std::size_t i = 0; i < items->size(); ++i) {
    absl::Status s = api::ParseJson((*items)[i].text, &b->requests[i]);
    if (!s.ok() && b->ndjson) {
      s = absl::Status(s.code(), absl::StrCat("line ", (*items)[i].line, ": ", s.message()));
    }
    b->parsed.push_back(std::move(s));
  }
  b->answers.resize(items->size());
  b->max_answer_bytes = 16 * static_cast<std::size_t>(options_.max_message_bytes);
  b->window = BatchWindow(options_.ResolvedBatchReadAhead(), options_.batch_max_items);
  PumpBatch(b);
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
      {"POST", "/v1/strategy:batch", "ComputeStrategyBatch",
       [this](const HttpRequest& q, HttpReply r) { HandleBatch(q, std::move(r)); }},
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
    routes.push_back(
        {"GET", a.path, "", [&a](const HttpRequest&, HttpReply r) {
           HttpResponse response{200, std::string(a.body), std::string(a.content_type), {}};
           for (const auto& [k, v] : a.headers) response.headers.emplace_back(k, v);
           r(std::move(response));
         }});
  }
  return routes;
}

}  // namespace evasion::server
