// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: proto3 JSON request text -> strict parsing -> validation -> the core,
// for every request type. The first byte picks the type ('0' ComputeStrategy,
// '1' InterceptTime, '2' UpperBound, '3' CaptureTour, '4' PlanCapture); the rest is the JSON body.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view json(reinterpret_cast<const char*>(data + 1), size - 1);
  evasion::fuzz::RunOne(
      data[0], [&](google::protobuf::Message* m) { return evasion::api::ParseJson(json, m).ok(); });
  return 0;
}
