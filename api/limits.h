// SPDX-License-Identifier: Apache-2.0
// The service's policy limits (Limits) and the one wording of going over one
// (CheckLimit): plain values and pure functions; thread-safe. The handlers apply them
// (api/admission.h, api/budget.h); the server fills them from its flags. Implements no
// lemma: policy, not mathematics.
#ifndef EVASION_API_LIMITS_H_
#define EVASION_API_LIMITS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "evasion/strategy.h"

namespace evasion::api {

// Policy limits. Going over one gives ResourceExhausted naming the field and the limit.
struct Limits {
  // Maximum evaders in any request. Default: 100000.
  uint32_t max_evaders = 100'000;
  // EXHAUSTIVE refuses n above this. Default: the core's (StrategyOptions).
  int max_exhaustive_n = StrategyOptions{}.max_exhaustive_n;
  // RANDOM_SAMPLING refuses samples * n above this. Default: the core's (StrategyOptions).
  uint64_t max_sampling_work = StrategyOptions{}.max_sampling_work;
  // UpperBound refuses n above this (include_curve returns n+1 rows). Default: 10^7.
  uint32_t max_bound_n = 10'000'000;
  // CaptureTour refuses more evaders than this. Default: 200000.
  uint32_t max_tour_points = 200'000;
  // ComputeStrategy refuses seq_grec_max_passes above this. Default: 1000.
  uint32_t max_seq_grec_passes = 1000;
  // Every handler refuses, before any work, a request whose response could encode to more
  // than this (api/budget.h). The server sets it to --max-message-bytes, so that every
  // answer fits a standard gRPC client's receive limit. Default: 4 MiB.
  uint64_t max_response_bytes = 4 * 1024 * 1024;
  // Every handler refuses, before any work, a request whose estimated working memory
  // (core, response message and its JSON text) passes this. Default: 256 MiB.
  uint64_t max_call_memory_bytes = 256 * 1024 * 1024;
  // PlanCapture: EXACT refuses more evaders than these with one / several pursuers
  // (docs/plan.md measures the cost). Default: 16 and 12. REQUIRES: 1..24 and 1..20.
  uint32_t max_plan_exact_evaders = 16;
  uint32_t max_plan_exact_evaders_multi = 12;
  // PlanCapture refuses more evaders / pursuers than these. Default: 20000 and 64.
  uint32_t max_plan_evaders = 20'000;
  uint32_t max_plan_pursuers = 64;

  absl::Status Validate() const;
};

// ResourceExhausted "FIELD: VALUE exceeds the limit of LIMIT<context>" carrying `field`
// when value > limit; the one wording of every service limit.
absl::Status CheckLimit(absl::string_view field, uint64_t value, uint64_t limit,
                        absl::string_view context = "");

}  // namespace evasion::api

#endif  // EVASION_API_LIMITS_H_
