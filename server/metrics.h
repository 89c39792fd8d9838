// Prometheus metrics of the server (prometheus-cpp): request counts by method, code and
// transport, latency by method and algorithm, in-flight calls, evaders per request and a
// build-info gauge. Thread-safe (prometheus-cpp families lock internally); the only shared
// mutable state of the server.
#ifndef EVASION_SERVER_METRICS_H_
#define EVASION_SERVER_METRICS_H_

#include <cstddef>
#include <memory>
#include <string_view>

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

  // One finished request (any outcome) on an API method.
  void RecordRequest(std::string_view method, std::string_view transport,
                     std::string_view code, std::string_view algorithm, double seconds);
  // Evaders in a request that parsed (UpperBound: its n).
  void RecordEvaders(std::string_view method, std::size_t evaders);

  // RAII: counts the call as in flight for its lifetime.
  class InFlight final {
   public:
    InFlight(const Metrics& metrics, std::string_view transport);
    ~InFlight();
    InFlight(const InFlight&) = delete;
    InFlight& operator=(const InFlight&) = delete;

   private:
    prometheus::Gauge* gauge_;
  };

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Family<prometheus::Gauge>* in_flight_;
  prometheus::Family<prometheus::Histogram>* evaders_;
  prometheus::Family<prometheus::Gauge>* build_info_;
};

}  // namespace evasion::server

#endif  // EVASION_SERVER_METRICS_H_
