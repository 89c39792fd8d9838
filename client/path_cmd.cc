// SPDX-License-Identifier: Apache-2.0
#include "client/path_cmd.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "api/json/object_writer.h"
#include "client/table.h"
#include "client/util.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"

namespace evasion::cli {
namespace {

using google::protobuf::Value;

absl::StatusOr<std::vector<Point>> ParseJsonPoints(const std::string& text) {
  google::protobuf::Struct root;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &root);
  if (!status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--input is not valid JSON: ",
                     std::string(status.message().data(), status.message().size())));
  }
  // "points"; "evaders" is accepted too, so `evasion generate` output can be piped in.
  const char* key = root.fields().contains("points") ? "points" : "evaders";
  auto it = root.fields().find(key);
  if (it == root.fields().end()) {
    return absl::InvalidArgumentError("--input JSON needs a \"points\" array of {\"x\", \"y\"}");
  }
  if (!it->second.has_list_value()) {
    return absl::InvalidArgumentError(absl::StrCat("\"", key, "\" must be an array"));
  }
  const auto& list = it->second.list_value().values();
  std::vector<Point> pts;
  pts.reserve(list.size());
  for (int i = 0; i < list.size(); ++i) {
    if (!list[i].has_struct_value()) {
      return absl::InvalidArgumentError(
          absl::StrCat(key, "[", i, "] must be an object {\"x\": .., \"y\": ..}"));
    }
    const auto& fields = list[i].struct_value().fields();
    Point p;
    for (const char* c : {"x", "y"}) {
      auto f = fields.find(c);
      if (f == fields.end() || f->second.kind_case() != Value::kNumberValue) {
        return absl::InvalidArgumentError(absl::StrCat(key, "[", i, "].", c, " must be a number"));
      }
      (c[0] == 'x' ? p.x : p.y) = f->second.number_value();
    }
    pts.push_back(p);
  }
  return pts;
}

// TSPLIB: "KEY : VALUE" header lines, NODE_COORD_SECTION, then "id x y" lines until EOF.
absl::StatusOr<std::vector<Point>> ParseTsplib(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::optional<int64_t> dimension;
  bool in_coords = false;
  std::vector<Point> pts;
  while (std::getline(in, line)) {
    ++line_no;
    const absl::string_view s = absl::StripAsciiWhitespace(line);
    if (s.empty()) continue;
    if (!in_coords) {
      if (absl::StartsWith(s, "NODE_COORD_SECTION")) {
        in_coords = true;
        continue;
      }
      if (s == "EOF") break;
      const std::size_t colon = s.find(':');
      const std::string key(absl::StripAsciiWhitespace(s.substr(0, colon)));
      const std::string value(
          colon == absl::string_view::npos ? "" : absl::StripAsciiWhitespace(s.substr(colon + 1)));
      if (key == "EDGE_WEIGHT_TYPE" && value != "EUC_2D") {
        return absl::InvalidArgumentError(absl::StrCat(
            "TSPLIB EDGE_WEIGHT_TYPE must be EUC_2D (got '", value, "', line ", line_no, ")"));
      }
      if (key == "DIMENSION") {
        int64_t d = 0;
        if (!absl::SimpleAtoi(value, &d) || d < 1) {
          return absl::InvalidArgumentError(
              absl::StrCat("TSPLIB DIMENSION must be a positive integer (got '", value, "', line ",
                           line_no, ")"));
        }
        dimension = d;
      }
      continue;
    }
    if (s == "EOF") break;
    const std::vector<absl::string_view> parts =
        absl::StrSplit(s, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    double x = 0, y = 0;
    int64_t id = 0;
    if (parts.size() != 3 || !absl::SimpleAtoi(parts[0], &id) || !absl::SimpleAtod(parts[1], &x) ||
        !absl::SimpleAtod(parts[2], &y)) {
      return absl::InvalidArgumentError(absl::StrCat("TSPLIB NODE_COORD_SECTION line ", line_no,
                                                     " must be 'id x y' (got '", s, "')"));
    }
    pts.push_back({x, y});
  }
  if (!in_coords) {
    return absl::InvalidArgumentError("TSPLIB input has no NODE_COORD_SECTION");
  }
  if (dimension && *dimension != static_cast<int64_t>(pts.size())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "TSPLIB DIMENSION is ", *dimension, " but NODE_COORD_SECTION has ", pts.size(), " nodes"));
  }
  return pts;
}

struct PathFlags {
  std::string input;
  std::size_t start = 0;
  std::optional<std::size_t> end;
  std::optional<double> time_limit;
  std::optional<double> kicks_per_point;
  uint64_t seed = 1;
};

absl::Status RunPath(const PathFlags& f, const std::string& format, bool pretty) {
  absl::StatusOr<std::string> text = ReadInput(f.input);
  if (!text.ok()) return text.status();
  absl::StatusOr<std::vector<Point>> pts = ParsePathInput(*text);
  if (!pts.ok()) return pts.status();
  const std::size_t m = pts->size();
  if (m == 0) return absl::InvalidArgumentError("--input has no points");
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite((*pts)[i].x) || !std::isfinite((*pts)[i].y)) {
      return absl::InvalidArgumentError(absl::StrCat("point ", i, " is not finite"));
    }
  }
  if (f.start >= m) {
    return absl::InvalidArgumentError(
        absl::StrCat("--start must be < the number of points (", m, ", got ", f.start, ")"));
  }
  if (f.end && *f.end >= m) {
    return absl::InvalidArgumentError(
        absl::StrCat("--end must be < the number of points (", m, ", got ", *f.end, ")"));
  }
  if (f.end && *f.end == f.start && m > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--end must differ from --start (both ", f.start, ")"));
  }
  if (f.time_limit && f.kicks_per_point) {
    return absl::InvalidArgumentError(
        "--time-limit and --kicks-per-point exclude each other (with a time limit the kicks "
        "run until the time is up)");
  }
  if (f.time_limit && !(*f.time_limit > 0.0 && *f.time_limit <= kMaxTourTimeLimitSeconds)) {
    return absl::InvalidArgumentError(absl::StrCat("--time-limit must be in (0, ",
                                                   kMaxTourTimeLimitSeconds, "] seconds (got ",
                                                   *f.time_limit, ")"));
  }
  if (f.kicks_per_point && !(*f.kicks_per_point >= 0.0 && *f.kicks_per_point <= 100.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--kicks-per-point must be in [0, 100] (got ", *f.kicks_per_point, ")"));
  }
  EmhpOptions options;
  options.start = f.start;
  options.end = f.end;
  options.seed = f.seed;
  if (f.time_limit) options.time_limit_seconds = *f.time_limit;
  if (f.kicks_per_point) options.kicks_per_point = *f.kicks_per_point;

  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<EmhpPath> path = SolveEmhp(*pts, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!path.ok()) return path.status();

  // A: the area of the points' bounding box (1 for points filling the unit square).
  double xmin = (*pts)[0].x, xmax = xmin, ymin = (*pts)[0].y, ymax = ymin;
  for (const Point& p : *pts) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  const double area = (xmax - xmin) * (ymax - ymin);
  const double length = PathLength(*pts, path->order);
  const double ratio = area > 0.0 ? length / std::sqrt(static_cast<double>(m) * area) : NAN;
  // Lemma 4.1 for the bounding box, its shorter side as l (the bound's 2.5 l term): every
  // shortest path through the points is at most this long (NaN when the box is flat).
  const double box_l = std::min(xmax - xmin, ymax - ymin);
  const double box_h = std::max(xmax - xmin, ymax - ymin);
  double lemma41 = NAN;
  if (box_l > 0.0) {
    absl::StatusOr<double> bound = EmhpLengthBound(box_l, box_h, m);
    if (bound.ok()) lemma41 = *bound;
  }

  std::string out;
  if (format == "table") {
    std::vector<std::vector<std::string>> rows{{"field", "value"}};
    rows.push_back({"points", absl::StrCat(m)});
    rows.push_back({"start", absl::StrCat(f.start)});
    rows.push_back({"end", f.end ? absl::StrCat(*f.end) : "free"});
    rows.push_back({"length", Num(length)});
    rows.push_back({"length/sqrt(mA)", std::isfinite(ratio) ? Num(ratio) : "n/a (A = 0)"});
    rows.push_back({"lemma41_bound", std::isfinite(lemma41) ? Num(lemma41) : "n/a (flat box)"});
    rows.push_back({"seconds", Num(seconds)});
    rows.push_back({"kicks", absl::StrCat(path->kicks)});
    rows.push_back({"optimal", path->optimal ? "yes" : "no"});
    out = FormatTable(rows) + "\n";
    std::vector<std::vector<std::string>> order{{"#", "point", "x", "y"}};
    for (std::size_t i = 0; i < m; ++i) {
      const Point p = (*pts)[path->order[i]];
      order.push_back({absl::StrCat(i), absl::StrCat(path->order[i]), Num(p.x), Num(p.y)});
    }
    out += FormatTable(order);
  } else {
    out =
        api::JsonObject(pretty ? api::JsonObject::Style::kPretty : api::JsonObject::Style::kCompact)
            .AddIntegers("order", path->order)
            .AddDouble("length", length)
            .AddDouble("length_over_sqrt_mA", ratio)
            .AddDouble("lemma41_bound", lemma41)
            .AddDouble("seconds", seconds, 10)
            .Add("m", static_cast<int64_t>(m))
            .Add("kicks", static_cast<int64_t>(path->kicks))
            .Add("optimal", path->optimal)
            .Finish() +
        "\n";
  }
  return WriteOutput("-", out);
}

}  // namespace

absl::StatusOr<std::vector<Point>> ParsePathInput(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return absl::InvalidArgumentError("--input is empty");
  if (text[first] == '{') return ParseJsonPoints(text);
  if (text.find("NODE_COORD_SECTION") != std::string::npos) return ParseTsplib(text);
  return absl::InvalidArgumentError(
      "--input is neither JSON {\"points\": [...]} nor TSPLIB (no NODE_COORD_SECTION)");
}

void RegisterPathCommand(CLI::App& app, const std::string* format, const bool* pretty) {
  static PathFlags flags;
  CLI::App* sub = app.add_subcommand(
      "path", "Hamiltonian path through points (the EMHP solver of CaptureTour and the bound)");
  sub->add_option("--input,-i", flags.input,
                  "JSON {\"points\": [{\"x\":..,\"y\":..}]} or TSPLIB EUC_2D file, or -")
      ->required();
  sub->add_option("--start", flags.start, "index of the first point")->capture_default_str();
  sub->add_option("--end", flags.end, "index of the last point (default: free end)");
  sub->add_option("--time-limit", flags.time_limit,
                  "wall-time budget in seconds (kicks until it is used up)");
  sub->add_option("--kicks-per-point", flags.kicks_per_point,
                  "kicks per point, in [0, 100] (default 1 without --time-limit)");
  sub->add_option("--seed", flags.seed, "seed of the kicks")->capture_default_str();
  sub->callback([format, pretty] { ThrowIfError(RunPath(flags, *format, *pretty)); });
}

}  // namespace evasion::cli
