// SPDX-License-Identifier: Apache-2.0
#include "api/convert.h"

#include <cstddef>

#include "absl/strings/str_cat.h"
#include "evasion/field_error.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/generated_enum_reflection.h"

namespace evasion::api {

namespace {

// One enum's conversions: each row pairs a proto value with the domain value it stands
// for. A domain value converts to the first row that names it; a proto value to its row,
// and one no row names is refused with the enum's range (its values are 0..MAX, in order).
template <class Proto, class Domain>
struct EnumRow {
  Proto proto;
  Domain domain;
};

template <class Proto, class Domain, std::size_t N>
absl::StatusOr<Domain> FromTable(const EnumRow<Proto, Domain> (&rows)[N], int value,
                                 absl::string_view field) {
  for (const EnumRow<Proto, Domain>& row : rows) {
    if (static_cast<int>(row.proto) == value) return row.domain;
  }
  const google::protobuf::EnumDescriptor* d = google::protobuf::GetEnumDescriptor<Proto>();
  const google::protobuf::EnumValueDescriptor* last = d->value(d->value_count() - 1);
  return InvalidFieldError(
      field, absl::StrCat(field, " must be one of ", d->value(0)->name(), "..", last->name(),
                          " (0..", last->number(), ", got ", value, ")"));
}

template <class Proto, class Domain, std::size_t N>
Proto ToTable(const EnumRow<Proto, Domain> (&rows)[N], Domain domain) {
  for (const EnumRow<Proto, Domain>& row : rows) {
    if (row.domain == domain) return row.proto;
  }
  return Proto{};  // the enum's UNSPECIFIED
}

constexpr EnumRow<v1::Algorithm, Algorithm> kAlgorithms[] = {
    {v1::ALGORITHM_EXACT, Algorithm::kExact},
    {v1::ALGORITHM_SEQ_GREC, Algorithm::kSeqGreC},
    {v1::ALGORITHM_GREEDY, Algorithm::kGreedy},
    {v1::ALGORITHM_RANDOM_SAMPLING, Algorithm::kRandomSampling},
    {v1::ALGORITHM_EXHAUSTIVE, Algorithm::kExhaustive},
    {v1::ALGORITHM_UNSPECIFIED, Algorithm::kExact},
};

constexpr EnumRow<v1::Pursuit, Pursuit> kPursuits[] = {
    {v1::PURSUIT_MANHATTAN, Pursuit::kManhattan},
    {v1::PURSUIT_EUCLIDEAN, Pursuit::kEuclidean},
    {v1::PURSUIT_UNSPECIFIED, Pursuit::kManhattan},
};

constexpr EnumRow<v1::PlanMethod, PlanMethod> kPlanMethods[] = {
    {v1::PLAN_METHOD_UNSPECIFIED, PlanMethod::kAuto},
    {v1::PLAN_METHOD_EXACT, PlanMethod::kExact},
    {v1::PLAN_METHOD_HEURISTIC, PlanMethod::kHeuristic},
};

}  // namespace

absl::StatusOr<Algorithm> AlgorithmFromProto(int value, absl::string_view field) {
  return FromTable(kAlgorithms, value, field);
}

v1::Algorithm AlgorithmToProto(Algorithm algorithm) { return ToTable(kAlgorithms, algorithm); }

absl::StatusOr<Pursuit> PursuitFromProto(int value, absl::string_view field) {
  return FromTable(kPursuits, value, field);
}

v1::Pursuit PursuitToProto(Pursuit pursuit) { return ToTable(kPursuits, pursuit); }

absl::StatusOr<PlanMethod> PlanMethodFromProto(int value, absl::string_view field) {
  return FromTable(kPlanMethods, value, field);
}

v1::PlanMethod PlanMethodToProto(PlanMethod method) { return ToTable(kPlanMethods, method); }

Point FromProto(const v1::Point& point) { return Point{point.x(), point.y()}; }

void ToProto(Point point, v1::Point* out) {
  out->set_x(point.x);
  out->set_y(point.y);
}

std::vector<Point> FromProto(const google::protobuf::RepeatedPtrField<v1::Point>& points) {
  std::vector<Point> out;
  out.reserve(points.size());
  for (const v1::Point& p : points) out.push_back(FromProto(p));
  return out;
}

void ToProto(const Intercept& intercept, v1::Intercept* out) {
  out->set_time(intercept.time);
  out->set_stage_time(intercept.stage_time);
  ToProto(intercept.point, out->mutable_point());
  out->set_speed(intercept.speed);
  out->set_evader_index(static_cast<uint32_t>(intercept.evader));
  out->set_above(intercept.above);
}

void ToProto(absl::Span<const Intercept> intercepts,
             google::protobuf::RepeatedPtrField<v1::Intercept>* out) {
  out->Clear();
  out->Reserve(static_cast<int>(intercepts.size()));
  for (const Intercept& i : intercepts) ToProto(i, out->Add());
}

Scenario ScenarioFromProto(const v1::ComputeStrategyRequest& request) {
  Scenario s;
  s.pursuer = FromProto(request.pursuer());
  s.evaders = FromProto(request.evaders());
  s.u_min = request.u_min();
  s.u_max = request.u_max();
  return s;
}

absl::StatusOr<std::optional<SpeedRange>> SpeedRangeFromProto(
    const v1::InterceptTimeRequest& request) {
  if (request.has_u_min() != request.has_u_max()) {
    const absl::string_view missing = request.has_u_min() ? "u_max" : "u_min";
    return InvalidFieldError(missing, absl::StrCat(missing, " must be set when ",
                                                   request.has_u_min() ? "u_min" : "u_max",
                                                   " is set (set both or neither)"));
  }
  if (!request.has_u_min()) return std::nullopt;
  return SpeedRange{request.u_min(), request.u_max()};
}

}  // namespace evasion::api
