// SPDX-License-Identifier: Apache-2.0
#include "api/admission.h"

#include <cstdint>
#include <string>

#include "absl/strings/str_cat.h"
#include "api/budget.h"
#include "evasion/checks.h"

namespace evasion::api {
namespace {

constexpr char kNoInterceptsRemedy[] =
    "set include_intercepts: false, send fewer evaders or raise the limit";
constexpr char kFewerRemedy[] = "send fewer evaders or raise the limit";

template <class Request>
const char* InterceptsRemedy(const Request& request) {
  return WantsIntercepts(request) ? kNoInterceptsRemedy : kFewerRemedy;
}

uint64_t Count(int n) { return static_cast<uint64_t>(n); }

// CheckBudget, with the field's text made only when a limit is passed: admission runs on
// every call, the cheap inline ones included.
template <class Field>
absl::Status Budget(const CallBudget& budget, const Limits& limits, absl::string_view name,
                    Field field, absl::string_view remedy) {
  if (budget.response_bytes <= limits.max_response_bytes &&
      budget.memory_bytes <= limits.max_call_memory_bytes) {
    return absl::OkStatus();
  }
  return CheckBudget(budget, limits, name, field(), remedy);
}

std::string EvadersField(int n) { return absl::StrCat("evaders (", n, ")"); }

// Reads a varint at `*p` (< end); false when the bytes end inside it or it is too long.
bool ReadVarint(const char** p, const char* end, uint64_t* out) {
  uint64_t v = 0;
  for (int shift = 0; shift < 64 && *p < end; shift += 7) {
    const auto byte = static_cast<unsigned char>(*(*p)++);
    v |= uint64_t{byte & 0x7Fu} << shift;
    if (byte < 0x80) {
      *out = v;
      return true;
    }
  }
  return false;
}

// The number of top-level length-delimited fields numbered `field_a` and `field_b` (the
// elements of a repeated message field); false when the bytes are not protobuf wire
// format as proto3 writes it.
bool CountFields(absl::string_view wire, uint64_t field_a, uint64_t field_b, uint64_t* a,
                 uint64_t* b) {
  const char* p = wire.data();
  const char* const end = p + wire.size();
  *a = *b = 0;
  while (p < end) {
    uint64_t tag;
    if (!ReadVarint(&p, end, &tag)) return false;
    uint64_t skip;
    switch (tag & 7) {
      case 0:  // varint
        if (!ReadVarint(&p, end, &skip)) return false;
        continue;
      case 1:  // fixed64
        skip = 8;
        break;
      case 2:  // length-delimited
        if (!ReadVarint(&p, end, &skip)) return false;
        if ((tag >> 3) == field_a) ++*a;
        if ((tag >> 3) == field_b) ++*b;
        break;
      case 5:  // fixed32
        skip = 4;
        break;
      default:  // groups, or no wire type at all
        return false;
    }
    if (skip > static_cast<uint64_t>(end - p)) return false;
    p += skip;
  }
  return true;
}

// The evader count (and pursuer count where `pursuers_field` is not 0) of `wire`, or
// nothing when it is not valid wire format.
struct Counts {
  bool valid = false;
  uint64_t evaders = 0;
  uint64_t pursuers = 0;
};
Counts CountOf(absl::string_view wire, uint64_t evaders_field, uint64_t pursuers_field = 0) {
  Counts c;
  c.valid = CountFields(wire, evaders_field, pursuers_field, &c.evaders, &c.pursuers);
  return c;
}

// CheckLimit on the evaders of `wire`, a Request's bytes; OK when they are not wire format.
template <class Request>
absl::Status AdmitWireEvaders(absl::string_view wire, uint64_t limit, absl::string_view context) {
  const Counts c = CountOf(wire, Request::kEvadersFieldNumber);
  if (!c.valid) return absl::OkStatus();
  return CheckLimit("evaders", c.evaders, limit, context);
}

}  // namespace

template <>
absl::Status AdmitWire<v1::ComputeStrategyRequest>(absl::string_view wire, const Limits& limits) {
  return AdmitWireEvaders<v1::ComputeStrategyRequest>(wire, limits.max_evaders, " per request");
}

template <>
absl::Status AdmitWire<v1::InterceptTimeRequest>(absl::string_view wire, const Limits& limits) {
  return AdmitWireEvaders<v1::InterceptTimeRequest>(wire, limits.max_evaders, " per request");
}

template <>
absl::Status AdmitWire<v1::UpperBoundRequest>(absl::string_view, const Limits&) {
  return absl::OkStatus();  // no repeated field: the request is a few bytes whatever n is
}

template <>
absl::Status AdmitWire<v1::CaptureTourRequest>(absl::string_view wire, const Limits& limits) {
  return AdmitWireEvaders<v1::CaptureTourRequest>(wire, limits.max_tour_points, " for CaptureTour");
}

template <>
absl::Status AdmitWire<v1::PlanCaptureRequest>(absl::string_view wire, const Limits& limits) {
  const Counts c = CountOf(wire, v1::PlanCaptureRequest::kEvadersFieldNumber,
                           v1::PlanCaptureRequest::kPursuersFieldNumber);
  if (!c.valid) return absl::OkStatus();
  if (absl::Status s =
          CheckLimit("evaders", c.evaders, limits.max_plan_evaders, " for PlanCapture");
      !s.ok()) {
    return s;
  }
  return CheckLimit("pursuers", c.pursuers, limits.max_plan_pursuers, " for PlanCapture");
}

absl::Status Admit(const v1::ComputeStrategyRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  EVASION_RETURN_IF_ERROR(CheckLimit("evaders", Count(n), limits.max_evaders, " per request"));
  if (absl::Status s = Budget(
          BudgetOf(request), limits, "evaders", [n] { return EvadersField(n); },
          InterceptsRemedy(request));
      !s.ok()) {
    return s;
  }
  return CheckLimit("seq_grec_max_passes", request.seq_grec_max_passes(),
                    limits.max_seq_grec_passes);
}

absl::Status Admit(const v1::InterceptTimeRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  EVASION_RETURN_IF_ERROR(CheckLimit("evaders", Count(n), limits.max_evaders, " per request"));
  return Budget(
      BudgetOf(request), limits, "evaders", [n] { return EvadersField(n); },
      InterceptsRemedy(request));
}

absl::Status Admit(const v1::UpperBoundRequest& request, const Limits& limits) {
  EVASION_RETURN_IF_ERROR(CheckLimit("n", request.n(), limits.max_bound_n, " for UpperBound"));
  if (request.curve_points() == 1 || (request.curve_points() != 0 && !request.include_curve())) {
    return absl::OkStatus();  // InvalidArgument in the handler
  }
  const uint64_t rows = CurveRows(request);
  auto field = [&] {
    return request.curve_points() == 0 ? absl::StrCat("include_curve (n + 1 = ", rows, " rows)")
                                       : absl::StrCat("curve_points (", rows, " rows)");
  };
  return Budget(BudgetOf(request), limits,
                request.curve_points() == 0 ? "include_curve" : "curve_points", field,
                "set curve_points to sample fewer rows");
}

absl::Status Admit(const v1::CaptureTourRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  EVASION_RETURN_IF_ERROR(
      CheckLimit("evaders", Count(n), limits.max_tour_points, " for CaptureTour"));
  return Budget(
      BudgetOf(request), limits, "evaders", [n] { return EvadersField(n); },
      InterceptsRemedy(request));
}

absl::Status Admit(const v1::PlanCaptureRequest& request, const Limits& limits) {
  const int n = request.evaders_size();
  EVASION_RETURN_IF_ERROR(
      CheckLimit("evaders", Count(n), limits.max_plan_evaders, " for PlanCapture"));
  EVASION_RETURN_IF_ERROR(CheckLimit("pursuers", Count(request.pursuers_size()),
                                     limits.max_plan_pursuers, " for PlanCapture"));
  return Budget(
      BudgetOf(request), limits, "evaders", [n] { return EvadersField(n); },
      "split the evaders across several calls");
}

}  // namespace evasion::api
