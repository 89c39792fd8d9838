// SPDX-License-Identifier: Apache-2.0
#include "server/metrics.h"

#include <array>
#include <atomic>
#include <cstddef>
#include <string>

#include "server/status_mapping.h"

namespace evasion::server {
namespace {

prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  // 10 us .. ~84 s, x2.5 per bucket: covers a closed form and a 2^24 exhaustive search.
  prometheus::Histogram::BucketBoundaries b;
  for (double v = 1e-5; v < 100.0; v *= 2.5) b.push_back(v);
  return b;
}

prometheus::Histogram::BucketBoundaries EvaderBuckets() {
  prometheus::Histogram::BucketBoundaries b;
  for (double v = 1; v <= 1e7; v *= 4) b.push_back(v);
  return b;
}

std::string_view CodeLabel(absl::StatusCode code) { return CodeName(code); }

// A metric family of `builder`'s type (prometheus::BuildCounter(), ...) in `registry`.
template <class Builder>
auto* Family(Builder builder, const std::string& name, const std::string& help,
             prometheus::Registry* registry) {
  return &builder.Name(name).Help(help).Register(*registry);
}

// The counter of `family` for `code` on `transport` (labelled with `method` too when it is
// not null), from `cache` when it holds it, else made and cached. Family::Add returns the
// same series for the same labels, so a race here only stores the same pointer twice.
template <std::size_t kCodeCount, std::size_t kTransportCount>
prometheus::Counter* CodeCounter(
    std::array<std::array<std::atomic<prometheus::Counter*>, kCodeCount>, kTransportCount>& cache,
    prometheus::Family<prometheus::Counter>* family, const std::string* method, int transport,
    absl::StatusCode code) {
  const int c = static_cast<int>(code);
  const bool cached = c >= 0 && c < static_cast<int>(kCodeCount);
  prometheus::Counter* counter =
      cached ? cache[transport][c].load(std::memory_order_acquire) : nullptr;
  if (counter == nullptr) {
    prometheus::Labels labels = {{"code", std::string(CodeLabel(code))},
                                 {"transport", std::string(Metrics::TransportLabel(transport))}};
    if (method != nullptr) labels.emplace("method", *method);
    counter = &family->Add(labels);
    if (cached) cache[transport][c].store(counter, std::memory_order_release);
  }
  return counter;
}

}  // namespace

Metrics::Metrics(std::string_view version, std::string_view revision)
    : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = Family(prometheus::BuildCounter(), "evasion_requests_total",
                     "API requests by method, final status code and transport", registry_.get());
  latency_ = Family(prometheus::BuildHistogram(), "evasion_request_duration_seconds",
                    "Server-side request latency by method and algorithm", registry_.get());
  in_flight_ = Family(prometheus::BuildGauge(), "evasion_requests_in_flight",
                      "API requests being served, by transport", registry_.get());
  evaders_ = Family(prometheus::BuildHistogram(), "evasion_request_evaders",
                    "Evaders per request (UpperBound: its n), by method", registry_.get());
  build_info_ = Family(prometheus::BuildGauge(), "evasion_build_info",
                       "Always 1; labels carry the version and git revision", registry_.get());
  build_info_->Add({{"version", std::string(version)}, {"revision", std::string(revision)}}).Set(1);
  shed_ = Family(prometheus::BuildCounter(), "evasion_requests_shed_total",
                 "API calls refused at once because every compute slot was busy and "
                 "--max-queued calls already waited, by method, transport and code",
                 registry_.get());
  batch_items_ = Family(prometheus::BuildCounter(), "evasion_batch_items_total",
                        "Items of ComputeStrategyBatch calls answered, by transport and code "
                        "(OK: a result; otherwise the item's error)",
                        registry_.get());
  // Create the in-flight series up front so a scrape shows 0 before the first call.
  for (int t = 0; t < kTransports; ++t) {
    in_flight_gauges_[t] = &in_flight_->Add({{"transport", std::string(TransportLabel(t))}});
  }
}

Metrics::Method* Metrics::ForMethod(std::string_view name) {
  std::lock_guard<std::mutex> lock(methods_mu_);
  for (const auto& m : methods_) {
    if (m->name() == name) return m.get();
  }
  methods_.push_back(std::make_unique<Method>(this, name));
  return methods_.back().get();
}

Metrics::Method::Method(Metrics* metrics, std::string_view name) : metrics_(metrics), name_(name) {
  static const auto kEvaderBuckets = EvaderBuckets();
  evaders_ = &metrics_->evaders_->Add({{"method", name_}}, kEvaderBuckets);
}

void Metrics::Method::RecordRequest(int transport, absl::StatusCode code,
                                    std::string_view algorithm, double seconds) {
  CodeCounter(requests_, metrics_->requests_, &name_, transport, code)->Increment();

  prometheus::Histogram* histogram = nullptr;
  {
    std::lock_guard<std::mutex> lock(latency_mu_);
    for (const auto& [a, h] : latency_) {
      if (a == algorithm) {
        histogram = h;
        break;
      }
    }
    if (histogram == nullptr) {
      static const auto kLatencyBuckets = LatencyBuckets();
      histogram = &metrics_->latency_->Add(
          {{"method", name_}, {"algorithm", std::string(algorithm)}}, kLatencyBuckets);
      latency_.emplace_back(algorithm, histogram);
    }
  }
  histogram->Observe(seconds);
}

void Metrics::Method::RecordEvaders(std::size_t evaders) {
  evaders_->Observe(static_cast<double>(evaders));
}

void Metrics::Method::RecordShed(int transport, absl::StatusCode code) {
  CodeCounter(shed_, metrics_->shed_, &name_, transport, code)->Increment();
}

void Metrics::RecordBatchItem(int transport, absl::StatusCode code) {
  CodeCounter(batch_item_series_, batch_items_, nullptr, transport, code)->Increment();
}

}  // namespace evasion::server
