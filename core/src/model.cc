// SPDX-License-Identifier: Apache-2.0
#include "evasion/model.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "evasion/checks.h"
#include "evasion/field_error.h"
#include "internal/enum_names.h"

namespace evasion {

absl::Status ValidatePoint(Point p, absl::string_view field) {
  // The field names are built only for an error: this runs once per evader per call.
  if (std::isfinite(p.x) && std::isfinite(p.y)) return absl::OkStatus();
  EVASION_RETURN_IF_ERROR(RequireFinite(absl::StrCat(field, ".x"), p.x));
  return RequireFinite(absl::StrCat(field, ".y"), p.y);
}

absl::Status ValidatePoints(absl::Span<const Point> points, absl::string_view field) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (std::isfinite(points[i].x) && std::isfinite(points[i].y)) continue;
    return ValidatePoint(points[i], absl::StrCat(field, "[", i, "]"));
  }
  return absl::OkStatus();
}

absl::Status ValidateNotEmpty(std::size_t count, absl::string_view field, absl::string_view item) {
  if (count >= 1) return absl::OkStatus();
  return InvalidFieldError(field,
                           absl::StrCat(field, " must contain at least 1 ", item, " (got 0)"));
}

absl::Status ValidatePositions(Point pursuer, absl::Span<const Point> evaders) {
  EVASION_RETURN_IF_ERROR(ValidateNotEmpty(evaders.size(), "evaders", "evader"));
  EVASION_RETURN_IF_ERROR(ValidatePoint(pursuer, "pursuer"));
  return ValidatePoints(evaders, "evaders");
}

const char* PursuitName(Pursuit p) {
  static constexpr internal::EnumName<Pursuit> kNames[] = {
      {Pursuit::kManhattan, "MANHATTAN"},
      {Pursuit::kEuclidean, "EUCLIDEAN"},
  };
  return internal::NameOf(kNames, p, "UNKNOWN");
}

absl::Status ValidateSpeedRange(double u_min, double u_max) {
  EVASION_RETURN_IF_ERROR(RequireFinite("u_min", u_min));
  EVASION_RETURN_IF_ERROR(RequireFinite("u_max", u_max));
  EVASION_RETURN_IF_ERROR(RequireGreater("u_min", u_min, 0));
  EVASION_RETURN_IF_ERROR(RequireLess("u_max", u_max, 1));
  if (!(u_min < u_max)) {
    return InvalidFieldError(
        "u_min", absl::StrCat("u_min must be < u_max (got u_min=", u_min, ", u_max=", u_max, ")"));
  }
  return absl::OkStatus();
}

absl::Status RequireSpeedInRange(absl::string_view field, double v, SpeedRange range) {
  if (v >= range.u_min && v <= range.u_max) return absl::OkStatus();  // the text only for errors
  return RequireInRange(field, v, range.u_min, range.u_max,
                        absl::StrCat("[u_min, u_max] = [", range.u_min, ", ", range.u_max, "]"));
}

absl::Status Scenario::Validate() const {
  EVASION_RETURN_IF_ERROR(ValidatePositions(pursuer, evaders));
  return ValidateSpeedRange(u_min, u_max);
}

Stage ManhattanStage(const PursuerState& from, Point evader0, double v) {
  const double dx = std::abs(from.position.x - evader0.x);
  const double t0 = from.time + dx;  // end of the X leg
  const double gap = evader0.y + v * t0 - from.position.y;
  Stage stage;
  stage.above = gap > 0.0;
  const double leg = stage.above ? gap / (1.0 - v) : -gap / (1.0 + v);
  stage.duration = dx + leg;
  stage.point = {evader0.x, evader0.y + v * (from.time + stage.duration)};
  return stage;
}

Stage EuclideanStage(const PursuerState& from, Point evader0, double v) {
  const double dx = evader0.x - from.position.x;
  const double g = evader0.y + v * from.time - from.position.y;
  const double w = 1.0 - v * v;
  Stage stage;
  stage.above = g > 0.0;
  // Positive root of (1 - v^2) t^2 - 2 g v t - (dx^2 + g^2) = 0. The form below avoids
  // cancellation when g v is large and negative.
  const double disc = std::sqrt(dx * dx / w + (g / w) * (g / w));
  const double gv = g * v / w;
  stage.duration = gv >= 0.0 ? gv + disc : (dx * dx + g * g) / w / (disc - gv);
  stage.point = {evader0.x, evader0.y + v * (from.time + stage.duration)};
  return stage;
}

Stage PursuitStage(Pursuit pursuit, const PursuerState& from, Point evader0, double v) {
  return pursuit == Pursuit::kManhattan ? ManhattanStage(from, evader0, v)
                                        : EuclideanStage(from, evader0, v);
}

absl::Status OverflowError(std::size_t index) {
  return FieldError(
      absl::StatusCode::kOutOfRange, absl::StrCat("evaders[", index, "]"),
      absl::StrCat("total_time exceeds the range of double at evader ", index, " (evaders[", index,
                   "]); the capture times grow exponentially with n when cooperation pays"));
}

absl::StatusOr<Schedule> Evaluate(Point pursuer, absl::Span<const Point> evaders,
                                  absl::Span<const double> speeds, Pursuit pursuit,
                                  std::optional<SpeedRange> range) {
  if (evaders.empty()) return ValidatePositions(pursuer, evaders);
  if (speeds.size() != evaders.size()) {
    return InvalidFieldError(
        "speeds", absl::StrCat("speeds must have one entry per evader (got ", speeds.size(),
                               " speeds for ", evaders.size(), " evaders)"));
  }
  EVASION_RETURN_IF_ERROR(ValidatePositions(pursuer, evaders));
  if (range) {
    EVASION_RETURN_IF_ERROR(ValidateSpeedRange(range->u_min, range->u_max));
  }
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    const double v = speeds[i];
    const bool in_range = !range || (v >= range->u_min && v <= range->u_max);
    if (std::isfinite(v) && in_range && v > 0.0 && v < 1.0) continue;  // names only for errors
    const std::string field = absl::StrCat("speeds[", i, "]");
    EVASION_RETURN_IF_ERROR(RequireFinite(field, v));
    if (range) EVASION_RETURN_IF_ERROR(RequireSpeedInRange(field, v, *range));
    EVASION_RETURN_IF_ERROR(RequireInOpenRange(field, v, 0, 1));
  }
  Schedule schedule;
  schedule.intercepts.reserve(evaders.size());
  PursuerState state{0.0, pursuer};
  for (std::size_t i = 0; i < evaders.size(); ++i) {
    const Stage stage = PursuitStage(pursuit, state, evaders[i], speeds[i]);
    const double time = state.time + stage.duration;
    if (!std::isfinite(time) || !std::isfinite(stage.point.y)) return OverflowError(i);
    schedule.intercepts.push_back(
        Intercept{i, speeds[i], stage.duration, time, stage.point, stage.above});
    state = PursuerState{time, stage.point};
  }
  schedule.total_time = state.time;
  return schedule;
}

}  // namespace evasion
