// SPDX-License-Identifier: Apache-2.0
#include "api/limits.h"

#include "absl/strings/str_cat.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"

namespace evasion::api {

absl::Status CheckLimit(absl::string_view field, uint64_t value, uint64_t limit,
                        absl::string_view context) {
  if (value <= limit) return absl::OkStatus();
  return FieldError(absl::StatusCode::kResourceExhausted, field,
                    absl::StrCat(field, ": ", value, " exceeds the limit of ", limit, context));
}

absl::Status Limits::Validate() const {
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_evaders", max_evaders, 1));
  StrategyOptions options;
  options.max_exhaustive_n = max_exhaustive_n;
  EVASION_RETURN_IF_ERROR(options.Validate());
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_sampling_work", max_sampling_work, 1));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_bound_n", max_bound_n, 2));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_tour_points", max_tour_points, 1));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_seq_grec_passes", max_seq_grec_passes, 1));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_response_bytes", max_response_bytes, 1024));
  EVASION_RETURN_IF_ERROR(
      RequireAtLeast("max_call_memory_bytes", max_call_memory_bytes, uint64_t{1} << 20, "1 MiB"));
  EVASION_RETURN_IF_ERROR(
      RequireInRange("max_plan_exact_evaders", max_plan_exact_evaders, 1u, 24u));
  EVASION_RETURN_IF_ERROR(
      RequireInRange("max_plan_exact_evaders_multi", max_plan_exact_evaders_multi, 1u, 20u));
  EVASION_RETURN_IF_ERROR(RequireAtLeast("max_plan_evaders", max_plan_evaders, 1));
  return RequireAtLeast("max_plan_pursuers", max_plan_pursuers, 1);
}

}  // namespace evasion::api
