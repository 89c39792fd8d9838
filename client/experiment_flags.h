// SPDX-License-Identifier: Apache-2.0
// The flags and helpers that the `evasion experiment` subcommands share
// (client/experiment_cmd.cc registers them; client/experiment_plan.cc is `experiment plan`).
// Internal to the CLI binary. Not thread-safe (CLI only).
#ifndef EVASION_CLIENT_EXPERIMENT_FLAGS_H_
#define EVASION_CLIENT_EXPERIMENT_FLAGS_H_

#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "evasion/experiments.h"

namespace evasion::cli {

struct Flags {
  ExperimentOptions options;
  double area = 0.0;                  // overrides side when > 0
  std::string pursuit = "manhattan";  // sims: --pursuit
  std::string out_dir = ".";
  std::vector<std::size_t> tsp_m{1000, 10000, 100000};
  std::string shard;  // "I/N"; empty: the whole sweep
  // experiment plan
  std::vector<std::size_t> plan_n{5, 10, 20, 50, 100};
  std::vector<double> plan_spreads{0.05, 0.1, 0.2, 0.4};
  std::vector<std::size_t> quality_n{9, 10, 11, 12};
  std::size_t plan_trials = 10;
  // experiment crossover
  std::vector<std::string> speeds{"0.01:0.99", "0.1:0.9", "0.2:0.8", "0.5:0.9",
                                  "0.1:0.5",   "0.4:0.6", "0.2:0.3", "0.05:0.1"};
  std::vector<double> sides{10.0};
};

// Reads --pursuit and --area into the options and creates --out-dir (InvalidArgument
// naming the flag otherwise).
absl::Status Prepare(Flags& f);
// Writes `contents` to --out-dir/name and says so on stdout.
absl::Status Write(const Flags& f, const std::string& name, const std::string& contents);
// "\r[#####.....]  45% (450/1000)" on stderr when it is a terminal; null otherwise.
Progress MakeProgress(const char* label);

// `evasion experiment plan` (client/experiment_plan.cc).
void RunPlan(Flags& f);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_EXPERIMENT_FLAGS_H_
