// SPDX-License-Identifier: Apache-2.0
// Prometheus metrics of the server (prometheus-cpp): request counts by method, code and
// transport, latency by method and algorithm, in-flight calls, evaders per request and a
// build-info gauge, and calls shed by the compute queue. Thread-safe. Per-call recording
// takes cached series pointers (prometheus-cpp's Family::Add hashes and locks on every
// call): a counter per (method, transport, code) and a histogram per (method, algorithm).
// Items of ComputeStrategyBatch calls are also counted by outcome (RecordBatchItem).
#ifndef EVASION_SERVER_METRICS_H_
#define EVASION_SERVER_METRICS_H_

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"
#include "prometheus/registry.h"

namespace evasion::server {

class Metrics final {
 public:
  Metrics(std::string_view version, std::string_view revision);
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

  // Transport index used below: 0 = grpc, 1 = http.
  static constexpr int kTransports = 2;
  static std::string_view TransportLabel(int transport) { return transport == 0 ? "grpc" : "http"; }

  // The series of one API method; get it once (ForMethod) and keep the pointer. Recording
  // is lock-free after the first call with each label set.
  class Method final {
   public:
    Method(Metrics* metrics, std::string_view name);
    Method(const Method&) = delete;
    Method& operator=(const Method&) = delete;

    // One finished request (any outcome). `algorithm` must outlive the Metrics (a literal).
    void RecordRequest(int transport, absl::StatusCode code, std::string_view algorithm,
                       double seconds);
    // Evaders in a request that parsed (UpperBound: its n).
    void RecordEvaders(std::size_t evaders);
    // A call refused because the compute queue was full (also counted by RecordRequest).
    void RecordShed(int transport, absl::StatusCode code);
    const std::string& name() const { return name_; }

   private:
    static constexpr int kCodes = 17;  // absl::StatusCode 0..16
    Metrics* const metrics_;
    const std::string name_;
    prometheus::Histogram* evaders_;
    std::array<std::array<std::atomic<prometheus::Counter*>, kCodes>, kTransports> requests_{};
    std::array<std::array<std::atomic<prometheus::Counter*>, kCodes>, kTransports> shed_{};
    std::mutex latency_mu_;
    std::vector<std::pair<std::string_view, prometheus::Histogram*>> latency_;
  };

  // The series of API method `name` (created on first use, then the same pointer).
  Method* ForMethod(std::string_view name);

  // One item of a ComputeStrategyBatch call answered (an item with its result: OK; an
  // error item: its code) on `transport`: evasion_batch_items_total{transport, code}. The
  // item's computation is also a ComputeStrategy request of evasion_requests_total.
  void RecordBatchItem(int transport, absl::StatusCode code);

  // Calls being served (running or queued for a compute slot) on `transport`.
  prometheus::Gauge* in_flight(int transport) const { return in_flight_gauges_[transport]; }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Family<prometheus::Gauge>* in_flight_;
  prometheus::Family<prometheus::Histogram>* evaders_;
  prometheus::Family<prometheus::Gauge>* build_info_;
  prometheus::Family<prometheus::Counter>* shed_;
  prometheus::Family<prometheus::Counter>* batch_items_;
  std::array<std::array<std::atomic<prometheus::Counter*>, 17>, kTransports> batch_item_series_{};
  std::array<prometheus::Gauge*, kTransports> in_flight_gauges_{};
  std::mutex methods_mu_;
  std::vector<std::unique_ptr<Method>> methods_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_METRICS_H_
