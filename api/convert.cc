// SPDX-License-Identifier: Apache-2.0
#include "api/convert.h"

#include "absl/strings/str_cat.h"
#include "evasion/field_error.h"

namespace evasion::api {

absl::StatusOr<Algorithm> AlgorithmFromProto(int value, absl::string_view field) {
  switch (value) {
    case v1::ALGORITHM_UNSPECIFIED:
    case v1::ALGORITHM_EXACT:
      return Algorithm::kExact;
    case v1::ALGORITHM_SEQ_GREC:
      return Algorithm::kSeqGreC;
    case v1::ALGORITHM_GREEDY:
      return Algorithm::kGreedy;
    case v1::ALGORITHM_RANDOM_SAMPLING:
      return Algorithm::kRandomSampling;
    case v1::ALGORITHM_EXHAUSTIVE:
      return Algorithm::kExhaustive;
  }
  return InvalidFieldError(
      field, absl::StrCat(field, " must be one of ALGORITHM_UNSPECIFIED..ALGORITHM_EXHAUSTIVE (0..",
                          static_cast<int>(v1::Algorithm_MAX), ", got ", value, ")"));
}

v1::Algorithm AlgorithmToProto(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kExact:
      return v1::ALGORITHM_EXACT;
    case Algorithm::kSeqGreC:
      return v1::ALGORITHM_SEQ_GREC;
    case Algorithm::kGreedy:
      return v1::ALGORITHM_GREEDY;
    case Algorithm::kRandomSampling:
      return v1::ALGORITHM_RANDOM_SAMPLING;
    case Algorithm::kExhaustive:
      return v1::ALGORITHM_EXHAUSTIVE;
  }
  return v1::ALGORITHM_UNSPECIFIED;
}

absl::StatusOr<Pursuit> PursuitFromProto(int value, absl::string_view field) {
  switch (value) {
    case v1::PURSUIT_UNSPECIFIED:
    case v1::PURSUIT_MANHATTAN:
      return Pursuit::kManhattan;
    case v1::PURSUIT_EUCLIDEAN:
      return Pursuit::kEuclidean;
  }
  return InvalidFieldError(
      field, absl::StrCat(field, " must be one of PURSUIT_UNSPECIFIED..PURSUIT_EUCLIDEAN (0..",
                          static_cast<int>(v1::Pursuit_MAX), ", got ", value, ")"));
}

v1::Pursuit PursuitToProto(Pursuit pursuit) {
  switch (pursuit) {
    case Pursuit::kManhattan:
      return v1::PURSUIT_MANHATTAN;
    case Pursuit::kEuclidean:
      return v1::PURSUIT_EUCLIDEAN;
  }
  return v1::PURSUIT_UNSPECIFIED;
}

absl::StatusOr<PlanMethod> PlanMethodFromProto(int value, absl::string_view field) {
  switch (value) {
    case v1::PLAN_METHOD_UNSPECIFIED:
      return PlanMethod::kAuto;
    case v1::PLAN_METHOD_EXACT:
      return PlanMethod::kExact;
    case v1::PLAN_METHOD_HEURISTIC:
      return PlanMethod::kHeuristic;
    default:
      return InvalidFieldError(
          field, absl::StrCat(field, " must be one of PLAN_METHOD_UNSPECIFIED..",
                              "PLAN_METHOD_HEURISTIC (0..", static_cast<int>(v1::PlanMethod_MAX),
                              ", got ", value, ")"));
  }
}

v1::PlanMethod PlanMethodToProto(PlanMethod m) {
  switch (m) {
    case PlanMethod::kExact:
      return v1::PLAN_METHOD_EXACT;
    case PlanMethod::kHeuristic:
      return v1::PLAN_METHOD_HEURISTIC;
    case PlanMethod::kAuto:
      break;
  }
  return v1::PLAN_METHOD_UNSPECIFIED;
}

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
