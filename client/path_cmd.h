// SPDX-License-Identifier: Apache-2.0
// `evasion path`: a Hamiltonian path through a point set (the EMHP solver behind
// CaptureTour and the upper bound's tours) from a fixed start, with a free or fixed end,
// under a time limit or a kick count. Input: JSON {"points": [{"x":..,"y":..}, ...]} or a
// TSPLIB EUC_2D NODE_COORD_SECTION file, detected from the content. Not thread-safe (CLI).
#ifndef EVASION_CLIENT_PATH_CMD_H_
#define EVASION_CLIENT_PATH_CMD_H_

#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/statusor.h"
#include "evasion/model.h"

namespace evasion::cli {

// Parses either input format. Errors (InvalidArgument) name the problem: the field or
// the line, and what was expected.
absl::StatusOr<std::vector<Point>> ParsePathInput(const std::string& text);

// Registers `path`. `format` and `pretty` are the global --format/--pretty flags, read
// when the command runs.
void RegisterPathCommand(CLI::App& app, const std::string* format, const bool* pretty);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_PATH_CMD_H_
