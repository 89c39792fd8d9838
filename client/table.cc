// SPDX-License-Identifier: Apache-2.0
#include "client/table.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/generate.h"

namespace evasion::cli {
namespace {

bool LooksNumeric(const std::string& cell) {
  if (cell.empty()) return false;
  const char c = cell[0];
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

std::string Parts(const v1::BoundParts& p) {
  return absl::StrCat("n_max=", p.n_max(), "  T_nmax=", Num(p.t_nmax()),
                      "  T_transition=", Num(p.t_transition()), "  T_nmin=", Num(p.t_nmin()),
                      "  total=", Num(p.total()));
}

}  // namespace

std::string Num(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string FormatTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    if (row.size() > width.size()) width.resize(row.size(), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      const std::string& cell = rows[r][c];
      const std::string pad(width[c] - cell.size(), ' ');
      if (c > 0) line += "  ";
      if (r > 0 && LooksNumeric(cell)) {
        line += pad + cell;
      } else {
        line += cell + pad;
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
    if (r == 0) {
      std::string rule;
      for (std::size_t c = 0; c < width.size(); ++c) {
        if (c > 0) rule += "  ";
        rule += std::string(width[c], '-');
      }
      out += rule + "\n";
    }
  }
  return out;
}

std::string InterceptsTable(const google::protobuf::RepeatedPtrField<v1::Intercept>& intercepts) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"#", "evader", "speed", "stage_time", "time", "x", "y", "above"});
  int k = 0;
  for (const v1::Intercept& i : intercepts) {
    rows.push_back({absl::StrCat(++k), absl::StrCat(i.evader_index()), Num(i.speed()),
                    Num(i.stage_time()), Num(i.time()), Num(i.point().x()), Num(i.point().y()),
                    i.above() ? "yes" : "no"});
  }
  return FormatTable(rows);
}

// One line a row: its key, padded to `width`, then its value.
std::string KeyValues(const std::vector<std::pair<std::string, std::string>>& rows,
                      std::size_t width) {
  std::string out;
  for (const auto& [key, value] : rows) {
    absl::StrAppend(&out, key, std::string(width - key.size(), ' '), value, "\n");
  }
  return out;
}

std::string TableFor(const v1::ComputeStrategyResponse& r) {
  std::string out = InterceptsTable(r.intercepts());
  out += "\n";
  std::vector<std::pair<std::string, std::string>> totals = {
      {"total_time", Num(r.total_time())},
      {"algorithm_used", Name(r.algorithm_used())},
      {"pursuit", Name(r.pursuit())},
      {"proven_optimal", r.proven_optimal() ? "yes" : "no"},
  };
  if (!r.optimality_note().empty()) totals.push_back({"optimality_note", r.optimality_note()});
  if (r.samples() != 0) totals.push_back({"samples", absl::StrCat(r.samples())});
  if (r.frontier_max() != 0) totals.push_back({"frontier_max", absl::StrCat(r.frontier_max())});
  if (r.passes() != 0) totals.push_back({"passes", absl::StrCat(r.passes())});
  totals.push_back({"compute_seconds", Num(r.compute_seconds())});
  return out + KeyValues(totals, 17);  // "optimality_note" + two spaces
}

std::string TableFor(const v1::InterceptTimeResponse& r) {
  std::string out = InterceptsTable(r.intercepts());
  out += "\n";
  return out + KeyValues({{"total_time", Num(r.total_time())},
                          {"pursuit", Name(r.pursuit())},
                          {"compute_seconds", Num(r.compute_seconds())}},
                         17);
}

std::string TableFor(const v1::UpperBoundResponse& r) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"n_max_star",
       absl::StrCat(r.n_max_star(), "  (closed form ", Num(r.n_max_star_real()), ")")},
      {"bound", Num(r.bound())},
      {"n_max_argmax", absl::StrCat(r.n_max_argmax())},
      {"bound_argmax", Num(r.bound_argmax())},
  };
  if (r.has_at_star()) rows.emplace_back("at_star", Parts(r.at_star()));
  if (r.has_at_argmax()) rows.emplace_back("at_argmax", Parts(r.at_argmax()));
  if (r.has_at_n_max()) rows.emplace_back("at_n_max", Parts(r.at_n_max()));
  rows.emplace_back("compute_seconds", Num(r.compute_seconds()));
  std::string out = KeyValues(rows, 17);
  if (r.curve_size() > 0) {
    std::vector<std::vector<std::string>> curve;
    curve.push_back({"n_max", "t_nmax", "t_transition", "t_nmin", "total"});
    for (const v1::BoundParts& p : r.curve()) {
      curve.push_back({absl::StrCat(p.n_max()), Num(p.t_nmax()), Num(p.t_transition()),
                       Num(p.t_nmin()), Num(p.total())});
    }
    absl::StrAppend(&out, "\n", FormatTable(curve));
  }
  return out;
}

std::string TableFor(const v1::CaptureTourResponse& r) {
  std::string out = InterceptsTable(r.intercepts());
  out += "\n";
  std::vector<std::string> order;
  order.reserve(r.order_size());
  for (uint32_t i : r.order()) order.push_back(absl::StrCat(i));
  return out + KeyValues({{"order", absl::StrJoin(order, " ")},
                          {"t_fast", Num(r.t_fast())},
                          {"t_transition", Num(r.t_transition())},
                          {"t_slow", Num(r.t_slow())},
                          {"total_time", Num(r.total_time())},
                          {"simulated_total_time", Num(r.simulated_total_time())},
                          {"compute_seconds", Num(r.compute_seconds())}},
                         22);
}

std::string TableFor(const v1::PlanCaptureResponse& r) {
  std::string out;
  for (const v1::PursuerPlan& p : r.plans()) {
    std::vector<std::string> order;
    for (uint32_t i : p.order()) order.push_back(absl::StrCat(i));
    absl::StrAppend(&out, "pursuer ", p.pursuer_index(), ": ", p.order_size(),
                    " evaders, total_time ", Num(p.total_time()), ", order ",
                    order.empty() ? "-" : absl::StrJoin(order, " "), "\n");
    if (p.intercepts_size() > 0) absl::StrAppend(&out, InterceptsTable(p.intercepts()), "\n");
  }
  return out + KeyValues({{"makespan", Num(r.makespan())},
                          {"worst_case_makespan", Num(r.worst_case_makespan())},
                          {"worst_case_ratio", Num(r.worst_case_ratio())},
                          {"lower_bound", Num(r.lower_bound())},
                          {"proven_optimal", r.proven_optimal() ? "true" : "false"},
                          {"method_used", v1::PlanMethod_Name(r.method_used())},
                          {"construction_makespan", Num(r.construction_makespan())},
                          {"nodes_explored", absl::StrCat(r.nodes_explored())},
                          {"compute_seconds", Num(r.compute_seconds())}},
                         22);
}

}  // namespace evasion::cli
