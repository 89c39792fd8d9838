// SPDX-License-Identifier: Apache-2.0
// `evasion generate`: a random ComputeStrategyRequest for demos and benchmarks. The pursuer
// and the evaders are uniform in the square [0, side]^2. Deterministic and portable for a
// seed: std::mt19937_64 (fully specified by the standard) with our own mapping of 53 bits
// to [0, 1), never std::uniform_real_distribution (implementation-defined).
// Pure function; thread-safe.
#ifndef EVASION_CLIENT_GENERATE_H_
#define EVASION_CLIENT_GENERATE_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "evasion/v1/evasion.pb.h"

namespace evasion::cli {

struct GenerateOptions {
  // REQUIRES: 1 <= n <= kMaxGenerateN.
  int64_t n = 0;
  uint64_t seed = 0;
  // REQUIRES: 0 < side <= kMaxGenerateSide. Default: 100.
  double side = 100.0;
  // REQUIRES: 0 < u_min < u_max < 1. Defaults: 0.1, 0.9.
  double u_min = 0.1;
  double u_max = 0.9;
  v1::Algorithm algorithm = v1::ALGORITHM_UNSPECIFIED;
  v1::Pursuit pursuit = v1::PURSUIT_UNSPECIFIED;
};

inline constexpr int64_t kMaxGenerateN = 10'000'000;
inline constexpr double kMaxGenerateSide = 1e9;

// Coordinates are rounded to 6 decimal places so the JSON stays short.
absl::StatusOr<v1::ComputeStrategyRequest> GenerateRequest(const GenerateOptions& options);

// Parses "exact", "seq-grec", "SEQ_GREC", "ALGORITHM_SEQ_GREC", ... (case-insensitive).
absl::StatusOr<v1::Algorithm> ParseAlgorithmName(const std::string& name);
// Parses "manhattan", "euclidean", "PURSUIT_EUCLIDEAN", ... (case-insensitive).
absl::StatusOr<v1::Pursuit> ParsePursuitName(const std::string& name);

// The enum's name without its ALGORITHM_ / PURSUIT_ prefix, as tables and figures print it.
std::string Name(v1::Algorithm a);
std::string Name(v1::Pursuit p);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_GENERATE_H_
