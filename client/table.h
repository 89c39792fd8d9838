// SPDX-License-Identifier: Apache-2.0
// `--format table`: aligned, human-readable text for each response type (intercepts one
// row each, then totals). Pure functions; thread-safe.
#ifndef EVASION_CLIENT_TABLE_H_
#define EVASION_CLIENT_TABLE_H_

#include <string>
#include <vector>

#include "evasion/v1/evasion.pb.h"
#include "google/protobuf/repeated_ptr_field.h"

namespace evasion::cli {

// Columns are padded to their widest cell; the first row is the header, followed by a
// dashed rule. Cells that look numeric are right-aligned.
std::string FormatTable(const std::vector<std::vector<std::string>>& rows);

// "#  evader  speed  stage_time  time  x  y  above", one row per intercept.
std::string InterceptsTable(const google::protobuf::RepeatedPtrField<v1::Intercept>& intercepts);

std::string TableFor(const v1::ComputeStrategyResponse& response);
std::string TableFor(const v1::InterceptTimeResponse& response);
std::string TableFor(const v1::UpperBoundResponse& response);
std::string TableFor(const v1::CaptureTourResponse& response);
// One block per pursuer (its order and intercepts), then makespan, the bounds and, with
// known speeds, the worst-case makespan of the same plan and its ratio.
std::string TableFor(const v1::PlanCaptureResponse& response);

// %.10g, the precision used in every table.
std::string Num(double value);

}  // namespace evasion::cli

#endif  // EVASION_CLIENT_TABLE_H_
