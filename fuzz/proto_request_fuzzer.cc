// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: binary protobuf request (what gRPC hands the service) -> parsing ->
// validation -> the core, for every request type. The first byte picks the type as in
// json_request_fuzzer.cc; the rest is the encoded message.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  evasion::fuzz::RunOne(data[0], [&](google::protobuf::Message* m) {
    return m->ParseFromArray(data + 1, static_cast<int>(size - 1));
  });
  return 0;
}
