#include "server/metrics.h"

#include <string>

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

}  // namespace

Metrics::Metrics(std::string_view version, std::string_view revision)
    : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("evasion_requests_total")
                   .Help("API requests by method, final status code and transport")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("evasion_request_duration_seconds")
                  .Help("Server-side request latency by method and algorithm")
                  .Register(*registry_);
  in_flight_ = &prometheus::BuildGauge()
                    .Name("evasion_requests_in_flight")
                    .Help("API requests being served, by transport")
                    .Register(*registry_);
  evaders_ = &prometheus::BuildHistogram()
                  .Name("evasion_request_evaders")
                  .Help("Evaders per request (UpperBound: its n), by method")
                  .Register(*registry_);
  build_info_ = &prometheus::BuildGauge()
                     .Name("evasion_build_info")
                     .Help("Always 1; labels carry the version and git revision")
                     .Register(*registry_);
  build_info_->Add({{"version", std::string(version)}, {"revision", std::string(revision)}})
      .Set(1);
  // Create the in-flight series up front so a scrape shows 0 before the first call.
  in_flight_->Add({{"transport", "grpc"}});
  in_flight_->Add({{"transport", "http"}});
}

void Metrics::RecordRequest(std::string_view method, std::string_view transport,
                            std::string_view code, std::string_view algorithm,
                            double seconds) {
  requests_
      ->Add({{"method", std::string(method)},
             {"code", std::string(code)},
             {"transport", std::string(transport)}})
      .Increment();
  static const auto kLatencyBuckets = LatencyBuckets();
  latency_
      ->Add({{"method", std::string(method)}, {"algorithm", std::string(algorithm)}},
            kLatencyBuckets)
      .Observe(seconds);
}

void Metrics::RecordEvaders(std::string_view method, std::size_t evaders) {
  static const auto kEvaderBuckets = EvaderBuckets();
  evaders_->Add({{"method", std::string(method)}}, kEvaderBuckets)
      .Observe(static_cast<double>(evaders));
}

Metrics::InFlight::InFlight(const Metrics& metrics, std::string_view transport)
    : gauge_(&metrics.in_flight_->Add({{"transport", std::string(transport)}})) {
  gauge_->Increment();
}

Metrics::InFlight::~InFlight() { gauge_->Decrement(); }

}  // namespace evasion::server
