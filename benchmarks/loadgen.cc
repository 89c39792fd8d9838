// evasion-loadgen: closed-loop load generator for evasion-server's gRPC ComputeStrategy.
// N concurrent channels (one thread and one TCP connection each) send seeded random
// requests until --requests are done or --duration passes, then it prints throughput and
// p50/p90/p99 latency. Targets loopback only. Threads share only atomics and their own
// latency vectors, merged after join.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "CLI/CLI.hpp"
#include "api/json.h"
#include "evasion/v1/evasion.grpc.pb.h"
#include "evasion/v1/evasion.pb.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string server = "127.0.0.1:50051";
  int channels = 4;
  uint64_t requests = 2000;
  double duration_s = 10.0;
  int n = 32;
  std::string algorithm = "EXACT";
  double deadline_s = 5.0;
  uint64_t seed = 1;
  int distinct = 64;
  bool json = false;
};

// Returns an empty string when `server` names a loopback host, else the reason.
std::string CheckLoopback(const std::string& server) {
  const auto colon = server.rfind(':');
  if (colon == std::string::npos || colon + 1 == server.size()) {
    return "--server must be HOST:PORT (got '" + server + "')";
  }
  const std::string host = server.substr(0, colon);
  if (host != "127.0.0.1") {
    return "--server host must be loopback 127.0.0.1 (got '" + host + "')";
  }
  const std::string port = server.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
      std::stoi(port) < 1 || std::stoi(port) > 65535) {
    return "--server port must be 1..65535 (got '" + port + "')";
  }
  return "";
}

evasion::v1::ComputeStrategyRequest MakeRequest(int n, evasion::v1::Algorithm algorithm,
                                                uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-100.0, 100.0);
  evasion::v1::ComputeStrategyRequest req;
  req.mutable_pursuer()->set_x(0.0);
  req.mutable_pursuer()->set_y(0.0);
  for (int i = 0; i < n; ++i) {
    auto* e = req.add_evaders();
    e->set_x(coord(rng));
    e->set_y(coord(rng));
  }
  req.set_u_min(0.2);
  req.set_u_max(0.3);
  req.set_algorithm(algorithm);
  req.set_seed(seed);
  return req;
}

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  // Nearest-rank percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * sorted.size()));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"evasion-loadgen: gRPC load against evasion-server on loopback"};
  app.add_option("--server", o.server, "127.0.0.1:PORT (loopback only)")->capture_default_str();
  app.add_option("--channels", o.channels, "concurrent channels (one thread each)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--requests", o.requests, "stop after this many requests in total")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100'000'000}))->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this many seconds")
      ->check(CLI::Range(0.1, 3600.0))->capture_default_str();
  app.add_option("--n", o.n, "evaders per request")->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--algorithm", o.algorithm, "EXACT, SEQ_GREC, GREEDY, RANDOM_SAMPLING, EXHAUSTIVE")
      ->capture_default_str();
  app.add_option("--deadline", o.deadline_s, "per-call deadline in seconds")
      ->check(CLI::Range(0.001, 600.0))->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the request scenarios")->capture_default_str();
  app.add_option("--distinct", o.distinct, "distinct scenarios, cycled")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_flag("--json", o.json, "print one JSON object instead of text");
  CLI11_PARSE(app, argc, argv);

  if (const std::string why = CheckLoopback(o.server); !why.empty()) {
    std::fprintf(stderr, "evasion-loadgen: %s\n", why.c_str());
    return 2;
  }
  evasion::v1::Algorithm algorithm;
  if (!evasion::v1::Algorithm_Parse("ALGORITHM_" + o.algorithm, &algorithm)) {
    std::fprintf(stderr, "evasion-loadgen: --algorithm must be one of EXACT, SEQ_GREC, "
                         "GREEDY, RANDOM_SAMPLING, EXHAUSTIVE (got '%s')\n",
                 o.algorithm.c_str());
    return 2;
  }

  std::vector<evasion::v1::ComputeStrategyRequest> pool;
  for (int i = 0; i < o.distinct; ++i) pool.push_back(MakeRequest(o.n, algorithm, o.seed + i));

  // One connection per channel: a local subchannel pool stops gRPC from sharing one.
  std::vector<std::unique_ptr<evasion::v1::EvasionService::Stub>> stubs;
  for (int c = 0; c < o.channels; ++c) {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    args.SetMaxReceiveMessageSize(64 << 20);
    auto channel =
        grpc::CreateCustomChannel(o.server, grpc::InsecureChannelCredentials(), args);
    if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      std::fprintf(stderr, "evasion-loadgen: cannot connect to %s within 5 s\n",
                   o.server.c_str());
      return 1;
    }
    stubs.push_back(evasion::v1::EvasionService::NewStub(channel));
  }

  std::atomic<uint64_t> issued{0};
  std::vector<std::vector<double>> latencies(o.channels);
  std::mutex errors_mu;
  std::map<std::string, uint64_t> errors;  // by gRPC code name or "bad_response"
  const auto start = Clock::now();
  const auto stop_at = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(o.duration_s));
  std::vector<std::thread> threads;
  for (int c = 0; c < o.channels; ++c) {
    threads.emplace_back([&, c] {
      auto& mine = latencies[c];
      std::map<std::string, uint64_t> my_errors;
      while (Clock::now() < stop_at) {
        const uint64_t k = issued.fetch_add(1);
        if (k >= o.requests) break;
        const auto& req = pool[k % pool.size()];
        grpc::ClientContext ctx;
        // gRPC deadlines take system_clock time points.
        ctx.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(o.deadline_s)));
        evasion::v1::ComputeStrategyResponse resp;
        const auto t0 = Clock::now();
        const grpc::Status st = stubs[c]->ComputeStrategy(&ctx, req, &resp);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (!st.ok()) {
          ++my_errors["grpc_code_" + std::to_string(static_cast<int>(st.error_code()))];
        } else if (resp.speeds_size() != req.evaders_size() || !(resp.total_time() > 0.0)) {
          ++my_errors["bad_response"];
        } else {
          mine.push_back(ms);
        }
      }
      std::lock_guard<std::mutex> lock(errors_mu);
      for (const auto& [k, v] : my_errors) errors[k] += v;
    });
  }
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<double> all;
  for (const auto& v : latencies) all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  uint64_t failed = 0;
  for (const auto& [k, v] : errors) failed += v;
  const double rps = static_cast<double>(all.size()) / elapsed;
  const double p50 = Percentile(all, 50), p90 = Percentile(all, 90), p99 = Percentile(all, 99);
  const double pmax = all.empty() ? 0.0 : all.back();

  if (o.json) {
    const std::string line = evasion::api::JsonObject(evasion::api::JsonObject::Style::kCompact)
                                 .Add("server", o.server)
                                 .Add("channels", int64_t{o.channels})
                                 .Add("n", int64_t{o.n})
                                 .Add("algorithm", o.algorithm)
                                 .Add("ok", static_cast<int64_t>(all.size()))
                                 .Add("failed", static_cast<int64_t>(failed))
                                 .AddFixed("elapsed_s", elapsed, 3)
                                 .AddFixed("rps", rps, 1)
                                 .AddFixed("p50_ms", p50, 3)
                                 .AddFixed("p90_ms", p90, 3)
                                 .AddFixed("p99_ms", p99, 3)
                                 .AddFixed("max_ms", pmax, 3)
                                 .Finish();
    std::printf("%s\n", line.c_str());
  } else {
    std::printf("server %s  channels %d  n %d  algorithm %s\n", o.server.c_str(),
                o.channels, o.n, o.algorithm.c_str());
    std::printf("ok %zu  failed %llu  elapsed %.3f s  throughput %.1f req/s\n", all.size(),
                static_cast<unsigned long long>(failed), elapsed, rps);
    std::printf("latency ms  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", p50, p90, p99, pmax);
    for (const auto& [k, v] : errors) {
      std::printf("errors %s: %llu\n", k.c_str(), static_cast<unsigned long long>(v));
    }
  }
  return failed == 0 && !all.empty() ? 0 : 1;
}
