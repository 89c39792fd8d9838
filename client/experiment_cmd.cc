// SPDX-License-Identifier: Apache-2.0
// `evasion experiment ...` (client/experiment_cmd.h).
#include "client/experiment_cmd.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "client/experiment_flags.h"
#include "client/render.h"
#include "client/util.h"
#include "evasion/experiments.h"
#include "evasion/model.h"
#include "evasion/plan.h"
#include "evasion/tour.h"
#include "evasion/upper_bound.h"

namespace evasion::cli {

// "\r[#####.....]  45% (450/1000)" on a terminal; nothing otherwise.
Progress MakeProgress(const char* label) {
  if (!isatty(fileno(stderr))) return nullptr;
  return [label](std::size_t done, std::size_t total) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
    std::fprintf(stderr, "\r%s [%s%s] %3d%% (%zu/%zu)", label, std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(),
                 static_cast<int>(100 * done / std::max<std::size_t>(total, 1)), done, total);
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

absl::Status Prepare(Flags& f) {
  if (f.pursuit == "manhattan") {
    f.options.pursuit = Pursuit::kManhattan;
  } else if (f.pursuit == "euclidean") {
    f.options.pursuit = Pursuit::kEuclidean;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--pursuit must be one of manhattan, euclidean (got '", f.pursuit, "')"));
  }
  if (f.area != 0.0) {
    if (!std::isfinite(f.area) || !(f.area > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--area must be finite and > 0 (got ", f.area, ")"));
    }
    f.options.side = std::sqrt(f.area);
  }
  std::error_code ec;
  std::filesystem::create_directories(f.out_dir, ec);
  if (ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("--out-dir: cannot create ", f.out_dir, ": ", ec.message()));
  }
  return absl::OkStatus();
}

absl::Status Write(const Flags& f, const std::string& name, const std::string& contents) {
  const std::string path = (std::filesystem::path(f.out_dir) / name).string();
  if (absl::Status s = WriteOutput(path, contents); !s.ok()) return s;
  std::printf("wrote %s\n", path.c_str());
  return absl::OkStatus();
}

namespace {

// ---- Shards (`--shard I/N` and `experiment merge`) -------------------------------------
// A shard file is "<kind>.shard-I-of-N.csv": one header line
//   # evasion-shard kind=sims index=I count=N trials=... seed=... (every option, exact)
// then the shard's raw trials (sims, upperbound) or finished rows (tsp), with numbers in
// %.17g so they read back bit for bit. `merge` checks that the files are shards 0..N-1 of
// one sweep and writes what the unsharded run writes.

std::string Exact(double v) { return absl::StrFormat("%.17g", v); }

absl::StatusOr<Shard> ParseShard(const std::string& text) {
  std::vector<std::string> parts = absl::StrSplit(text, '/');
  Shard shard;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &shard.index) ||
      !absl::SimpleAtoi(parts[1], &shard.count)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--shard must look like I/N, e.g. 0/4 (got \"", text, "\")"));
  }
  if (absl::Status s = shard.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--shard: ", s.message()));
  }
  return shard;
}

using Header = std::map<std::string, std::string>;

std::string HeaderLine(const std::string& kind, const Shard& shard, const Flags& f) {
  const ExperimentOptions& o = f.options;
  std::vector<std::string> fields = {"kind=" + kind, absl::StrCat("index=", shard.index),
                                     absl::StrCat("count=", shard.count),
                                     absl::StrCat("seed=", o.seed)};
  if (kind == "tsp") {
    fields.push_back("kicks=" + Exact(o.kicks_per_point));
    fields.push_back("m=" + absl::StrJoin(f.tsp_m, ";"));
  } else {
    for (auto [name, value] : {std::pair<const char*, uint32_t>{"trials", o.trials},
                               {"n_min", o.n_min},
                               {"n_max", o.n_max},
                               {"n_step", o.n_step}}) {
      fields.push_back(absl::StrCat(name, "=", value));
    }
    for (auto [name, value] : {std::pair<const char*, double>{"u_min", o.u_min},
                               {"u_max", o.u_max},
                               {"side", o.side},
                               {"delta", o.delta},
                               {"delta_x", o.delta_x},
                               {"delta_y", o.delta_y},
                               {"kicks", o.kicks_per_point},
                               {"area_max", o.area_max},
                               {"area_min", o.area_min}}) {
      fields.push_back(absl::StrCat(name, "=", Exact(value)));
    }
    fields.push_back(absl::StrCat("seq_grec_passes=", o.seq_grec_max_passes));
    fields.push_back(absl::StrCat("pursuit=", f.pursuit));
  }
  return absl::StrCat("# evasion-shard ", absl::StrJoin(fields, " "), "\n");
}

// Written under a temporary name and renamed, so a reader that waits for all N files (the
// merge Job of deploy/k8s/experiment-job.yaml) never sees a half-written one.
absl::Status WriteShard(const Flags& f, const std::string& kind, const Shard& shard,
                        const std::string& body) {
  const std::string name = absl::StrCat(kind, ".shard-", shard.index, "-of-", shard.count, ".csv");
  const std::filesystem::path path = std::filesystem::path(f.out_dir) / name;
  const std::filesystem::path partial = path.string() + ".partial";
  if (absl::Status s = WriteOutput(partial.string(), HeaderLine(kind, shard, f) + body); !s.ok()) {
    return s;
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec)
    return absl::InternalError(
        absl::StrCat("cannot rename ", partial.string(), ": ", ec.message()));
  std::printf("wrote %s\n", path.string().c_str());
  return absl::OkStatus();
}

template <typename T>
absl::Status ParseField(const Header& h, const std::string& key, const std::string& file, T* out) {
  auto it = h.find(key);
  bool ok = it != h.end();
  if (ok) {
    if constexpr (std::is_same_v<T, double>) {
      ok = absl::SimpleAtod(it->second, out);
    } else {
      ok = absl::SimpleAtoi(it->second, out);
    }
  }
  if (!ok)
    return absl::InvalidArgumentError(
        absl::StrCat(file, ": header field ", key, " is missing or bad"));
  return absl::OkStatus();
}

// Reads the header back into the options the shard was run with.
absl::Status OptionsFromHeader(const Header& h, const std::string& file, Flags& f) {
  ExperimentOptions& o = f.options;
  absl::Status s = ParseField(h, "seed", file, &o.seed);
  if (h.at("kind") == "tsp") {
    if (s.ok()) s = ParseField(h, "kicks", file, &o.kicks_per_point);
    f.tsp_m.clear();
    auto it = h.find("m");
    if (s.ok() && it != h.end()) {
      for (absl::string_view m : absl::StrSplit(it->second, ';')) {
        std::size_t v = 0;
        if (!absl::SimpleAtoi(m, &v)) {
          return absl::InvalidArgumentError(absl::StrCat(file, ": header field m is bad"));
        }
        f.tsp_m.push_back(v);
      }
    }
    return s;
  }
  for (auto [key, out] : {std::pair<const char*, uint32_t*>{"trials", &o.trials},
                          {"n_min", &o.n_min},
                          {"n_max", &o.n_max},
                          {"n_step", &o.n_step}}) {
    if (s.ok()) s = ParseField(h, key, file, out);
  }
  for (auto [key, out] : {std::pair<const char*, double*>{"u_min", &o.u_min},
                          {"u_max", &o.u_max},
                          {"side", &o.side},
                          {"delta", &o.delta},
                          {"delta_x", &o.delta_x},
                          {"delta_y", &o.delta_y},
                          {"kicks", &o.kicks_per_point},
                          {"area_max", &o.area_max},
                          {"area_min", &o.area_min}}) {
    if (s.ok()) s = ParseField(h, key, file, out);
  }
  if (s.ok()) s = ParseField(h, "seq_grec_passes", file, &o.seq_grec_max_passes);
  if (s.ok()) {
    auto it = h.find("pursuit");
    if (it == h.end() || (it->second != "manhattan" && it->second != "euclidean")) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": header field pursuit is missing or bad"));
    }
    f.pursuit = it->second;
    o.pursuit = f.pursuit == "manhattan" ? Pursuit::kManhattan : Pursuit::kEuclidean;
  }
  return s;
}

// Splits "a,b,c" into exactly `want` fields, or says which line of which file is bad.
absl::StatusOr<std::vector<absl::string_view>> CsvFields(absl::string_view line, std::size_t want,
                                                         const std::string& where) {
  std::vector<absl::string_view> v = absl::StrSplit(line, ',');
  if (v.size() != want) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": want ", want, " comma-separated fields, got ", v.size()));
  }
  return v;
}

void AddCommon(CLI::App* cmd, Flags& f) {
  ExperimentOptions& o = f.options;
  cmd->add_option("--trials", o.trials, "Monte Carlo trials per n")->capture_default_str();
  cmd->add_option("--n-min", o.n_min, "smallest n")->capture_default_str();
  cmd->add_option("--n-max", o.n_max, "largest n")->capture_default_str();
  cmd->add_option("--n-step", o.n_step, "step between values of n")->capture_default_str();
  cmd->add_option("--u-min", o.u_min, "minimum evader speed")->capture_default_str();
  cmd->add_option("--u-max", o.u_max, "maximum evader speed")->capture_default_str();
  cmd->add_option("--side", o.side, "instances are uniform in [0, side]^2")->capture_default_str();
  cmd->add_option("--area", f.area, "area A of the square (sets --side to sqrt(A))");
  cmd->add_option("--seed", o.seed, "random seed; the same seed gives the same files")
      ->capture_default_str();
  cmd->add_option("--out-dir", f.out_dir, "directory for the CSV and SVG files")
      ->capture_default_str();
}

void WriteSims(const Flags& f, const std::vector<SimsRow>& rows) {
  ThrowIfError(Write(f, "sims.csv", SimsCsv(rows, f.options)));
  ThrowIfError(Write(f, "sims.svg", RenderSvg(SimsPlot(rows, f.options))));
  ThrowIfError(Write(f, "sims_ratio.svg", RenderSvg(SimsRatioPlot(rows, f.options))));
}

void WriteUpperBound(const Flags& f, const std::vector<UpperBoundRow>& rows) {
  ThrowIfError(Write(f, "upperbound.csv", UpperBoundCsv(rows, f.options)));
  ThrowIfError(Write(f, "upperbound.svg", RenderSvg(UpperBoundPlot(rows, f.options))));
}

absl::StatusOr<Shard> ShardOf(const Flags& f) {
  if (f.shard.empty()) return Shard{};
  return ParseShard(f.shard);
}

void RunSims(Flags& f) {
  ThrowIfError(Prepare(f));
  f.options.progress = MakeProgress("sims");
  const absl::StatusOr<Shard> shard = ShardOf(f);
  ThrowIfError(shard.status());
  absl::StatusOr<std::vector<SimsTrial>> trials = RunSimsTrials(f.options, *shard);
  ThrowIfError(trials.status());
  if (!f.shard.empty()) {
    CsvTable body("n,trial,seq_grec,random_sampling,greedy,exact,samples");
    for (const SimsTrial& t : *trials) {
      body.Row(t.n, t.trial, Exact(t.seq_grec), Exact(t.random_sampling), Exact(t.greedy),
               Exact(t.exact), t.samples);
    }
    ThrowIfError(WriteShard(f, "sims", *shard, body.text()));
    return;
  }
  absl::StatusOr<std::vector<SimsRow>> rows = SummariseSims(f.options, *std::move(trials));
  ThrowIfError(rows.status());
  WriteSims(f, *rows);
}

void RunUpperBound(Flags& f) {
  ThrowIfError(Prepare(f));
  f.options.progress = MakeProgress("upperbound");
  const absl::StatusOr<Shard> shard = ShardOf(f);
  ThrowIfError(shard.status());
  absl::StatusOr<std::vector<UpperBoundTrial>> trials = RunUpperBoundTrials(f.options, *shard);
  ThrowIfError(trials.status());
  if (!f.shard.empty()) {
    CsvTable body(
        "n,trial,n_max_random,random_nmax,at_star,at_argmax,max_rel_sim_gap,instance_bound");
    for (const UpperBoundTrial& t : *trials) {
      body.Row(t.n, t.trial, t.n_max_random, Exact(t.random_nmax), Exact(t.at_star),
               Exact(t.at_argmax), Exact(t.max_rel_sim_gap), Exact(t.instance_bound));
    }
    ThrowIfError(WriteShard(f, "upperbound", *shard, body.text()));
    return;
  }
  absl::StatusOr<std::vector<UpperBoundRow>> rows =
      SummariseUpperBound(f.options, *std::move(trials));
  ThrowIfError(rows.status());
  WriteUpperBound(f, *rows);
}

// The sims sweep for every (side, speed range) of --sides x --speeds: where SEQ_GREC beats
// RANDOM_SAMPLING and where GREEDY beats SEQ_GREC (docs/experiments.md, "Crossover").
void RunCrossover(Flags& f) {
  ThrowIfError(Prepare(f));
  std::vector<std::pair<double, double>> ranges;
  for (const std::string& text : f.speeds) {
    std::vector<std::string> parts = absl::StrSplit(text, ':');
    double lo = 0.0, hi = 0.0;
    if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &lo) || !absl::SimpleAtod(parts[1], &hi)) {
      ThrowIfError(absl::InvalidArgumentError(absl::StrCat(
          "--speeds values must look like U_MIN:U_MAX, e.g. 0.1:0.5 (got \"", text, "\")")));
    }
    if (absl::Status st = ValidateSpeedRange(lo, hi); !st.ok()) {
      ThrowIfError(absl::InvalidArgumentError(absl::StrCat("--speeds ", text, ": ", st.message())));
    }
    ranges.emplace_back(lo, hi);
  }
  if (ranges.empty() || f.sides.empty()) {
    ThrowIfError(absl::InvalidArgumentError("--speeds and --sides need at least one value"));
  }
  const Progress progress = MakeProgress("crossover");
  const std::size_t total = ranges.size() * f.sides.size();
  std::size_t done = 0;
  std::vector<CrossoverCell> cells;
  for (double side : f.sides) {
    for (auto [lo, hi] : ranges) {
      ExperimentOptions o = f.options;
      o.side = side;
      o.u_min = lo;
      o.u_max = hi;
      o.progress = nullptr;
      absl::StatusOr<std::vector<SimsRow>> rows = RunSimsExperiment(o);
      if (!rows.ok()) {
        ThrowIfError(absl::Status(
            rows.status().code(),
            absl::StrCat("side ", side, ", u in [", lo, ", ", hi, "]: ", rows.status().message())));
      }
      for (const SimsRow& r : *rows) cells.push_back({side, lo, hi, r});
      if (progress) progress(++done, total);
    }
  }
  ThrowIfError(Write(f, "crossover.csv", CrossoverCsv(cells, f.options)));
  ThrowIfError(Write(f, "crossover.svg", CrossoverSvg(cells, f.options)));
}

constexpr char kTspColumns[] =
    "m,kicks_per_point,greedy_per_sqrt_mA,final_per_sqrt_mA,seconds,improving_moves,kicks,"
    "lemma41_bound_per_sqrt_mA";

// EMHP quality and time on uniform points in the unit square (A = 1), free end, beside
// Lemma 4.1's bound sqrt(2 l h m) + h + 2.5 l (l = h = 1; EmhpLengthBound). A shard
// owns the entries of --m whose position i has shard.Owns(i); its file holds "i,<row>".
void RunTsp(Flags& f) {
  ThrowIfError(Prepare(f));
  const absl::StatusOr<Shard> shard = ShardOf(f);
  ThrowIfError(shard.status());
  CsvTable csv(f.shard.empty() ? kTspColumns : absl::StrCat("index,", kTspColumns));
  const Progress progress = MakeProgress("tsp");
  std::size_t done = 0, owned = 0;
  for (std::size_t i = 0; i < f.tsp_m.size(); ++i) owned += shard->Owns(i);
  for (std::size_t i = 0; i < f.tsp_m.size(); ++i) {
    const std::size_t m = f.tsp_m[i];
    if (m < 2 || m > 1'000'000) {
      ThrowIfError(absl::InvalidArgumentError(
          absl::StrCat("--m values must be in [2, 1000000] (got ", m, ")")));
    }
    if (!shard->Owns(i)) continue;
    std::mt19937_64 rng(f.options.seed + m);
    std::vector<Point> pts(m);
    for (Point& p : pts) {
      p.x = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      p.y = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    }
    EmhpOptions eo;
    eo.kicks_per_point = f.options.kicks_per_point;
    eo.max_kicks = std::max<std::size_t>(eo.max_kicks,
                                         static_cast<std::size_t>(f.options.kicks_per_point * m));
    eo.seed = f.options.seed;
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<EmhpPath> path = SolveEmhp(pts, eo);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ThrowIfError(path.status());
    const absl::StatusOr<double> bound = EmhpLengthBound(1.0, 1.0, m);
    ThrowIfError(bound.status());
    const double norm = std::sqrt(static_cast<double>(m));
    auto row = [&](auto... index) {
      csv.Row(index..., m, f.options.kicks_per_point,
              absl::StrFormat("%.5f", path->construction_length / norm),
              absl::StrFormat("%.5f", path->length / norm), absl::StrFormat("%.3f", seconds),
              path->improving_moves, path->kicks, absl::StrFormat("%.5f", *bound / norm));
    };
    if (f.shard.empty()) {
      row();
    } else {
      row(i);
    }
    if (progress) progress(++done, owned);
  }
  if (!f.shard.empty()) {
    ThrowIfError(WriteShard(f, "tsp", *shard, csv.text()));
    return;
  }
  ThrowIfError(Write(f, "tsp.csv", csv.text()));
}

struct ShardFile {
  std::string path;
  Header header;
  std::vector<absl::string_view> lines;  // after the header line and the column names
  std::string text;
};

absl::StatusOr<ShardFile> ReadShardFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadInput(path, "merge");
  if (!text.ok()) return text.status();
  ShardFile file;
  file.path = path;
  file.text = *std::move(text);
  std::vector<absl::string_view> lines = absl::StrSplit(file.text, '\n', absl::SkipEmpty());
  absl::string_view first = lines.empty() ? absl::string_view() : lines[0];
  if (!absl::ConsumePrefix(&first, "# evasion-shard ") || lines.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat(path,
                     ": not a shard file (want a first line \"# evasion-shard ...\" "
                     "from `evasion experiment ... --shard I/N`)"));
  }
  for (absl::string_view field : absl::StrSplit(first, ' ', absl::SkipEmpty())) {
    std::pair<std::string, std::string> kv = absl::StrSplit(field, absl::MaxSplits('=', 1));
    file.header[kv.first] = kv.second;
  }
  const std::string kind = file.header["kind"];
  if (kind != "sims" && kind != "upperbound" && kind != "tsp") {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": kind must be sims, upperbound or tsp (got \"", kind, "\")"));
  }
  file.lines.assign(lines.begin() + 2, lines.end());
  return file;
}

// Line `line` of `file.lines` as the shard file's own line number, for an error.
std::string Where(const ShardFile& file, std::size_t line) {
  return absl::StrCat(file.path, " line ", line + 3);
}

// Every line of every shard as a Trial of `fields` numbers, which `parse` reads (false:
// one is not a number).
template <class Trial, class Parse>
std::vector<Trial> ReadTrials(const std::vector<ShardFile>& files, std::size_t fields,
                              Parse parse) {
  std::vector<Trial> trials;
  for (const ShardFile& file : files) {
    for (std::size_t l = 0; l < file.lines.size(); ++l) {
      absl::StatusOr<std::vector<absl::string_view>> v =
          CsvFields(file.lines[l], fields, Where(file, l));
      ThrowIfError(v.status());
      Trial t;
      if (!parse(*v, &t)) {
        ThrowIfError(
            absl::InvalidArgumentError(absl::StrCat(Where(file, l), ": a field is not a number")));
      }
      trials.push_back(t);
    }
  }
  return trials;
}

void RunMerge(Flags& f, const std::vector<std::string>& paths) {
  ThrowIfError(Prepare(f));
  std::vector<ShardFile> files;
  for (const std::string& p : paths) {
    absl::StatusOr<ShardFile> file = ReadShardFile(p);
    ThrowIfError(file.status());
    files.push_back(*std::move(file));
  }
  // The same sweep: every header field but the index agrees with the first file's.
  Header common = files[0].header;
  common.erase("index");
  Shard shard;
  if (!absl::SimpleAtoi(common["count"], &shard.count) || shard.Validate().ok() == false) {
    ThrowIfError(absl::InvalidArgumentError(
        absl::StrCat(files[0].path, ": header field count is missing or bad")));
  }
  std::vector<const ShardFile*> by_index(shard.count, nullptr);
  for (const ShardFile& file : files) {
    Header h = file.header;
    if (!absl::SimpleAtoi(h["index"], &shard.index) || !shard.Validate().ok()) {
      ThrowIfError(absl::InvalidArgumentError(
          absl::StrCat(file.path, ": header field index is missing or not < count ", shard.count)));
    }
    h.erase("index");
    if (h != common) {
      ThrowIfError(absl::InvalidArgumentError(
          absl::StrCat(file.path, ": not from the same sweep as ", files[0].path,
                       " (the header fields other than index differ)")));
    }
    if (by_index[shard.index] != nullptr) {
      ThrowIfError(absl::InvalidArgumentError(absl::StrCat(
          file.path, ": shard ", shard.index, " is also in ", by_index[shard.index]->path)));
    }
    by_index[shard.index] = &file;
  }
  for (uint32_t i = 0; i < shard.count; ++i) {
    if (by_index[i] == nullptr) {
      ThrowIfError(absl::InvalidArgumentError(
          absl::StrCat("merge: shard ", i, " of ", shard.count, " is missing")));
    }
  }
  ThrowIfError(OptionsFromHeader(common, files[0].path, f));
  const std::string& kind = common["kind"];
  if (kind == "sims") {
    std::vector<SimsTrial> trials =
        ReadTrials<SimsTrial>(files, 7, [](const std::vector<absl::string_view>& v, SimsTrial* t) {
          return absl::SimpleAtoi(v[0], &t->n) && absl::SimpleAtoi(v[1], &t->trial) &&
                 absl::SimpleAtod(v[2], &t->seq_grec) &&
                 absl::SimpleAtod(v[3], &t->random_sampling) &&
                 absl::SimpleAtod(v[4], &t->greedy) && absl::SimpleAtod(v[5], &t->exact) &&
                 absl::SimpleAtoi(v[6], &t->samples);
        });
    absl::StatusOr<std::vector<SimsRow>> rows = SummariseSims(f.options, std::move(trials));
    ThrowIfError(rows.status());
    WriteSims(f, *rows);
  } else if (kind == "upperbound") {
    std::vector<UpperBoundTrial> trials = ReadTrials<UpperBoundTrial>(
        files, 8, [](const std::vector<absl::string_view>& v, UpperBoundTrial* t) {
          return absl::SimpleAtoi(v[0], &t->n) && absl::SimpleAtoi(v[1], &t->trial) &&
                 absl::SimpleAtoi(v[2], &t->n_max_random) &&
                 absl::SimpleAtod(v[3], &t->random_nmax) && absl::SimpleAtod(v[4], &t->at_star) &&
                 absl::SimpleAtod(v[5], &t->at_argmax) &&
                 absl::SimpleAtod(v[6], &t->max_rel_sim_gap) &&
                 absl::SimpleAtod(v[7], &t->instance_bound);
        });
    absl::StatusOr<std::vector<UpperBoundRow>> rows =
        SummariseUpperBound(f.options, std::move(trials));
    ThrowIfError(rows.status());
    WriteUpperBound(f, *rows);
  } else {
    // tsp: one row per position of --m, from the shard that owns it.
    std::vector<absl::string_view> rows(f.tsp_m.size());
    std::vector<bool> seen(f.tsp_m.size(), false);
    for (const ShardFile& file : files) {
      for (std::size_t l = 0; l < file.lines.size(); ++l) {
        std::pair<absl::string_view, absl::string_view> kv =
            absl::StrSplit(file.lines[l], absl::MaxSplits(',', 1));
        std::size_t i = 0;
        if (!absl::SimpleAtoi(kv.first, &i) || i >= rows.size() || seen[i]) {
          ThrowIfError(absl::InvalidArgumentError(
              absl::StrCat(Where(file, l), ": the index must be a position of m, once (got \"",
                           kv.first, "\")")));
        }
        seen[i] = true;
        rows[i] = kv.second;
      }
    }
    CsvTable csv(kTspColumns);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!seen[i]) {
        ThrowIfError(absl::InvalidArgumentError(
            absl::StrCat("merge: tsp row ", i, " (m=", f.tsp_m[i], ") is missing")));
      }
      csv.Row(rows[i]);
    }
    ThrowIfError(Write(f, "tsp.csv", csv.text()));
  }
}

}  // namespace

void RegisterExperimentCommands(CLI::App& app) {
  static Flags sims, bound, tsp, plan, crossover;
  CLI::App* exp =
      app.add_subcommand("experiment", "the paper's Monte Carlo experiments, as CSV + SVG files");
  exp->require_subcommand(1);

  CLI::App* s = exp->add_subcommand(
      "sims", "mean total time of SEQ_GREC vs RANDOM_SAMPLING (+ GREEDY, EXACT) per n");
  AddCommon(s, sims);
  s->add_option("--delta", sims.options.delta,
                "RANDOM_SAMPLING confidence parameter (samples: ceil(10 n ln(2/delta)))")
      ->capture_default_str();
  s->add_option("--pursuit", sims.pursuit,
                "manhattan | euclidean (the paper's is manhattan; under euclidean EXACT is "
                "the optimum over extreme speeds only)")
      ->capture_default_str();
  s->add_option("--seq-grec-passes", sims.options.seq_grec_max_passes,
                "SEQ_GREC's maximum cooperation passes (the paper's two iterations)")
      ->capture_default_str();
  s->add_option("--shard", sims.shard,
                "compute only shard I of N (I/N, 0-based) into sims.shard-I-of-N.csv; "
                "join the shards with `experiment merge`");
  s->callback([] { RunSims(sims); });

  crossover.options.n_max = 40;
  CLI::App* x =
      exp->add_subcommand("crossover",
                          "the sims sweep over speed ranges and sides: where SEQ_GREC beats "
                          "RANDOM_SAMPLING, where GREEDY beats SEQ_GREC (crossover.csv, .svg)");
  x->add_option("--speeds", crossover.speeds, "speed ranges U_MIN:U_MAX")->capture_default_str();
  x->add_option("--sides", crossover.sides,
                "sides of the square (the model is scale-invariant: every side gives the same "
                "cells)")
      ->capture_default_str();
  x->add_option("--trials", crossover.options.trials, "Monte Carlo trials per cell")
      ->capture_default_str();
  x->add_option("--n-min", crossover.options.n_min, "smallest n")->capture_default_str();
  x->add_option("--n-max", crossover.options.n_max, "largest n")->capture_default_str();
  x->add_option("--n-step", crossover.options.n_step, "step between values of n")
      ->capture_default_str();
  x->add_option("--delta", crossover.options.delta, "RANDOM_SAMPLING confidence parameter")
      ->capture_default_str();
  x->add_option("--pursuit", crossover.pursuit, "manhattan | euclidean")->capture_default_str();
  x->add_option("--seq-grec-passes", crossover.options.seq_grec_max_passes,
                "SEQ_GREC's maximum cooperation passes")
      ->capture_default_str();
  x->add_option("--seed", crossover.options.seed, "random seed")->capture_default_str();
  x->add_option("--out-dir", crossover.out_dir, "directory for crossover.csv and .svg")
      ->capture_default_str();
  x->callback([] { RunCrossover(crossover); });

  bound.options.n_min = 10;
  bound.options.n_max = 100;
  bound.options.n_step = 10;
  CLI::App* u = exp->add_subcommand(
      "upperbound", "capture-tour time with n_max uniform at random vs the upper bound");
  AddCommon(u, bound);
  u->add_option("--delta-x", bound.options.delta_x, "the theorem's Delta x")->capture_default_str();
  u->add_option("--delta-y", bound.options.delta_y, "the theorem's Delta y")->capture_default_str();
  u->add_option("--area-max", bound.options.area_max,
                "the theorem's A_max for the fixed-choice bound (0: side^2)")
      ->capture_default_str();
  u->add_option("--area-min", bound.options.area_min,
                "the theorem's A_min for the fixed-choice bound (0: side^2)")
      ->capture_default_str();
  u->add_option("--kicks", bound.options.kicks_per_point, "EMHP kicks per point")
      ->capture_default_str();
  u->add_option("--shard", bound.shard,
                "compute only shard I of N (I/N) into upperbound.shard-I-of-N.csv");
  u->callback([] { RunUpperBound(bound); });

  CLI::App* t = exp->add_subcommand(
      "tsp", "EMHP heuristic: length / sqrt(m A) and time on uniform points (A = 1)");
  t->add_option("--m", tsp.tsp_m, "numbers of points")->capture_default_str();
  t->add_option("--kicks", tsp.options.kicks_per_point, "kicks per point")->capture_default_str();
  t->add_option("--seed", tsp.options.seed, "random seed")->capture_default_str();
  t->add_option("--out-dir", tsp.out_dir, "directory for tsp.csv")->capture_default_str();
  t->add_option("--shard", tsp.shard, "compute only shard I of N (I/N) into tsp.shard-I-of-N.csv");
  t->callback([] { RunTsp(tsp); });

  static Flags merge;
  static std::vector<std::string> merge_files;
  CLI::App* mg = exp->add_subcommand(
      "merge", "join the shard files of one sweep into the files the unsharded run writes");
  mg->add_option("files", merge_files, "every shard file of the sweep (any order)")->required();
  mg->add_option("--out-dir", merge.out_dir, "directory for the merged CSV and SVG files")
      ->capture_default_str();
  mg->callback([] { RunMerge(merge, merge_files); });
  plan.options.u_min = 0.2;
  plan.options.u_max = 0.5;
  plan.options.side = 100.0;
  CLI::App* pl =
      exp->add_subcommand("plan",
                          "PlanCapture: savings over the given and nearest-neighbour orders; "
                          "HEURISTIC vs EXACT");
  pl->add_option("--n", plan.plan_n, "numbers of evaders for the savings table")
      ->capture_default_str();
  pl->add_option("--spreads", plan.plan_spreads, "values of u_max - u_min (from --u-min)")
      ->capture_default_str();
  pl->add_option("--quality-n", plan.quality_n, "numbers of evaders for HEURISTIC vs EXACT")
      ->capture_default_str();
  pl->add_option("--trials", plan.plan_trials, "instances per row")->capture_default_str();
  pl->add_option("--u-min", plan.options.u_min, "minimum evader speed")->capture_default_str();
  pl->add_option("--u-max", plan.options.u_max, "maximum speed of the quality table")
      ->capture_default_str();
  pl->add_option("--side", plan.options.side, "instances are uniform in [0, side]^2")
      ->capture_default_str();
  pl->add_option("--seed", plan.options.seed, "random seed")->capture_default_str();
  pl->add_option("--out-dir", plan.out_dir, "directory for plan.csv, plan_quality.csv, plan.svg")
      ->capture_default_str();
  pl->callback([] { RunPlan(plan); });
}

}  // namespace evasion::cli
