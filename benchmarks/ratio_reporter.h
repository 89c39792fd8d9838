// SPDX-License-Identifier: Apache-2.0
// A console reporter that, after the usual per-benchmark lines, prints what these
// machines can measure reliably: ratios of times taken within the same run (t(n)/t(n')
// per family, and each family against a reference family at equal n).
// Not thread-safe (Google Benchmark calls reporters from one thread).
#ifndef EVASION_BENCHMARKS_RATIO_REPORTER_H_
#define EVASION_BENCHMARKS_RATIO_REPORTER_H_

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "benchmark/benchmark.h"

namespace evasion::bench {

class RatioReporter final : public benchmark::ConsoleReporter {
 public:
  // `reference` is the family that others are compared with at equal n, e.g.
  // "BM_Small_Exhaustive"; families sharing its prefix up to the last '_' are compared.
  RatioReporter(std::string reference, OutputOptions options)
      : ConsoleReporter(options), reference_(std::move(reference)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred || r.report_big_o || r.report_rms ||
          r.iterations == 0) {
        continue;
      }
      const std::string& args = r.run_name.args;
      if (args.empty() || args.find('/') != std::string::npos) continue;
      // Seconds per iteration, whatever the display unit.
      const double seconds = r.cpu_accumulated_time / static_cast<double>(r.iterations);
      times_[r.run_name.function_name][std::stoll(args)] = seconds;
    }
  }

  void Finalize() override {
    std::ostream& out = GetOutputStream();
    char line[256];
    out << "\nScaling within this run (CPU time per call; ratio = t(n) / t(previous n)):\n";
    std::snprintf(line, sizeof line, "%-24s %8s %14s %14s %8s %8s\n", "family", "n", "time/call",
                  "per evader", "n ratio", "t ratio");
    out << line;
    for (const auto& [family, by_n] : times_) {
      int64_t prev_n = 0;
      double prev_t = 0.0;
      for (const auto& [n, t] : by_n) {
        std::string nr = "-", tr = "-";
        if (prev_n > 0) {
          nr = Fixed(static_cast<double>(n) / static_cast<double>(prev_n), 2);
          tr = Fixed(t / prev_t, 2);
        }
        std::snprintf(line, sizeof line, "%-24s %8lld %14s %14s %8s %8s\n", family.c_str(),
                      static_cast<long long>(n), Duration(t).c_str(),
                      Duration(t / static_cast<double>(n)).c_str(), nr.c_str(), tr.c_str());
        out << line;
        prev_n = n;
        prev_t = t;
      }
    }
    const auto ref = times_.find(reference_);
    if (ref == times_.end()) return;
    const std::string prefix = reference_.substr(0, reference_.rfind('_') + 1);
    out << "\nSpeed-up over " << reference_ << " at equal n (t(reference) / t(family)):\n";
    std::snprintf(line, sizeof line, "%-24s", "n");
    out << line;
    std::vector<std::string> families;
    for (const auto& [family, by_n] : times_) {
      if (family.rfind(prefix, 0) == 0 && family != reference_) families.push_back(family);
    }
    for (const auto& f : families) {
      std::snprintf(line, sizeof line, " %20s", f.substr(prefix.size()).c_str());
      out << line;
    }
    out << "\n";
    for (const auto& [n, t_ref] : ref->second) {
      std::snprintf(line, sizeof line, "%-24lld", static_cast<long long>(n));
      out << line;
      for (const auto& f : families) {
        const auto& by_n = times_.at(f);
        const auto it = by_n.find(n);
        const std::string cell = it == by_n.end() ? "-" : Fixed(t_ref / it->second, 1);
        std::snprintf(line, sizeof line, " %20s", cell.c_str());
        out << line;
      }
      out << "\n";
    }
  }

 private:
  static std::string Fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
  }
  static std::string Duration(double seconds) {
    char buf[64];
    if (seconds >= 1.0) {
      std::snprintf(buf, sizeof buf, "%.3f s", seconds);
    } else if (seconds >= 1e-3) {
      std::snprintf(buf, sizeof buf, "%.3f ms", seconds * 1e3);
    } else if (seconds >= 1e-6) {
      std::snprintf(buf, sizeof buf, "%.3f us", seconds * 1e6);
    } else {
      std::snprintf(buf, sizeof buf, "%.1f ns", seconds * 1e9);
    }
    return buf;
  }

  std::string reference_;
  std::map<std::string, std::map<int64_t, double>> times_;
};

// The main() of a benchmark program: Google Benchmark's flags, the usual lines, then the
// ratio tables with `reference` as the family the others are compared with.
inline int RunWithRatios(int argc, char** argv, std::string reference) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const auto colour = isatty(STDOUT_FILENO) ? benchmark::ConsoleReporter::OO_ColorTabular
                                            : benchmark::ConsoleReporter::OO_Tabular;
  RatioReporter reporter(std::move(reference), colour);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace evasion::bench

#endif  // EVASION_BENCHMARKS_RATIO_REPORTER_H_
