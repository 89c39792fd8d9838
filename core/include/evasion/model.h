// SPDX-License-Identifier: Apache-2.0
// The evasion model: one unit-speed pursuer, evaders translating in +Y, and the
// stage-by-stage evaluation of a fixed capture order (paper Sec. II-III).
// Implements Lemma "Time to intercept a single evader", "Time to intercept E_2" and
// "Time to intercept E_k" (Manhattan pursuit, Definition 1), and the Remark after the
// monotonicity lemma (Euclidean pursuit). Pure functions on value types; thread-safe.
#ifndef EVASION_MODEL_H_
#define EVASION_MODEL_H_

#include <cstddef>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace evasion {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

enum class Pursuit {
  kManhattan,  // Definition 1: X leg first, then Y leg.
  kEuclidean,  // Straight line to the intercept point (time-optimal single capture).
};

const char* PursuitName(Pursuit p);

// A capture order problem. Evaders are captured in list order.
struct Scenario {
  Point pursuer;
  std::vector<Point> evaders;
  // REQUIRES: 0 < u_min < u_max < 1, both finite.
  double u_min = 0.0;
  double u_max = 0.0;

  // ValidatePositions, then ValidateSpeedRange. Every error carries its field
  // (evasion/field_error.h), e.g. "evaders[3].y must be finite (got nan)".
  absl::Status Validate() const;
};

// Checks that both coordinates are finite; names `field` + ".x" / ".y". The one point
// check of the core (scenarios, plans, tours).
absl::Status ValidatePoint(Point p, absl::string_view field);
// ValidatePoint on every element, naming `field` + "[i]"; the names are built only for
// the element that fails (this runs once per point per call).
absl::Status ValidatePoints(absl::Span<const Point> points, absl::string_view field);
// Checks count >= 1: "`field` must contain at least 1 `item` (got 0)", naming `field`.
absl::Status ValidateNotEmpty(std::size_t count, absl::string_view field, absl::string_view item);
// Checks n >= 1 ("evaders"), then the pursuer ("pursuer") and every evader
// ("evaders[i]") with ValidatePoint. The one check of positions for every entry point.
absl::Status ValidatePositions(Point pursuer, absl::Span<const Point> evaders);
// Checks 0 < u_min < u_max < 1 with finite values; names "u_min"/"u_max".
absl::Status ValidateSpeedRange(double u_min, double u_max);

struct SpeedRange {
  double u_min = 0.0;
  double u_max = 0.0;
};

// InvalidArgument "FIELD must be in [u_min, u_max] = [LO, HI] (got V)" carrying `field`
// unless range.u_min <= v <= range.u_max (NaN is not).
absl::Status RequireSpeedInRange(absl::string_view field, double v, SpeedRange range);

// Pursuer state right after a capture (or at the start): time, position.
struct PursuerState {
  double time = 0.0;
  Point position;
};

// One stage: pursuer at `from` at time `from.time` chases an evader that started at
// `evader0` (time 0) and moves at speed v in +Y.
struct Stage {
  double duration = 0.0;  // T_k^{k-1}
  Point point;            // intercept point
  // True when the evader was strictly above the pursuer at the start of the Y leg
  // (Manhattan) or at the start of the stage (Euclidean), i.e. the "1-v" branch.
  bool above = false;
};

// Manhattan stage: Δx, then gap/(1-v) if the evader is strictly above, else |gap|/(1+v).
Stage ManhattanStage(const PursuerState& from, Point evader0, double v);
// Euclidean stage: g v/(1-v^2) + sqrt(dx^2/(1-v^2) + g^2/(1-v^2)^2), g = evader minus
// pursuer height at the start of the stage.
Stage EuclideanStage(const PursuerState& from, Point evader0, double v);
Stage PursuitStage(Pursuit pursuit, const PursuerState& from, Point evader0, double v);

struct Intercept {
  std::size_t evader = 0;  // index into Scenario::evaders
  double speed = 0.0;
  double stage_time = 0.0;  // T_k^{k-1}
  double time = 0.0;        // absolute capture time, sum of stage times so far
  Point point;
  bool above = false;
};

struct Schedule {
  std::vector<Intercept> intercepts;
  double total_time = 0.0;
};

// Evaluates a complete speed assignment stage by stage: the entry point that validates
// its input once (ValidatePositions; speeds.size() == evaders.size(); with `range`,
// ValidateSpeedRange and every speed in [u_min, u_max]; every speed finite and in (0, 1)).
// Returns OutOfRange naming the evader when a time leaves the range of double (possible:
// totals grow exponentially), so every schedule it returns is finite.
absl::StatusOr<Schedule> Evaluate(Point pursuer, absl::Span<const Point> evaders,
                                  absl::Span<const double> speeds, Pursuit pursuit,
                                  std::optional<SpeedRange> range = std::nullopt);

// Error for a non-finite time at evader `index` (0-based); shared by every algorithm.
absl::Status OverflowError(std::size_t index);

}  // namespace evasion

#endif  // EVASION_MODEL_H_
