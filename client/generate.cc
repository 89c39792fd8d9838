// SPDX-License-Identifier: Apache-2.0
#include "client/generate.h"

#include <cmath>
#include <random>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "evasion/model.h"

namespace evasion::cli {
namespace {

// 53 high bits of one draw -> [0, 1), exactly representable, identical on every platform.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double RoundMicro(double v) { return std::round(v * 1e6) / 1e6; }

std::string Normalise(const std::string& name) {
  return absl::StrReplaceAll(absl::AsciiStrToUpper(name), {{"-", "_"}});
}

std::string WithoutPrefix(const std::string& name, absl::string_view prefix) {
  return absl::StartsWith(name, prefix) ? name.substr(prefix.size()) : name;
}

// `name` in any case, '-' for '_', with or without `prefix`, as the value of the enum
// `parse` reads; else `refusal` with the name.
template <class Enum>
absl::StatusOr<Enum> ParseEnumName(const std::string& name, const std::string& prefix,
                                   bool (*parse)(const std::string&, Enum*),
                                   absl::string_view refusal) {
  std::string n = Normalise(name);
  if (n.rfind(prefix, 0) != 0) n = prefix + n;
  Enum value;
  if (!parse(n, &value)) {
    return absl::InvalidArgumentError(absl::StrCat(refusal, " (got '", name, "')"));
  }
  return value;
}

}  // namespace

absl::StatusOr<v1::ComputeStrategyRequest> GenerateRequest(const GenerateOptions& options) {
  if (options.n < 1 || options.n > kMaxGenerateN) {
    return absl::InvalidArgumentError(
        absl::StrCat("--n must be in [1, ", kMaxGenerateN, "] (got ", options.n, ")"));
  }
  if (!(options.side > 0.0 && options.side <= kMaxGenerateSide)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--side must be in (0, ", kMaxGenerateSide, "] (got ", options.side, ")"));
  }
  if (absl::Status s = ValidateSpeedRange(options.u_min, options.u_max); !s.ok()) return s;

  std::mt19937_64 rng(options.seed);
  v1::ComputeStrategyRequest request;
  request.mutable_pursuer()->set_x(RoundMicro(options.side * Uniform01(rng)));
  request.mutable_pursuer()->set_y(RoundMicro(options.side * Uniform01(rng)));
  request.mutable_evaders()->Reserve(static_cast<int>(options.n));
  for (int64_t i = 0; i < options.n; ++i) {
    v1::Point* p = request.add_evaders();
    p->set_x(RoundMicro(options.side * Uniform01(rng)));
    p->set_y(RoundMicro(options.side * Uniform01(rng)));
  }
  request.set_u_min(options.u_min);
  request.set_u_max(options.u_max);
  request.set_algorithm(options.algorithm);
  request.set_pursuit(options.pursuit);
  request.set_seed(options.seed);
  return request;
}

absl::StatusOr<v1::Algorithm> ParseAlgorithmName(const std::string& name) {
  return ParseEnumName(name, "ALGORITHM_", &v1::Algorithm_Parse,
                       "--algorithm must be one of exact, seq-grec, greedy, random-sampling, "
                       "exhaustive");
}

std::string Name(v1::Algorithm a) { return WithoutPrefix(v1::Algorithm_Name(a), "ALGORITHM_"); }

std::string Name(v1::Pursuit p) { return WithoutPrefix(v1::Pursuit_Name(p), "PURSUIT_"); }

absl::StatusOr<v1::Pursuit> ParsePursuitName(const std::string& name) {
  return ParseEnumName(name, "PURSUIT_", &v1::Pursuit_Parse,
                       "--pursuit must be one of manhattan, euclidean");
}

}  // namespace evasion::cli
