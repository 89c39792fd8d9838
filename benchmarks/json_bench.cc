// SPDX-License-Identifier: Apache-2.0
// Google Benchmark of the request boundary's JSON reader: api::ParseJson (strict, one
// pass over the text) against protobuf's own lenient JsonStringToMessage on the same
// InterceptTime bodies, n = 10 and 100 evaders. Ratios within one run are printed last.
#include <cstdint>
#include <string>

#include "api/json.h"
#include "benchmark/benchmark.h"
#include "benchmarks/ratio_reporter.h"
#include "benchmarks/scenarios.h"
#include "evasion/v1/evasion.pb.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::bench {
namespace {

// The body a client sends: pursuer, n evaders, one speed each, pursuit and speed range,
// as printed by ToJson (so every double has up to 17 significant digits).
std::string InterceptTimeBody(int64_t n) {
  const Scenario s = RandomScenario(static_cast<std::size_t>(n), 42);
  const std::vector<double> speeds = RandomExtremeSpeeds(s, 43);
  v1::InterceptTimeRequest r;
  r.mutable_pursuer()->set_x(s.pursuer.x);
  r.mutable_pursuer()->set_y(s.pursuer.y);
  for (std::size_t i = 0; i < s.evaders.size(); ++i) {
    v1::Point* p = r.add_evaders();
    p->set_x(s.evaders[i].x);
    p->set_y(s.evaders[i].y);
    r.add_speeds(speeds[i]);
  }
  r.set_pursuit(v1::PURSUIT_EUCLIDEAN);
  r.set_u_min(s.u_min);
  r.set_u_max(s.u_max);
  return api::ToJson(r);
}

void BM_Parse_ParseJson(benchmark::State& state) {
  const std::string body = InterceptTimeBody(state.range(0));
  v1::InterceptTimeRequest r;
  for (auto _ : state) {
    if (!api::ParseJson(body, &r).ok()) state.SkipWithError("ParseJson failed");
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * body.size()));
}

// protobuf's parser alone: the second of the two passes the reader used to make.
void BM_Parse_Protobuf(benchmark::State& state) {
  const std::string body = InterceptTimeBody(state.range(0));
  v1::InterceptTimeRequest r;
  google::protobuf::util::JsonParseOptions options;
  for (auto _ : state) {
    r.Clear();
    if (!google::protobuf::util::JsonStringToMessage(body, &r, options).ok()) {
      state.SkipWithError("JsonStringToMessage failed");
    }
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * body.size()));
}

BENCHMARK(BM_Parse_ParseJson)->Arg(10)->Arg(100);
BENCHMARK(BM_Parse_Protobuf)->Arg(10)->Arg(100);

}  // namespace
}  // namespace evasion::bench

int main(int argc, char** argv) {
  return evasion::bench::RunWithRatios(argc, argv, "BM_Parse_Protobuf");
}
