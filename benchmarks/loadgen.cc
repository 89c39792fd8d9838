// SPDX-License-Identifier: Apache-2.0
// evasion-loadgen: closed-loop load generator for evasion-server, one tool for the things
// the service edge is measured by: gRPC calls (--mode grpc: ComputeStrategy or
// InterceptTime), the same calls as HTTP/1.1 keep-alive POSTs (--mode http), the
// ComputeStrategyBatch stream (--mode stream: one stream per connection carrying every
// request, latency from an item's write to its answer), and the server's own
// grpc.health.v1 Check (--mode health, the yardstick). --channels connections, each with
// --in-flight threads sending seeded random requests (or, in stream mode, one writer and
// one reader), until --requests are done or --duration passes; then it prints throughput
// and p50/p90/p99 latency. Targets loopback only. Threads share only atomics and their own
// latency vectors, merged after join.
#include <arpa/inet.h>
#include <google/protobuf/util/json_util.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <future>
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
  int in_flight = 1;  // threads (calls in flight) per connection; stream mode: 1
  int cork = 16;      // stream mode: messages per flush (buffer_hint on the others)
  uint64_t requests = 2000;
  double duration_s = 10.0;
  int n = 32;
  std::string algorithm = "EXACT";
  double deadline_s = 5.0;
  uint64_t seed = 1;
  int distinct = 64;
  bool json = false;
  std::string mode = "grpc";      // grpc, http, health
  std::string call = "strategy";  // strategy (ComputeStrategy) or intercept (InterceptTime)
};

// One HTTP/1.1 connection kept alive across calls (blocking socket, TCP_NODELAY).
class HttpConnection {
 public:
  HttpConnection(int port, double timeout_s) : port_(port), timeout_s_(timeout_s) {}
  ~HttpConnection() { Close(); }

  // POSTs `body` to `path`; returns the HTTP status (0 on a transport error) and the body.
  int Post(const std::string& path, const std::string& body, std::string* reply) {
    if (fd_ < 0 && !Connect()) return 0;
    const std::string req = "POST " + path +
                            " HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                            "Content-Type: application/json\r\nContent-Length: " +
                            std::to_string(body.size()) + "\r\n\r\n" + body;
    if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) {
      Close();
      return 0;
    }
    // Read the header, then Content-Length bytes of body.
    std::size_t header_end;
    while ((header_end = in_.find("\r\n\r\n")) == std::string::npos) {
      if (!Fill()) return 0;
    }
    const int status = std::atoi(in_.c_str() + 9);
    const std::size_t cl = in_.find("Content-Length: ");
    if (cl == std::string::npos || cl > header_end) {
      Close();
      return 0;
    }
    const std::size_t length = std::strtoul(in_.c_str() + cl + 16, nullptr, 10);
    while (in_.size() < header_end + 4 + length) {
      if (!Fill()) return 0;
    }
    reply->assign(in_, header_end + 4, length);
    const bool close = in_.substr(0, header_end).find("Connection: close") != std::string::npos;
    in_.erase(0, header_end + 4 + length);
    if (close) Close();
    return status;
  }

 private:
  bool Connect() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return false;
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    timeval tv{static_cast<time_t>(timeout_s_),
               static_cast<suseconds_t>((timeout_s_ - static_cast<time_t>(timeout_s_)) * 1e6)};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port_));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
      Close();
      return false;
    }
    ++connects_;
    return true;
  }
  bool Fill() {
    char buf[65536];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
    if (n <= 0) {
      Close();
      return false;
    }
    in_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    in_.clear();
  }

  const int port_;
  const double timeout_s_;
  int fd_ = -1;
  std::string in_;

 public:
  int connects_ = 0;
};

// grpc.health.v1.Health/Check for the whole server ("") through a generic stub (Debian
// ships no C++ health stubs): request and response are one-field messages.
grpc::Status HealthCheck(grpc::GenericStub* stub, double deadline_s, bool* serving) {
  static const std::string kRequest;  // HealthCheckRequest{service: ""} encodes as no bytes
  grpc::Slice slice(kRequest);
  grpc::ByteBuffer in(&slice, 1), out;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::duration_cast<std::chrono::system_clock::duration>(
                       std::chrono::duration<double>(deadline_s)));
  std::promise<grpc::Status> done;
  stub->UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(), &in, &out,
                  [&done](grpc::Status s) { done.set_value(s); });
  const grpc::Status s = done.get_future().get();
  std::vector<grpc::Slice> slices;
  std::string bytes;
  if (s.ok() && out.Dump(&slices).ok()) {
    for (const auto& sl : slices)
      bytes.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
  }
  *serving = bytes == std::string("\x08\x01", 2);
  return s;
}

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

// The command line into `o`; returns an exit status when the program should stop (help,
// bad flags), or -1 to go on.
int ParseOptions(int argc, char** argv, Options* o) {
  CLI::App app{"evasion-loadgen: gRPC load against evasion-server on loopback"};
  app.add_option("--server", o->server, "127.0.0.1:PORT (loopback only)")->capture_default_str();
  app.add_option("--channels", o->channels, "concurrent connections")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--in-flight", o->in_flight,
                 "calls in flight per connection, one thread each (grpc, health, http modes)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--cork", o->cork,
                 "stream mode: messages per flush (gRPC buffer_hint on the others; 1 = flush "
                 "every message)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--requests", o->requests, "stop after this many requests in total")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100'000'000}))
      ->capture_default_str();
  app.add_option("--duration", o->duration_s, "stop after this many seconds")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--n", o->n, "evaders per request")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--algorithm", o->algorithm,
                 "EXACT, SEQ_GREC, GREEDY, RANDOM_SAMPLING, EXHAUSTIVE")
      ->capture_default_str();
  app.add_option("--deadline", o->deadline_s,
                 "per-call deadline in seconds (stream mode: added to --duration for the "
                 "stream's)")
      ->check(CLI::Range(0.001, 600.0))
      ->capture_default_str();
  app.add_option("--seed", o->seed, "seed of the request scenarios")->capture_default_str();
  app.add_option("--distinct", o->distinct, "distinct scenarios, cycled")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_flag("--json", o->json, "print one JSON object instead of text");
  app.add_option("--mode", o->mode,
                 "grpc (the call over gRPC), http (the call as HTTP/1.1 keep-alive POSTs; "
                 "--server is then the HTTP port), stream (ComputeStrategyBatch, one stream "
                 "per connection) or health (grpc.health.v1 Check)")
      ->check(CLI::IsMember({"grpc", "http", "stream", "health"}))
      ->capture_default_str();
  app.add_option("--call", o->call,
                 "strategy (ComputeStrategy, --algorithm) or intercept (InterceptTime at "
                 "speed u_min for every evader)")
      ->check(CLI::IsMember({"strategy", "intercept"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (const std::string why = CheckLoopback(o->server); !why.empty()) {
    std::fprintf(stderr, "evasion-loadgen: %s\n", why.c_str());
    return 2;
  }
  if (o->mode == "stream" && o->call != "strategy") {
    std::fprintf(stderr, "evasion-loadgen: --mode stream needs --call strategy\n");
    return 2;
  }
  return -1;
}

// The requests, cycled: as messages, as InterceptTime requests, and as HTTP bodies.
struct Workload {
  std::vector<evasion::v1::ComputeStrategyRequest> pool;
  std::vector<evasion::v1::InterceptTimeRequest> intercepts;
  std::vector<std::string> bodies;  // HTTP mode: the same requests as proto3 JSON
};

Workload MakeWorkload(const Options& o, evasion::v1::Algorithm algorithm) {
  Workload w;
  for (int i = 0; i < o.distinct; ++i) w.pool.push_back(MakeRequest(o.n, algorithm, o.seed + i));
  for (const auto& r : w.pool) {
    evasion::v1::InterceptTimeRequest it;
    *it.mutable_pursuer() = r.pursuer();
    *it.mutable_evaders() = r.evaders();
    for (int i = 0; i < r.evaders_size(); ++i) it.add_speeds(r.u_min());
    w.intercepts.push_back(it);
    std::string json;
    google::protobuf::util::JsonPrintOptions print;
    print.preserve_proto_field_names = true;
    if (o.call == "intercept") {
      (void)google::protobuf::util::MessageToJsonString(it, &json, print);
    } else {
      (void)google::protobuf::util::MessageToJsonString(r, &json, print);
    }
    w.bodies.push_back(std::move(json));
  }
  return w;
}

// One connection per channel: a local subchannel pool stops gRPC from sharing one.
struct Connections {
  std::vector<std::unique_ptr<evasion::v1::EvasionService::Stub>> stubs;
  std::vector<std::unique_ptr<grpc::GenericStub>> generic;
  std::vector<std::unique_ptr<HttpConnection>> http;  // one per thread (HTTP/1.1)
};

// False (with the reason on stderr) when a gRPC channel does not connect within 5 s.
bool Connect(const Options& o, Connections* c) {
  const int port = std::stoi(o.server.substr(o.server.rfind(':') + 1));
  for (int t = 0; t < o.channels * o.in_flight && o.mode == "http"; ++t) {
    c->http.push_back(std::make_unique<HttpConnection>(port, o.deadline_s));
  }
  for (int i = 0; i < o.channels && o.mode != "http"; ++i) {
    grpc::ChannelArguments args;
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    args.SetMaxReceiveMessageSize(64 << 20);
    auto channel = grpc::CreateCustomChannel(o.server, grpc::InsecureChannelCredentials(), args);
    if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
      std::fprintf(stderr, "evasion-loadgen: cannot connect to %s within 5 s\n", o.server.c_str());
      return false;
    }
    c->stubs.push_back(evasion::v1::EvasionService::NewStub(channel));
    c->generic.push_back(std::make_unique<grpc::GenericStub>(channel));
  }
  return true;
}

std::chrono::system_clock::time_point DeadlineIn(double seconds) {
  // gRPC deadlines take system_clock time points.
  return std::chrono::system_clock::now() +
         std::chrono::duration_cast<std::chrono::system_clock::duration>(
             std::chrono::duration<double>(seconds));
}

// What the threads share: the request counter and the stop time.
struct Run {
  const Options& o;
  const Workload& w;
  Connections& c;
  std::atomic<uint64_t> issued{0};
  Clock::time_point stop_at;
};

// One call of the grpc, http or health mode; returns "" for a good answer, else a label.
std::string OneCall(Run& run, int thread, int channel, std::size_t which) {
  const Options& o = run.o;
  const auto& req = run.w.pool[which];
  if (o.mode == "http") {
    std::string reply;
    const std::string path = o.call == "intercept" ? "/v1/intercept-time" : "/v1/strategy";
    const int status = run.c.http[thread]->Post(path, run.w.bodies[which], &reply);
    if (status != 200) return "http_status_" + std::to_string(status);
    if (reply.find("\"total_time\"") == std::string::npos) return "bad_response";
    return "";
  }
  if (o.mode == "health") {
    bool serving = false;
    const grpc::Status st = HealthCheck(run.c.generic[channel].get(), o.deadline_s, &serving);
    if (!st.ok()) return "grpc_code_" + std::to_string(static_cast<int>(st.error_code()));
    return serving ? "" : "not_serving";
  }
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(o.deadline_s));
  grpc::Status st;
  int speeds = 0;
  double total = 0.0;
  if (o.call == "intercept") {
    evasion::v1::InterceptTimeResponse resp;
    st = run.c.stubs[channel]->InterceptTime(&ctx, run.w.intercepts[which], &resp);
    speeds = req.evaders_size();
    total = resp.total_time();
  } else {
    evasion::v1::ComputeStrategyResponse resp;
    st = run.c.stubs[channel]->ComputeStrategy(&ctx, req, &resp);
    speeds = resp.speeds_size();
    total = resp.total_time();
  }
  if (!st.ok()) return "grpc_code_" + std::to_string(static_cast<int>(st.error_code()));
  if (speeds != req.evaders_size() || !(total > 0.0)) return "bad_response";
  return "";
}

// Closed loop of one thread: one call at a time until the count or the time is up.
void CallLoop(Run& run, int thread, std::vector<double>* latencies,
              std::map<std::string, uint64_t>* errors) {
  const int channel = thread % run.o.channels;
  while (Clock::now() < run.stop_at) {
    const uint64_t k = run.issued.fetch_add(1);
    if (k >= run.o.requests) break;
    const auto t0 = Clock::now();
    const std::string failure = OneCall(run, thread, channel, k % run.w.pool.size());
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (failure.empty()) {
      latencies->push_back(ms);
    } else {
      ++(*errors)[failure];
    }
  }
}

// Stream mode on one connection: one ComputeStrategyBatch stream, a writer thread sending
// requests (gRPC's flow control holds it back) and this thread reading the items, which
// come in order, so each one's write time is the oldest one left.
void StreamLoop(Run& run, int channel, std::vector<double>* latencies,
                std::map<std::string, uint64_t>* errors) {
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(run.o.duration_s + run.o.deadline_s));
  auto stream = run.c.stubs[channel]->ComputeStrategyBatch(&ctx);
  std::mutex mu;
  std::deque<std::pair<Clock::time_point, std::size_t>> sent;  // write time, which
  std::thread writer([&] {
    while (Clock::now() < run.stop_at) {
      const uint64_t k = run.issued.fetch_add(1);
      if (k >= run.o.requests) break;
      const std::size_t which = k % run.w.pool.size();
      {
        std::lock_guard<std::mutex> lock(mu);
        sent.emplace_back(Clock::now(), which);
      }
      // Corked: gRPC sends --cork messages per flush (WritesDone flushes the rest).
      grpc::WriteOptions options;
      if (k % static_cast<uint64_t>(run.o.cork) != static_cast<uint64_t>(run.o.cork - 1)) {
        options.set_buffer_hint();
      }
      if (!stream->Write(run.w.pool[which], options)) break;
    }
    stream->WritesDone();
  });
  evasion::v1::ComputeStrategyBatchItem item;
  while (stream->Read(&item)) {
    std::pair<Clock::time_point, std::size_t> front;
    {
      std::lock_guard<std::mutex> lock(mu);
      front = sent.front();
      sent.pop_front();
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - front.first).count();
    if (item.has_error()) {
      ++(*errors)["item_code_" + std::to_string(item.error().code())];
    } else if (item.result().speeds_size() != run.w.pool[front.second].evaders_size() ||
               !(item.result().total_time() > 0.0)) {
      ++(*errors)["bad_response"];
    } else {
      latencies->push_back(ms);
    }
  }
  writer.join();
  const grpc::Status st = stream->Finish();
  if (!st.ok()) ++(*errors)["stream_code_" + std::to_string(static_cast<int>(st.error_code()))];
}

struct Results {
  std::vector<double> sorted_ms;  // latencies of the good answers
  std::map<std::string, uint64_t> errors;
  uint64_t failed = 0;
  double elapsed_s = 0.0;
};

Results RunLoad(const Options& o, const Workload& w, Connections& c) {
  const auto start = Clock::now();
  Run run{o,
          w,
          c,
          {0},
          start + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(o.duration_s))};
  const bool stream = o.mode == "stream";
  const int threads = stream ? o.channels : o.channels * o.in_flight;
  std::vector<std::vector<double>> latencies(threads);
  std::vector<std::map<std::string, uint64_t>> errors(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      if (stream) {
        StreamLoop(run, t, &latencies[t], &errors[t]);
      } else {
        CallLoop(run, t, &latencies[t], &errors[t]);
      }
    });
  }
  for (auto& t : pool) t.join();
  Results r;
  r.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  for (const auto& v : latencies) r.sorted_ms.insert(r.sorted_ms.end(), v.begin(), v.end());
  std::sort(r.sorted_ms.begin(), r.sorted_ms.end());
  for (const auto& m : errors) {
    for (const auto& [k, v] : m) {
      r.errors[k] += v;
      r.failed += v;
    }
  }
  return r;
}

void Report(const Options& o, const Results& r) {
  const std::vector<double>& all = r.sorted_ms;
  const double rps = static_cast<double>(all.size()) / r.elapsed_s;
  const double p50 = Percentile(all, 50), p90 = Percentile(all, 90), p99 = Percentile(all, 99);
  const double pmax = all.empty() ? 0.0 : all.back();
  if (o.json) {
    const std::string line = evasion::api::JsonObject(evasion::api::JsonObject::Style::kCompact)
                                 .Add("server", o.server)
                                 .Add("mode", o.mode)
                                 .Add("call", o.call)
                                 .Add("channels", int64_t{o.channels})
                                 .Add("in_flight", int64_t{o.in_flight})
                                 .Add("n", int64_t{o.n})
                                 .Add("algorithm", o.algorithm)
                                 .Add("ok", static_cast<int64_t>(all.size()))
                                 .Add("failed", static_cast<int64_t>(r.failed))
                                 .AddFixed("elapsed_s", r.elapsed_s, 3)
                                 .AddFixed("rps", rps, 1)
                                 .AddFixed("p50_ms", p50, 3)
                                 .AddFixed("p90_ms", p90, 3)
                                 .AddFixed("p99_ms", p99, 3)
                                 .AddFixed("max_ms", pmax, 3)
                                 .Finish();
    std::printf("%s\n", line.c_str());
    return;
  }
  std::printf("server %s  mode %s  call %s  channels %d  in-flight %d  n %d  algorithm %s\n",
              o.server.c_str(), o.mode.c_str(), o.call.c_str(), o.channels, o.in_flight, o.n,
              o.algorithm.c_str());
  std::printf("ok %zu  failed %llu  elapsed %.3f s  throughput %.1f req/s\n", all.size(),
              static_cast<unsigned long long>(r.failed), r.elapsed_s, rps);
  std::printf("latency ms  p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", p50, p90, p99, pmax);
  for (const auto& [k, v] : r.errors) {
    std::printf("errors %s: %llu\n", k.c_str(), static_cast<unsigned long long>(v));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int exit_status = ParseOptions(argc, argv, &o); exit_status >= 0) return exit_status;
  evasion::v1::Algorithm algorithm;
  if (!evasion::v1::Algorithm_Parse("ALGORITHM_" + o.algorithm, &algorithm)) {
    std::fprintf(stderr,
                 "evasion-loadgen: --algorithm must be one of EXACT, SEQ_GREC, "
                 "GREEDY, RANDOM_SAMPLING, EXHAUSTIVE (got '%s')\n",
                 o.algorithm.c_str());
    return 2;
  }
  const Workload workload = MakeWorkload(o, algorithm);
  Connections connections;
  if (!Connect(o, &connections)) return 1;
  const Results results = RunLoad(o, workload, connections);
  Report(o, results);
  return results.failed == 0 && !results.sorted_ms.empty() ? 0 : 1;
}
