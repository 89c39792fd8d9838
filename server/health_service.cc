// SPDX-License-Identifier: Apache-2.0
#include "server/health_service.h"

#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"

namespace evasion::server {

using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

// One Watch stream. One write at a time (the callback API's rule): a status that arrives
// while a write is in flight replaces any earlier pending one, so the client always ends
// on the latest status. Finish comes after the last write completes. Deletes itself in
// OnDone, after the service has forgotten it.
class HealthService::WatchReactor final : public grpc::ServerWriteReactor<HealthCheckResponse> {
 public:
  WatchReactor(HealthService* service, std::string name)
      : service_(service), name_(std::move(name)) {}

  // Queues `status` for the client; with `last`, the stream ends after it.
  void Send(ServingStatus status, bool last) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (finishing_) return;
      finish_after_write_ = finish_after_write_ || last;
      if (writing_) {
        pending_ = status;
        return;
      }
      writing_ = true;
      out_.set_status(status);
    }
    StartWrite(&out_);
  }

  const std::string& name() const { return name_; }

 private:
  void OnWriteDone(bool ok) override {
    bool write = false;
    bool finish = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      writing_ = false;
      if (finishing_) return;
      if (!ok) {
        finishing_ = finish = true;  // the stream broke (client gone)
      } else if (pending_.has_value()) {
        out_.set_status(*pending_);
        pending_.reset();
        writing_ = write = true;
      } else if (finish_after_write_) {
        finishing_ = finish = true;
      }
    }
    if (write) {
      StartWrite(&out_);
    } else if (finish) {
      Finish(ok ? grpc::Status::OK : grpc::Status(grpc::StatusCode::CANCELLED, "write failed"));
    }
  }

  void OnCancel() override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (finishing_) return;
      pending_.reset();
      if (writing_) {  // the write in flight completes (ok = false) and finishes there
        finish_after_write_ = true;
        return;
      }
      finishing_ = true;
    }
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "Watch cancelled"));
  }

  void OnDone() override {
    service_->Remove(this);
    delete this;
  }

  HealthService* const service_;
  const std::string name_;
  std::mutex mu_;
  HealthCheckResponse out_;  // the write in flight (one at a time)
  std::optional<ServingStatus> pending_;
  bool writing_ = false;
  bool finish_after_write_ = false;
  bool finishing_ = false;
};

HealthService::ServingStatus HealthService::StatusLocked(const std::string& service) const {
  const auto it = statuses_.find(service);
  return it == statuses_.end() ? HealthCheckResponse::SERVICE_UNKNOWN : it->second;
}

void HealthService::SetServingStatus(const std::string& service, bool serving) {
  const ServingStatus status =
      serving ? HealthCheckResponse::SERVING : HealthCheckResponse::NOT_SERVING;
  std::lock_guard<std::mutex> lock(mu_);
  if (shut_down_) return;
  statuses_[service] = status;
  for (WatchReactor* w : watchers_) {
    if (w->name() == service) w->Send(status, false);
  }
}

void HealthService::Shutdown() {
  std::lock_guard<std::mutex> lock(mu_);
  if (shut_down_) return;
  shut_down_ = true;
  for (auto& [name, status] : statuses_) status = HealthCheckResponse::NOT_SERVING;
  // A reactor's OnDone waits for mu_ before it deletes itself, so every pointer here is
  // alive while the lock is held.
  for (WatchReactor* w : watchers_) w->Send(StatusLocked(w->name()), true);
}

grpc::ServerUnaryReactor* HealthService::Check(grpc::CallbackServerContext* context,
                                               const HealthCheckRequest* request,
                                               HealthCheckResponse* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  ServingStatus status;
  {
    std::lock_guard<std::mutex> lock(mu_);
    status = StatusLocked(request->service());
  }
  if (status == HealthCheckResponse::SERVICE_UNKNOWN) {
    reactor->Finish(
        grpc::Status(grpc::StatusCode::NOT_FOUND,
                     absl::StrCat("service: unknown service name \"", request->service(), "\"")));
    return reactor;
  }
  response->set_status(status);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerWriteReactor<HealthCheckResponse>* HealthService::Watch(
    grpc::CallbackServerContext* /*context*/, const HealthCheckRequest* request) {
  auto* reactor = new WatchReactor(this, request->service());
  std::lock_guard<std::mutex> lock(mu_);
  watchers_.insert(reactor);
  reactor->Send(StatusLocked(request->service()), shut_down_);
  return reactor;
}

void HealthService::Remove(WatchReactor* reactor) {
  std::lock_guard<std::mutex> lock(mu_);
  watchers_.erase(reactor);
}

}  // namespace evasion::server
