// SPDX-License-Identifier: Apache-2.0
// `evasion experiment sims|upperbound|tsp`: the paper's Monte Carlo figures (Sec. V) and
// the EMHP heuristic's quality/time table, written as CSV + SVG into --out-dir. A progress
// bar goes to stderr only when stderr is a terminal. Not thread-safe (CLI only).
#ifndef EVASION_CLIENT_EXPERIMENT_CMD_H_
#define EVASION_CLIENT_EXPERIMENT_CMD_H_

#include "CLI/CLI.hpp"

namespace evasion::cli {

void RegisterExperimentCommands(CLI::App& app);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_EXPERIMENT_CMD_H_
