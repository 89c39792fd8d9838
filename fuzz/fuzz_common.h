// SPDX-License-Identifier: Apache-2.0
// Shared by the libFuzzer targets (fuzz/*_fuzzer.cc): small service limits and a time
// budget per input, so that one execution stays in milliseconds while still reaching every
// branch of validation and of the core, and the one call into the api handlers for each
// request type. Not thread-safe (one fuzzing thread); no mathematics.
#ifndef EVASION_FUZZ_FUZZ_COMMON_H_
#define EVASION_FUZZ_FUZZ_COMMON_H_

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "api/handlers.h"
#include "api/json.h"
#include "api/wire.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::fuzz {

inline api::Limits SmallLimits() {
  api::Limits l;
  l.max_evaders = 256;
  l.max_exhaustive_n = 12;
  l.max_sampling_work = 200'000;
  l.max_bound_n = 1'000'000;
  l.max_tour_points = 256;
  l.max_seq_grec_passes = 8;
  l.max_response_bytes = 64 * 1024;
  l.max_call_memory_bytes = 16 * 1024 * 1024;
  l.max_plan_exact_evaders = 8;
  l.max_plan_exact_evaders_multi = 6;
  l.max_plan_evaders = 256;
  l.max_plan_pursuers = 8;
  return l;
}

// Stops any computation 100 ms after it starts.
inline Interrupt Budget() {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  return [end]() -> absl::Status {
    if (std::chrono::steady_clock::now() > end) {
      return absl::DeadlineExceededError("fuzz budget of 100 ms exceeded");
    }
    return absl::OkStatus();
  };
}

// A handler's answer must be an error with a message, or a response that prints as JSON
// and parses back into the same type (so every field that left is representable).
template <class Response>
void CheckAnswer(const absl::StatusOr<Response>& answer) {
  if (!answer.ok()) {
    if (answer.status().message().empty()) std::abort();
    if (answer.status().code() == absl::StatusCode::kInternal) std::abort();
    return;
  }
  const std::string json = api::ToJson(*answer);
  Response back;
  if (!api::ParseJson(json, &back).ok()) std::abort();
}

// The gRPC server's encoding of an InterceptTime answer (api/wire.h) must be exactly the
// bytes protobuf gives for the same answer as a message.
inline void CheckWire(const api::InterceptTimeResult& result) {
  std::string bytes(api::WireSize(result), '\0');
  uint8_t* begin = reinterpret_cast<uint8_t*>(bytes.data());
  if (api::WriteWire(result, begin) != begin + bytes.size()) std::abort();
  v1::InterceptTimeResponse message;
  api::ToProto(result, &message);
  if (bytes != message.SerializeAsString()) std::abort();
}

// Parses a `Request` with `parse` and checks `handler`'s answer to it.
template <class Request, class Parse, class Response>
void ParseAndCheck(Parse& parse, const api::Limits& limits,
                   absl::StatusOr<Response> (*handler)(const Request&, const api::Limits&,
                                                       const Interrupt&, api::Admission)) {
  Request r;
  if (parse(&r)) CheckAnswer(handler(r, limits, Budget(), api::Admission::kCheck));
}

// Runs request type `(selector - '0') % 5` ('0' ComputeStrategy, '1' InterceptTime,
// '2' UpperBound, '3' CaptureTour, '4' PlanCapture) on the bytes `parse` reads.
template <class Parse>
void RunOne(uint8_t selector, Parse parse) {
  const api::Limits limits = SmallLimits();
  switch (static_cast<uint8_t>(selector - '0') % 5) {
    case 0:
      return ParseAndCheck(parse, limits, &api::ComputeStrategy);
    case 1: {
      v1::InterceptTimeRequest r;
      if (!parse(&r)) break;
      CheckAnswer(api::InterceptTime(r, limits, Budget()));
      api::InterceptTimeResult result;
      if (api::InterceptTime(r, limits, Budget(), &result).ok()) CheckWire(result);
      break;
    }
    case 2:
      return ParseAndCheck(parse, limits, &api::UpperBound);
    case 3:
      return ParseAndCheck(parse, limits, &api::CaptureTour);
    default:
      return ParseAndCheck(parse, limits, &api::PlanCapture);
  }
}

}  // namespace evasion::fuzz

#endif  // EVASION_FUZZ_FUZZ_COMMON_H_
