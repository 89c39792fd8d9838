#!/usr/bin/python3
"""Regenerates every committed figure and table under docs/figures/ and the numbers the
docs quote from them; with --check, verifies instead of writing (scripts/figures.sh).

Sources, all seeded and deterministic:
  * `evasion experiment sims|upperbound|tsp|plan` and `evasion generate|render` (JOBS);
  * the `[ counts ]` / `[ example ]` lines of closed_form_test (docs/paper-notes.md's
    counts), kept as docs/figures/closed_form_counts.txt.
Quoted numbers: CLAIMS lists (doc file, text template, value per placeholder). Without
--check the templates' numbers are rewritten in the docs; with --check each must equal the
value computed from the committed CSVs, which themselves must equal a fresh run.
Timing columns (seconds) are measurements: they are written, never compared.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = REPO  # where docs/ is read and written (--root; the drift test uses a copy)
FIG = os.path.join(ROOT, "docs", "figures")


class Failure(Exception):
    pass


def evasion_cli(evasion, argv, timeout, what, stdin=None):
    r = subprocess.run([evasion] + argv, capture_output=True, text=True, timeout=timeout,
                       input=stdin)
    if r.returncode != 0:
        raise Failure(f"{what}: `evasion {' '.join(argv)}` exited {r.returncode}: "
                      f"{r.stderr.strip()}")
    return r.stdout


# docs/upper-bound.md's table of n_max* against the true argmax (A = 100, Δx = Δy = 0).
UB_TABLE_U = ((0.1, 0.5), (0.2, 0.8), (0.5, 0.9), (0.1, 0.9))
UB_TABLE_N = (10, 1000, 100000)


def upperbound_table(evasion, out, timeout):
    lines = ["u_min,u_max,n,n_max_star,n_max_star_real,bound,n_max_argmax,bound_argmax"]
    for u_min, u_max in UB_TABLE_U:
        for n in UB_TABLE_N:
            request = json.dumps({"n": n, "u_min": u_min, "u_max": u_max, "area": 100})
            r = json.loads(evasion_cli(evasion, ["upper-bound", "--input", "-"], timeout,
                                       "upperbound_table", stdin=request))
            lines.append(f"{u_min},{u_max},{n},{r['n_max_star']},{r['n_max_star_real']:.6f},"
                         f"{r['bound']:.6f},{r['n_max_argmax']},{r['bound_argmax']:.6f}")
    with open(os.path.join(out, "upperbound_table.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


# docs/experiments.md's range of n per speed range: the first evader at which EXACT's total
# leaves the range of double (the OUT_OF_RANGE error names it), on seeded instances of
# RANGE_N evaders uniform in [0, 10]^2. evaders[K] overflows, so n <= K evaders are answered.
RANGE_U = ((0.01, 0.99), (0.1, 0.9), (0.2, 0.8), (0.5, 0.9), (0.1, 0.5), (0.4, 0.6),
           (0.2, 0.3), (0.05, 0.1))
RANGE_N = 20000
RANGE_SEEDS = (1, 2, 3)


def range_table(evasion, out, timeout, seeds=RANGE_SEEDS, ranges=RANGE_U):
    lines = ["u_min,u_max,side,seed,overflow_at_evader"]
    for u_min, u_max in ranges:
        for seed in seeds:
            request = json.loads(evasion_cli(evasion, [
                "generate", "--n", str(RANGE_N), "--seed", str(seed), "--side", "10",
                "--u-min", str(u_min), "--u-max", str(u_max), "--algorithm", "exact",
                "--out", "-"], timeout, "range_table"))
            request["include_intercepts"] = False
            r = subprocess.run([evasion, "strategy", "--input", "-"], capture_output=True,
                               text=True, timeout=timeout, input=json.dumps(request))
            m = re.search(r"at evader (\d+) \(evaders\[", r.stderr)
            if r.returncode == 0 or not m:
                raise Failure(f"range_table: u in [{u_min}, {u_max}] seed {seed}: want "
                              f"OUT_OF_RANGE naming the evader below n = {RANGE_N}, got exit "
                              f"{r.returncode}: {r.stderr.strip()[:200]}")
            lines.append(f"{u_min},{u_max},10,{seed},{m.group(1)}")
    with open(os.path.join(out, "range.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


# ---- What produces each committed file ------------------------------------------------
# argv lists: "{out}" is the output directory, "{tmp}" a scratch directory, "{fig}" the
# committed docs/figures (inputs only). `quick` replaces `cmds` under --quick (CI): a
# subset of the rows (every (n, trial), m, or plan row has its own seed, so a row does not
# depend on which other rows are run); the committed file must contain those rows exactly.
# quick=SKIP: not run under --quick (tsp_kicks10: 15-20 s for the same code as tsp).
SKIP = []


class Job:
    def __init__(self, name, cmds, files, quick=None, rename=None, py=None, py_quick=None):
        self.name, self.cmds, self.files = name, cmds, files
        self.quick, self.rename = quick, rename or {}
        self.py = py  # a function (evasion, out_dir, timeout) run after cmds
        self.py_quick = py_quick  # replaces py under --quick (a subset of the rows)

    def subset(self, quick):
        return quick and bool(self.quick or self.py_quick)


JOBS = [
    Job("sims", [["experiment", "sims", "--n-max", "40", "--out-dir", "{out}"]],
        ["sims.csv", "sims.svg", "sims_ratio.svg"]),
    Job("upperbound",
        [["experiment", "upperbound", "--n-min", "10", "--n-max", "200", "--n-step", "10",
          "--out-dir", "{out}"]],
        ["upperbound.csv", "upperbound.svg"],
        quick=[["experiment", "upperbound", "--n-min", "10", "--n-max", "30", "--n-step", "10",
                "--out-dir", "{out}"]]),
    Job("tsp", [["experiment", "tsp", "--m", "1000", "10000", "100000", "--kicks", "1",
                 "--out-dir", "{out}"]],
        ["tsp.csv"],
        quick=[["experiment", "tsp", "--m", "1000", "10000", "--kicks", "1",
                "--out-dir", "{out}"]]),
    Job("tsp_kicks10", [["experiment", "tsp", "--m", "10000", "100000", "--kicks", "10",
                         "--out-dir", "{out}"]],
        ["tsp_kicks10.csv"], rename={"tsp.csv": "tsp_kicks10.csv"}, quick=SKIP),
    Job("plan", [["experiment", "plan", "--out-dir", "{out}"]],
        ["plan.csv", "plan_quality.csv", "plan.svg"],
        quick=[["experiment", "plan", "--n", "5", "10", "--quality-n", "9",
                "--out-dir", "{out}"]]),
    Job("crossover", [["experiment", "crossover", "--out-dir", "{out}"]],
        ["crossover.csv", "crossover.svg"],
        quick=[["experiment", "crossover", "--speeds", "0.1:0.5", "0.4:0.6", "--n-max", "12",
                "--out-dir", "{out}"]]),
    Job("upperbound_table", [], ["upperbound_table.csv"], py=upperbound_table),
    # The paper's Fig. 2 (docs/paper-notes.md, "Two-evader cooperation").
    Job("fig2", [["render", "--figure", "fig2", "--out", "{out}/fig2.svg"]], ["fig2.svg"]),
    Job("range", [], ["range.csv"], py=range_table,
        py_quick=lambda e, o, t: range_table(e, o, t, seeds=(1,), ranges=RANGE_U[:2])),
    # docs/cli.md's render examples; cli-render-plan.json is a hand-written input.
    Job("render",
        [["generate", "--n", "12", "--seed", "7", "--side", "20", "--u-min", "0.1", "--u-max",
          "0.5", "--out", "{tmp}/g12.json"],
         ["render", "--input", "{tmp}/g12.json", "--out", "{out}/cli-render.svg"],
         ["render", "--input", "{tmp}/g12.json", "--out", "{out}/cli-render-symlog.svg",
          "--y-scale", "symlog"],
         ["render", "--input", "{fig}/cli-render-plan.json", "--out", "{out}/cli-render-plan.svg"]],
        ["cli-render.svg", "cli-render-symlog.svg", "cli-render-plan.svg"]),
]
COUNTS_FILE = "closed_form_counts.txt"

# Row keys and measured (never compared) columns of each CSV.
KEYS = {"sims.csv": ("n",), "upperbound.csv": ("n",), "tsp.csv": ("m",),
        "tsp_kicks10.csv": ("m",), "plan.csv": ("n", "u_max"),
        "plan_quality.csv": ("n", "pursuers"),
        "upperbound_table.csv": ("u_min", "u_max", "n"),
        "range.csv": ("u_min", "u_max", "seed"),
        "crossover.csv": ("side", "u_min", "u_max", "n")}
TIMING = {"tsp.csv": ("seconds",), "tsp_kicks10.csv": ("seconds",), "plan.csv": ("mean_seconds",)}


def run_jobs(evasion, closed_form_test, out, quick, timeout, selected):
    tmp = tempfile.mkdtemp(prefix="figures-scratch-")
    try:
        for job in JOBS:
            if job.name not in selected or (quick and job.quick is SKIP):
                continue
            cmds = job.quick if (quick and job.quick) else job.cmds
            jobdir = os.path.join(tmp, job.name)
            os.makedirs(jobdir)
            start = time.monotonic()
            for argv in cmds:
                argv = [a.format(out=jobdir, tmp=tmp, fig=FIG) for a in argv]
                evasion_cli(evasion, argv, timeout, job.name)
            py = job.py_quick if (quick and job.py_quick) else job.py
            if py:
                py(evasion, jobdir, timeout)
            for name in os.listdir(jobdir):
                dest = job.rename.get(name, name)
                if dest in job.files:
                    shutil.move(os.path.join(jobdir, name), os.path.join(out, dest))
            missing = [f for f in job.files if not os.path.exists(os.path.join(out, f))]
            if missing:
                raise Failure(f"{job.name}: did not write {', '.join(missing)}")
            print(f"figures: {job.name}: {time.monotonic() - start:.1f} s", file=sys.stderr)
        if "counts" not in selected:
            return
        start = time.monotonic()
        r = subprocess.run([closed_form_test], capture_output=True, text=True, timeout=timeout)
        if r.returncode != 0:
            raise Failure(f"{closed_form_test} exited {r.returncode}:\n{r.stdout[-2000:]}")
        lines = [l for l in r.stdout.splitlines() if re.match(r"\[ (counts|example) \]", l)]
        with open(os.path.join(out, COUNTS_FILE), "w") as f:
            f.write("# The [ counts ] and [ example ] lines of closed_form_test "
                    "(docs/paper-notes.md); scripts/figures.sh writes this file.\n")
            f.write("\n".join(lines) + "\n")
        print(f"figures: closed_form_test: {time.monotonic() - start:.1f} s", file=sys.stderr)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# ---- Comparing a fresh run with the committed files -----------------------------------

def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def compare_csv(name, fresh_path, committed_path, full):
    fresh, committed = read_csv(fresh_path), read_csv(committed_path)
    with open(fresh_path) as f:
        fresh_header = f.readline().strip()
    with open(committed_path) as f:
        committed_header = f.readline().strip()
    errors = []
    if fresh_header != committed_header:
        return [f"docs/figures/{name}: header is `{committed_header}`, the code writes "
                f"`{fresh_header}`"]
    keys, timing = KEYS[name], TIMING.get(name, ())
    index = {tuple(r[k] for k in keys): (i + 2, r) for i, r in enumerate(committed)}
    for row in fresh:
        key = tuple(row[k] for k in keys)
        label = ", ".join(f"{k}={v}" for k, v in zip(keys, key))
        if key not in index:
            errors.append(f"docs/figures/{name}: no row {label} (the code writes one)")
            continue
        line, old = index[key]
        for col, value in row.items():
            if col not in timing and old[col] != value:
                errors.append(f"docs/figures/{name} line {line} ({label}) column {col}: "
                              f"committed {old[col]}, the code gives {value}")
    if full and len(fresh) != len(committed):
        fresh_keys = {tuple(r[k] for k in keys) for r in fresh}
        extra = [k for k in index if k not in fresh_keys]
        errors.append(f"docs/figures/{name}: rows {extra} are not written by the code")
    return errors


def compare_all(out, full, selected):
    errors = []
    for job in JOBS:
        if job.name not in selected or (not full and job.quick is SKIP):
            continue
        if job.subset(not full):
            names = [f for f in job.files if f.endswith(".csv")]
        else:
            names = job.files
        for name in names:
            fresh, committed = os.path.join(out, name), os.path.join(FIG, name)
            if not os.path.exists(committed):
                errors.append(f"docs/figures/{name}: missing (the code writes it)")
            elif name.endswith(".csv"):
                errors.extend(compare_csv(name, fresh, committed, not job.subset(not full)))
            elif open(fresh, "rb").read() != open(committed, "rb").read():
                errors.append(f"docs/figures/{name}: differs from what the code draws "
                              f"(regenerate with scripts/figures.sh)")
    if "counts" not in selected:
        return errors
    fresh, committed = os.path.join(out, COUNTS_FILE), os.path.join(FIG, COUNTS_FILE)
    old = open(committed).read().splitlines() if os.path.exists(committed) else []
    new = open(fresh).read().splitlines()
    for i in range(max(len(old), len(new))):
        a = old[i] if i < len(old) else "<missing>"
        b = new[i] if i < len(new) else "<missing>"
        if a != b:
            errors.append(f"docs/figures/{COUNTS_FILE} line {i + 1}: committed `{a}`, "
                          f"closed_form_test prints `{b}`")
    return errors


# ---- Numbers quoted in the docs --------------------------------------------------------
# A value is (function of the data -> number or text, formatter, where it comes from).

class Data:
    def __init__(self, folder):
        self.folder = folder
        self.csv = {}
        for name in KEYS:
            self.csv[name] = read_csv(os.path.join(folder, name))
        self.counts = open(os.path.join(folder, COUNTS_FILE)).read()

    def row(self, name, **key):
        for r in self.csv[name]:
            if all(r[k] == str(v) for k, v in key.items()):
                return r
        raise Failure(f"docs/figures/{name}: no row {key}")

    def cell(self, name, col, **key):
        return float(self.row(name, **key)[col])

    def count(self, pattern, group=1):
        m = re.search(pattern, self.counts)
        if not m:
            raise Failure(f"docs/figures/{COUNTS_FILE}: no line matches /{pattern}/")
        return m.group(group)


def fixed(d):
    return lambda x: f"{x:.{d}f}"


def pct(d):
    return lambda x: f"{100 * x:.{d}f}"


def thousands(x):
    return f"{int(x):,}"


def sci(x):
    e = int(math.floor(math.log10(abs(x))))
    return f"{x / 10 ** e:.1f}·10^{e}"


def text(x):
    return str(x)


class V:
    def __init__(self, fn, fmt, source):
        self.fn, self.fmt, self.source = fn, fmt, source


def cell(name, col, fmt, **key):
    label = ", ".join(f"{k}={v}" for k, v in key.items())
    return V(lambda d: d.cell(name, col, **key), fmt, f"{name} ({label}) column {col}")


def ratio(name, num, den, fmt, **key):
    label = ", ".join(f"{k}={v}" for k, v in key.items())
    return V(lambda d: d.cell(name, num, **key) / d.cell(name, den, **key), fmt,
             f"{name} ({label}) {num} / {den}")


def number(t):
    return int(t) if re.fullmatch(r"\d+", t) else float(t)


def count(pattern, group=1, fmt=thousands, label=None):
    label = label or f"/{pattern}/ group {group}"
    return V(lambda d: number(d.count(pattern, group)), fmt, f"{COUNTS_FILE} {label}")


def sims_rows(d):
    return [r for r in d.csv["sims.csv"]]


def sims_ratio(r, alg):
    return float(r[f"{alg}_mean"]) / float(r["exact_mean"])


def rs_all_optimal_up_to(d):
    best = 0
    for r in sims_rows(d):
        if r["trials_random_sampling_optimal"] != "50":
            break
        best = int(r["n"])
    return best


def seq_beats_rs_from(d):
    for r in sims_rows(d):
        if float(r["seq_grec_mean"]) > float(r["random_sampling_mean"]):
            return int(r["n"])
    return 0


def greedy_ahead(d):
    return [r for r in sims_rows(d) if float(r["greedy_mean"]) > float(r["seq_grec_mean"])]


def ub_ratio_range(d):
    rs = [float(r["bound_star"]) / float(r["random_mean"]) for r in d.csv["upperbound.csv"]]
    return f"{min(rs):.2f}–{max(rs):.2f}"


RS_UP_TO = V(rs_all_optimal_up_to, text, "sims.csv: largest n up to which "
             "trials_random_sampling_optimal = 50 in every row")

EXP = "docs/experiments.md"
PN = "docs/paper-notes.md"
UB = "docs/upper-bound.md"

CLAIMS = [
    # docs/experiments.md, the paper's Fig. 3
    (EXP, "the mean optimum goes\n  from {a} at n = 2 to {b} at n = 40",
     {"a": cell("sims.csv", "exact_mean", fixed(0), n=2),
      "b": cell("sims.csv", "exact_mean", sci, n=40)}),
    (EXP, "for n ≤ {k} it found the optimum in 50/50 trials (2^n ≤ {p} assignments against "
          "{s0}–{s1} samples)",
     {"k": RS_UP_TO,
      "p": V(lambda d: 2 ** rs_all_optimal_up_to(d), text, "2^n at that n"),
      "s0": cell("sims.csv", "samples", fixed(0), n=2),
      "s1": V(lambda d: d.cell("sims.csv", "samples", n=rs_all_optimal_up_to(d)), fixed(0),
              "sims.csv samples at that n")}),
    (EXP, "SEQ_GREC found it in {a}/50 (n = 4) and {b}/50\n  (n = 6) and averages {c}% and "
          "{e}% of the optimum",
     {"a": cell("sims.csv", "trials_seq_grec_optimal", fixed(0), n=4),
      "b": cell("sims.csv", "trials_seq_grec_optimal", fixed(0), n=6),
      "c": ratio("sims.csv", "seq_grec_mean", "exact_mean", pct(1), n=4),
      "e": ratio("sims.csv", "seq_grec_mean", "exact_mean", pct(1), n=6)}),
    (EXP, "SEQ_GREC wins from n = {k} on",
     {"k": V(seq_beats_rs_from, text, "sims.csv: smallest n with seq_grec_mean > "
             "random_sampling_mean")}),
    (EXP, "({a}% of the optimum at n = 10, {b}% at n = 20, {c}% at n = 40)",
     {"a": ratio("sims.csv", "random_sampling_mean", "exact_mean", pct(1), n=10),
      "b": ratio("sims.csv", "random_sampling_mean", "exact_mean", pct(1), n=20),
      "c": ratio("sims.csv", "random_sampling_mean", "exact_mean", pct(1), n=40)}),
    (EXP, "SEQ_GREC stays within {w}% of the optimum on average for all n ({lo}%–{hi}%), and "
          "from n = 8\n  on reaches it in {t0}–{t1} of 50 trials",
     {"w": V(lambda d: 1 - min(sims_ratio(r, "seq_grec") for r in sims_rows(d)), pct(1),
             "sims.csv: 1 - min seq_grec_mean / exact_mean"),
      "lo": V(lambda d: min(sims_ratio(r, "seq_grec") for r in sims_rows(d)), pct(1),
              "sims.csv: min seq_grec_mean / exact_mean"),
      "hi": V(lambda d: max(sims_ratio(r, "seq_grec") for r in sims_rows(d)), pct(0),
              "sims.csv: max seq_grec_mean / exact_mean"),
      "t0": V(lambda d: min(int(r["trials_seq_grec_optimal"]) for r in sims_rows(d)
                            if int(r["n"]) >= 8), text,
              "sims.csv: min trials_seq_grec_optimal, n >= 8"),
      "t1": V(lambda d: max(int(r["trials_seq_grec_optimal"]) for r in sims_rows(d)
                            if int(r["n"]) >= 8), text,
              "sims.csv: max trials_seq_grec_optimal, n >= 8")}),
    (EXP, "is close behind\n  ({lo}%–{hi}%)",
     {"lo": V(lambda d: min(sims_ratio(r, "greedy") for r in sims_rows(d)), pct(1),
              "sims.csv: min greedy_mean / exact_mean"),
      "hi": V(lambda d: max(sims_ratio(r, "greedy") for r in sims_rows(d)), pct(1),
              "sims.csv: max greedy_mean / exact_mean")}),
    (EXP, "slightly better than SEQ_GREC on average at n = {ns} ({pairs})",
     {"ns": V(lambda d: ", ".join(r["n"] for r in greedy_ahead(d)), text,
              "sims.csv: the n with greedy_mean > seq_grec_mean"),
      "pairs": V(lambda d: ", ".join(f"{100 * sims_ratio(r, 'greedy'):.1f}% vs "
                                     f"{100 * sims_ratio(r, 'seq_grec'):.1f}%"
                                     for r in greedy_ahead(d)), text,
                 "sims.csv: greedy and seq_grec over exact at those n")}),
    # docs/experiments.md, the paper's Fig. 4
    (EXP, "at n = 100, {a} ± {b} against {c}; at n = 200, {d} ± {e} against {f}",
     {"a": cell("upperbound.csv", "random_mean", fixed(1), n=100),
      "b": cell("upperbound.csv", "random_sd", fixed(1), n=100),
      "c": cell("upperbound.csv", "bound_star", fixed(1), n=100),
      "d": cell("upperbound.csv", "random_mean", fixed(1), n=200),
      "e": cell("upperbound.csv", "random_sd", fixed(1), n=200),
      "f": cell("upperbound.csv", "bound_star", fixed(1), n=200)}),
    (EXP, "The bound at n_max* is {r} times the measured tours",
     {"r": V(ub_ratio_range, text, "upperbound.csv: bound_star / random_mean, all n")}),
    (EXP, "its tours ({a} ± {b} at\n  n = 200) are *shorter* than with random n_max ({c})",
     {"a": cell("upperbound.csv", "star_tour_mean", fixed(1), n=200),
      "b": cell("upperbound.csv", "star_tour_sd", fixed(1), n=200),
      "c": cell("upperbound.csv", "random_mean", fixed(1), n=200)}),
    (EXP, "Choosing the bound's true argmax\n  does ({a} ± {b}), and the bound at the argmax "
          "({c}) is {g}% above the bound at n_max*\n  ({e})",
     {"a": cell("upperbound.csv", "argmax_tour_mean", fixed(1), n=200),
      "b": cell("upperbound.csv", "argmax_tour_sd", fixed(1), n=200),
      "c": cell("upperbound.csv", "bound_argmax", fixed(1), n=200),
      "g": V(lambda d: d.cell("upperbound.csv", "bound_argmax", n=200)
             / d.cell("upperbound.csv", "bound_star", n=200) - 1, pct(0),
             "upperbound.csv (n=200) bound_argmax / bound_star - 1"),
      "e": cell("upperbound.csv", "bound_star", fixed(1), n=200)}),
    (EXP, "to ≤ {g} relative, column\n`max_rel_sim_gap`",
     {"g": V(lambda d: max(float(r["max_rel_sim_gap"]) for r in d.csv["upperbound.csv"]),
             lambda x: f"{x:.1e}", "upperbound.csv: max max_rel_sim_gap")}),
    (EXP, "moves the evaders' tour at n = 200 from {a} (random n_max)\n  to {b} (n_max*) or "
          "{c} (argmax), while the bound is {d} to {e}",
     {"a": cell("upperbound.csv", "random_mean", fixed(1), n=200),
      "b": cell("upperbound.csv", "star_tour_mean", fixed(1), n=200),
      "c": cell("upperbound.csv", "argmax_tour_mean", fixed(1), n=200),
      "d": cell("upperbound.csv", "bound_star", fixed(1), n=200),
      "e": cell("upperbound.csv", "bound_argmax", fixed(1), n=200)}),
    (EXP, "{a} times the tour at n = 10 and {b} at n = 200 ({c} against\n  {d})",
     {"a": ratio("upperbound.csv", "instance_bound_mean", "random_mean", fixed(2), n=10),
      "b": ratio("upperbound.csv", "instance_bound_mean", "random_mean", fixed(2), n=200),
      "c": cell("upperbound.csv", "instance_bound_mean", fixed(1), n=200),
      "d": cell("upperbound.csv", "random_mean", fixed(1), n=200)}),
    (EXP, "at n = 10, {a} of 50 tours took longer\n  than their own bound (none from n = {b} on)",
     {"a": cell("upperbound.csv", "trials_over_instance_bound", fixed(0), n=10),
      "b": V(lambda d: min(int(r["n"]) for r in d.csv["upperbound.csv"]
                           if all(int(q["trials_over_instance_bound"]) == 0
                                  for q in d.csv["upperbound.csv"]
                                  if int(q["n"]) >= int(r["n"]))), text,
             "upperbound.csv: smallest n from which trials_over_instance_bound = 0")}),
    # docs/experiments.md, tsp table ({t_...}: seconds, rewritten but never compared)
    (EXP, "| 1 000 | {g} | {f} | {t_s} | | |",
     {"g": cell("tsp.csv", "greedy_per_sqrt_mA", fixed(4), m=1000),
      "f": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=1000),
      "t_s": cell("tsp.csv", "seconds", fixed(2), m=1000)}),
    (EXP, "| 10 000 | {g} | {f} | {t_s} | {k} | {t_k} |",
     {"g": cell("tsp.csv", "greedy_per_sqrt_mA", fixed(4), m=10000),
      "f": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=10000),
      "t_s": cell("tsp.csv", "seconds", fixed(1), m=10000),
      "k": cell("tsp_kicks10.csv", "final_per_sqrt_mA", fixed(4), m=10000),
      "t_k": cell("tsp_kicks10.csv", "seconds", fixed(1), m=10000)}),
    (EXP, "| 100 000 | {g} | {f} | {t_s} | {k} | {t_k} |",
     {"g": cell("tsp.csv", "greedy_per_sqrt_mA", fixed(4), m=100000),
      "f": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=100000),
      "t_s": cell("tsp.csv", "seconds", fixed(1), m=100000),
      "k": cell("tsp_kicks10.csv", "final_per_sqrt_mA", fixed(4), m=100000),
      "t_k": cell("tsp_kicks10.csv", "seconds", fixed(1), m=100000)}),
    (EXP, "divided by √m: {a} at m = 1 000, {b} at\nm = 100 000, tending to √2. The measured "
          "paths are at about half of it ({c} / {a2} and\n{d} / {b2})",
     {"a": cell("tsp.csv", "lemma41_bound_per_sqrt_mA", fixed(5), m=1000),
      "b": cell("tsp.csv", "lemma41_bound_per_sqrt_mA", fixed(5), m=100000),
      "c": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=1000),
      "a2": cell("tsp.csv", "lemma41_bound_per_sqrt_mA", fixed(5), m=1000),
      "d": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=100000),
      "b2": cell("tsp.csv", "lemma41_bound_per_sqrt_mA", fixed(5), m=100000)}),
    (EXP, "The 10-kick run at m = 10^5 is {p}% shorter than the 1-kick run",
     {"p": V(lambda d: 1 - d.cell("tsp_kicks10.csv", "final_per_sqrt_mA", m=100000)
             / d.cell("tsp.csv", "final_per_sqrt_mA", m=100000), pct(1),
             "1 - tsp_kicks10.csv / tsp.csv final_per_sqrt_mA at m=100000")}),
    # docs/upper-bound.md: the capture tours' simulation gap
    (UB, "The capture tours of the\nexperiment report `max_rel_sim_gap` ≤ {g}",
     {"g": V(lambda d: max(float(r["max_rel_sim_gap"]) for r in d.csv["upperbound.csv"]),
             lambda x: f"{x:.1e}", "upperbound.csv: max max_rel_sim_gap")}),
]

def ub_table_row(u_min, u_max, n):
    key = {"u_min": u_min, "u_max": u_max, "n": n}
    c = lambda col, fmt: cell("upperbound_table.csv", col, fmt, **key)
    return (UB, f"| {u_min} | {u_max} | {n} | {{s}} ({{r}}) | {{t}} | {{a}} | {{ta}} | {{g}}% |",
            {"s": c("n_max_star", fixed(0)), "r": c("n_max_star_real", fixed(2)),
             "t": c("bound", fixed(2)), "a": c("n_max_argmax", fixed(0)),
             "ta": c("bound_argmax", fixed(2)),
             "g": V(lambda d: d.cell("upperbound_table.csv", "bound_argmax", **key)
                    / d.cell("upperbound_table.csv", "bound", **key) - 1, pct(1),
                    f"upperbound_table.csv ({key}) bound_argmax / bound - 1")})


CLAIMS += [ub_table_row(u_min, u_max, n) for u_min, u_max in UB_TABLE_U for n in UB_TABLE_N]

# docs/experiments.md: the range of n per speed range (range.csv, min and max over the seeds).
def range_row(u_min, u_max):
    def over(fn):
        return lambda d: fn(int(r["overflow_at_evader"]) for r in d.csv["range.csv"]
                            if r["u_min"] == str(u_min) and r["u_max"] == str(u_max))
    src = f"range.csv: overflow_at_evader for u in [{u_min}, {u_max}]"
    return (EXP, f"| [{u_min}, {u_max}] | {{a}} | {{b}} |",
            {"a": V(over(min), thousands, "min " + src), "b": V(over(max), thousands, "max " + src)})


CLAIMS += [range_row(u_min, u_max) for u_min, u_max in RANGE_U]

# docs/experiments.md and paper-notes.md: the crossover map (crossover.csv, side 10).
CROSS_U = ((0.01, 0.99), (0.1, 0.9), (0.2, 0.8), (0.5, 0.9), (0.1, 0.5), (0.4, 0.6),
           (0.2, 0.3), (0.05, 0.1))


def cross_rows(d, u_min, u_max):
    return [r for r in d.csv["crossover.csv"]
            if r["side"] == "10" and r["u_min"] == str(u_min) and r["u_max"] == str(u_max)]


def seq_ahead_from(rows):
    n = None
    for r in reversed(rows):
        if r["seq_vs_random"] != "seq_grec":
            break
        n = r["n"]
    return n or "never"


def n_list(rows, col, who):
    return ", ".join(r["n"] for r in rows if r[col] == who) or "none"


def crossover_row(u_min, u_max):
    src = f"crossover.csv (side 10, u in [{u_min}, {u_max}])"
    rows = lambda d: cross_rows(d, u_min, u_max)
    return (EXP, f"| {u_min} | {u_max} | {{a}} | {{rs}} | {{gr}} |",
            {"a": V(lambda d: seq_ahead_from(rows(d)), text,
                    src + ": smallest n from which seq_vs_random = seq_grec"),
             "rs": V(lambda d: n_list(rows(d), "seq_vs_random", "random_sampling"), text,
                     src + ": the n with seq_vs_random = random_sampling"),
             "gr": V(lambda d: n_list(rows(d), "greedy_vs_seq", "greedy"), text,
                     src + ": the n with greedy_vs_seq = greedy")})


CLAIMS += [crossover_row(u_min, u_max) for u_min, u_max in CROSS_U]
CLAIMS += [(PN, "strict bound at small n ({a} of 50 tours\nabove it at n = 10)",
            {"a": cell("upperbound.csv", "trials_over_instance_bound", fixed(0), n=10)})]
CLAIMS += [(EXP, "its mean is at most {g}% of the optimum above SEQ_GREC's",
            {"g": V(lambda d: max(float(r["greedy_ratio"]) - float(r["seq_grec_ratio"])
                                  for r in d.csv["crossover.csv"]
                                  if r["greedy_vs_seq"] == "greedy"), pct(1),
                    "crossover.csv: max greedy_ratio - seq_grec_ratio where greedy_vs_seq = "
                    "greedy")})]

# docs/plan.md: the savings table (plan.csv) and HEURISTIC against EXACT (plan_quality.csv).
PLAN = "docs/plan.md"
PLAN_SPREADS = (("0.05", "0.25"), ("0.10", "0.3"), ("0.20", "0.4"), ("0.40", "0.6"))


def g3(x):
    return f"{x:.3g}"


def plan_row(spread, u_max, n):
    c = lambda col, fmt: cell("plan.csv", col, fmt, n=n, u_max=u_max)
    return (PLAN, f"| {spread} | {n} | {{g}} | {{nn}} | {{sg}}% | {{sn}}% | {{b}}/10 |",
            {"g": c("geomean_given_over_plan", g3), "nn": c("geomean_nn_over_plan", g3),
             "sg": c("mean_saving_vs_given", pct(1)), "sn": c("mean_saving_vs_nn", pct(1)),
             "b": c("strictly_better_than_both", fixed(0))})


def quality_table_row(k, n):
    c = lambda col, fmt: cell("plan_quality.csv", col, fmt, n=n, pursuers=k)
    return (PLAN, f"| {k} | {n} | {{m}} | {{w}} | {{o}}/10 |",
            {"m": c("mean_heuristic_over_exact", fixed(4)),
             "w": c("max_heuristic_over_exact", fixed(4)),
             "o": c("heuristic_optimal_trials", fixed(0))})


def plan_col(d, col, n):
    return [float(r[col]) for r in d.csv["plan.csv"] if r["n"] == str(n)]


def plan_range(col, n, fmt):
    return V(lambda d: f"{fmt(min(plan_col(d, col, n)))}–{fmt(max(plan_col(d, col, n)))}",
             text, f"plan.csv: min–max {col} at n={n}")


def quality_mean(d, k):
    rows = [r for r in d.csv["plan_quality.csv"] if r["pursuers"] == str(k)]
    return sum(float(r["mean_heuristic_over_exact"]) for r in rows) / len(rows)


def plan_better(d, small):
    rows = [r for r in d.csv["plan.csv"] if (int(r["n"]) <= 10) == small]
    return sum(int(r["strictly_better_than_both"]) for r in rows), 10 * len(rows)


CLAIMS += [plan_row(s, u, n) for s, u in PLAN_SPREADS for n in (5, 10, 20, 50, 100)]
CLAIMS += [quality_table_row(k, n) for k in (1, 2) for n in (9, 10, 11, 12)]
CLAIMS += [
    (PLAN, "Mean over n = 9..12: **{a}** with one pursuer, **{b}** with two (target ≤ 1.02); "
           "worst single instance {w} (two pursuers, n = 12)",
     {"a": V(lambda d: quality_mean(d, 1), fixed(4), "plan_quality.csv: mean, 1 pursuer"),
      "b": V(lambda d: quality_mean(d, 2), fixed(4), "plan_quality.csv: mean, 2 pursuers"),
      "w": V(lambda d: max(float(r["max_heuristic_over_exact"])
                           for r in d.csv["plan_quality.csv"]), fixed(3),
             "plan_quality.csv: max max_heuristic_over_exact")}),
    (PLAN, "the plan saves {a}% of its time at n = 5 and {b}% at n = 100 (given/plan {c})",
     {"a": plan_range("mean_saving_vs_given", 5, lambda x: f"{100 * x:.0f}"),
      "b": plan_range("mean_saving_vs_given", 100, lambda x: f"{100 * x:.0f}"),
      "c": plan_range("geomean_given_over_plan", 100, g3)}),
    (PLAN, "yet the plan saves {a}% of its time at n = 5 and {b}% at n = 100",
     {"a": plan_range("mean_saving_vs_nn", 5, lambda x: f"{100 * x:.0f}"),
      "b": plan_range("mean_saving_vs_nn", 100, lambda x: f"{100 * x:.0f}")}),
    (PLAN, "({a}× at a spread of 0.05, {b}× at 0.4, n = 100)",
     {"a": cell("plan.csv", "geomean_nn_over_plan", g3, n=100, u_max="0.25"),
      "b": cell("plan.csv", "geomean_nn_over_plan", g3, n=100, u_max="0.6")}),
    (PLAN, "on {a} of {b} with n ≤ 10",
     {"a": V(lambda d: plan_better(d, True)[0], text, "plan.csv: sum of "
             "strictly_better_than_both, n <= 10"),
      "b": V(lambda d: plan_better(d, True)[1], text, "plan.csv: 10 x rows with n <= 10")}),
]

# docs/paper-notes.md: counts printed by closed_form_test.
PRINTED = r"AS PRINTED \(seed 402\).*\n.*vs evaluation: (\d+) agree, (\d+) disagree"
AGREE = "(AS PRINTED, seed 402: agree)"
DISAGREE = "(AS PRINTED, seed 402: disagree)"
CLAIMS += [
    (PN, "**no**: {d} of 20,000 disagree ({r}%)",
     {"d": count(PRINTED, 2, label=DISAGREE),
      "r": V(lambda d: float(d.count(r"printed disagreement rate ([0-9.]+)")), pct(1),
             f"{COUNTS_FILE}: printed disagreement rate")}),
    (PN, "| as printed (`KEvaderCooperationPrinted`) | {a} / 20,000 ({d} disagree) | 402 |",
     {"a": count(PRINTED, 1, label=AGREE), "d": count(PRINTED, 2, label=DISAGREE)}),
    (PN, "| sign fixed only | {a} / 20,000 | 404 |",
     {"a": count(r"only the sign fixed: (\d+)/")}),
    (PN, "| sum fixed only | {a} / 20,000 | 404 |",
     {"a": count(r"only the sum fixed: (\d+)/")}),
    (PN, "the formula says none where evaluation says\ncase 1 in {a} cases, none where it says "
         "case 2 in {b}, and case 1 where it says none in {c}",
     {"a": count(PRINTED + r"\n.*formula none +-> eval none +\d+ case1 +(\d+)", 3,
                 label="(AS PRINTED: formula none, eval case1)"),
      "b": count(PRINTED + r"\n.*formula none +-> eval none +\d+ case1 +\d+ case2 +(\d+)", 3,
                 label="(AS PRINTED: formula none, eval case2)"),
      "c": count(PRINTED + r"\n.*\n.*formula case1\S+ +-> eval none +(\d+)", 3,
                 label="(AS PRINTED: formula case1, eval none)")}),
    (PN, "same speeds as\n  `ComputeStrategy(SEQ_GREC)` in {a}/{b} scored instances ({c} with "
         "cooperation, n ≤ 10,\n  seed 502)",
     {"a": count(r"Algorithm 1 = SEQ_GREC in (\d+)/(\d+) instances \((\d+)", 1),
      "b": count(r"Algorithm 1 = SEQ_GREC in (\d+)/(\d+) instances \((\d+)", 2),
      "c": count(r"Algorithm 1 = SEQ_GREC in (\d+)/(\d+) instances \((\d+)", 3)}),
    (PN, "(for example, at n = 16: {a} after 0, {b} after 1)",
     {"a": count(r"n=16 .*passes: (\d+)/(\d+)/", 1, text),
      "b": count(r"n=16 .*passes: (\d+)/(\d+)/", 2, text)}),
    (PN, "The largest relative gain was {g}, which is rounding",
     {"g": V(lambda d: max(float(x) for x in re.findall(r"EUCLIDEAN .*max relative gain "
                                                      r"([0-9.e+-]+)", d.counts)),
             lambda x: f"{x:.1e}", f"{COUNTS_FILE}: max EUCLIDEAN relative gain")}),
]


TWO = (r"Conditions on cooperation' \(2 evaders, seed 301\): (\d+) scored.*\n"
       r".*vs evaluation: (\d+) agree")
TWO_ROWS = r"Conditions on cooperation' \(2 evaders, seed 301\).*\n.*\n"
CELL = r" +-> eval none +(\d+) case1 +(\d+) case2 +(\d+)"
CLAIMS += [
    (PN, "| {a} stages in 4,000 instances (n ≤ 10), seed 103 |",
     {"a": count(r"Time to intercept E_k': (\d+) stages in 4000 instances agree",
                 label="(Time to intercept E_k: stages)")}),
    (PN, "| {a}/{b}, seed 201 |",
     {"a": count(r"Single evader optimal strategy': (\d+)/(\d+) agree", 1,
                 label="(Single evader: agree)"),
      "b": count(r"Single evader optimal strategy': (\d+)/(\d+) agree", 2,
                 label="(Single evader: instances)")}),
    (PN, "| {a}/{b} ({c} u_max), seed 202 |",
     {"a": count(r"E_2's greedy strategy\": (\d+)/(\d+) agree \((\d+) u_max", 1,
                 label="(E_2's greedy: agree)"),
      "b": count(r"E_2's greedy strategy\": (\d+)/(\d+) agree \((\d+) u_max", 2,
                 label="(E_2's greedy: instances)"),
      "c": count(r"E_2's greedy strategy\": (\d+)/(\d+) agree \((\d+) u_max", 3,
                 label="(E_2's greedy: u_max)")}),
    (PN, "| {a}/{b} stages, seed 203 |",
     {"a": count(r"Evader k's greedy strategy\": (\d+)/(\d+) stages", 1,
                 label="(Evader k's greedy: agree)"),
      "b": count(r"Evader k's greedy strategy\": (\d+)/(\d+) stages", 2,
                 label="(Evader k's greedy: stages)")}),
    (PN, "| {a}/{b}, seed 301 |",
     {"a": count(TWO, 2, label="(2 evaders: agree)"),
      "b": count(TWO, 1, label="(2 evaders: scored)")}),
]
for row, (label, skip) in enumerate((("none", ""), ("case 1", r".*\n"), ("case 2", r".*\n.*\n"))):
    pat = TWO_ROWS + skip + r".*formula \S+" + CELL
    CLAIMS.append((PN, f"| {label} | {{a}} | {{b}} | {{c}} |",
                   {k: count(pat, i + 1, label=f"(2 evaders: formula {label}, eval column {i + 1})")
                    for i, k in enumerate("abc")}))


def quality_row(n):
    pat = (rf"n={n} \(300 instances.*\n.*better (\d+), equal (\d+), worse (\d+); = EXACT in "
           rf"(\d+); mean SEQ/EXACT ([0-9.]+) \(min ([0-9.]+)\); mean GREEDY/EXACT ([0-9.]+)")
    cols = ("better", "equal", "worse", "= EXACT", "mean SEQ/EXACT", "min", "mean GREEDY/EXACT")
    g = lambda i, f=text: count(pat, i, f, label=f"(n={n}: {cols[i - 1]})")
    return (PN, f"| {n} | {{a}} | {{b}} | {{c}} | {{e}} | {{r}} ({{m}}) | {{q}} |",
            {"a": g(1), "b": g(2), "c": g(3), "e": g(4), "r": g(5, fixed(4)),
             "m": g(6, lambda x: f"{x:.4f}" if x == 1 else f"{x:.3f}"), "q": g(7, fixed(4))})


CLAIMS += [quality_row(n) for n in (2, 3, 4, 8, 16, 32, 64)]


def worse_share(d):
    shares = []
    for n in (8, 16, 32, 64):
        m = re.search(rf"n={n} \(300 instances.*\n.*worse (\d+);", d.counts)
        shares.append(int(m.group(1)) / 300)
    return f"{100 * min(shares):.0f}–{100 * max(shares):.0f}"


def seq_mean_gap(d):
    gaps = [1 - float(x) for x in re.findall(r"mean SEQ/EXACT ([0-9.]+)", d.counts)
            if float(x) < 1]
    return f"{100 * min(gaps):.1f}–{100 * max(gaps):.1f}"


CLAIMS += [
    (PN, "**worse than GREEDY in {p}% of\ninstances for n ≥ 8**",
     {"p": V(worse_share, text, f"{COUNTS_FILE}: worse / 300 for n = 8..64")}),
    (PN, "Its mean is {g}% below the optimum for n ≥ 3, and single instances\nreach only {m}% "
         "of it",
     {"g": V(seq_mean_gap, text, f"{COUNTS_FILE}: 1 - mean SEQ/EXACT, n >= 3"),
      "m": V(lambda d: min(float(x) for x in re.findall(r"\(min ([0-9.]+)\)", d.counts)),
             pct(0), f"{COUNTS_FILE}: min SEQ/EXACT")}),
    (PN, "random sampling finds the true optimum in 50/50 trials for\nn ≤ {k}, while SEQ_GREC "
         "does in {a}–{b}/50; from n = {w} on SEQ_GREC wins, and random sampling\nfalls to "
         "{c}% of the optimum at n = 40",
     {"k": RS_UP_TO,
      "a": V(lambda d: min(int(r["trials_seq_grec_optimal"]) for r in sims_rows(d)
                           if int(r["n"]) <= rs_all_optimal_up_to(d)), text,
             "sims.csv: min trials_seq_grec_optimal up to that n"),
      "b": V(lambda d: max(int(r["trials_seq_grec_optimal"]) for r in sims_rows(d)
                           if 2 < int(r["n"]) <= rs_all_optimal_up_to(d)), text,
             "sims.csv: max trials_seq_grec_optimal, 2 < n up to that n"),
      "w": V(seq_beats_rs_from, text, "sims.csv: smallest n with seq_grec_mean > "
             "random_sampling_mean"),
      "c": ratio("sims.csv", "random_sampling_mean", "exact_mean", pct(1), n=40)}),
]


LIST_NAMES = ("ns", "pairs", "rs", "gr")  # placeholders that stand for a list ("8, 22, 40")


def template_regex(template):
    """The template as a regex: each {name} one number-like token ({ns}, {pairs}: a list;
    {t_...}: a measured time), {*} anything within a table cell; any run of white space
    matches any other."""
    parts, names = [], []
    for piece in re.split(r"(\{[a-z0-9_*]+\})", template):
        if re.fullmatch(r"\{[a-z0-9_*]+\}", piece):
            name = piece[1:-1]
            if name == "*":
                parts.append(r"[^|\n]*?")
            else:
                names.append(name)
                # A token is greedy but does not end in punctuation, so "(331.0)." gives 331.0.
                parts.append(r"([^|()\n]+?)" if name in LIST_NAMES
                             else r"([^\s|()]*[^\s|(),.;:])")
        else:
            parts.append(r"\s+".join(re.escape(w) for w in re.split(r"\s+", piece)))
    return re.compile("".join(parts)), names


def apply_claims(data, write, errors):
    docs = {}
    for doc, template, values in CLAIMS:
        if doc not in docs:
            docs[doc] = open(os.path.join(ROOT, doc)).read()
        content = docs[doc]
        regex, names = template_regex(template)
        matches = list(regex.finditer(content))
        short = re.sub(r"\s+", " ", template)
        if len(matches) != 1:
            errors.append(f"{doc}: the quoted text `{short}` is found {len(matches)} times "
                          f"(want once; update CLAIMS in scripts/figures.py with the doc)")
            continue
        m = matches[0]
        line = content.count("\n", 0, m.start()) + 1
        new = content
        for i in reversed(range(len(names))):
            v = values[names[i]]
            try:
                want = v.fmt(v.fn(data))
            except (Failure, KeyError, ValueError, TypeError) as e:
                errors.append(f"{doc} line {line}: cannot compute {{{names[i]}}} from "
                              f"{v.source}: {e}")
                continue
            got = m.group(i + 1)
            if got != want:
                if names[i].startswith("t_") and not write:
                    continue  # a measured time: rewritten, never compared
                if write:
                    new = new[:m.start(i + 1)] + want + new[m.end(i + 1):]
                else:
                    errors.append(f"{doc} line {line}: quotes {got} in `{short}`, "
                                  f"{v.source} gives {want}")
        docs[doc] = new
    if write:
        for doc, content in docs.items():
            path = os.path.join(ROOT, doc)
            if open(path).read() != content:
                with open(path, "w") as f:
                    f.write(content)
                print(f"figures: updated numbers in {doc}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="write nothing; fail if a committed file or quoted number differs")
    ap.add_argument("--quick", action="store_true",
                    help="with --check: regenerate a deterministic subset of the rows (CI)")
    ap.add_argument("--evasion", default=os.environ.get(
        "EVASION_CLI", os.path.join(REPO, "build", "bin", "evasion")))
    ap.add_argument("--closed-form-test", default=os.environ.get(
        "EVASION_CLOSED_FORM_TEST", os.path.join(REPO, "build", "tests", "closed_form_test")))
    ap.add_argument("--numbers-only", action="store_true",
                    help="run nothing: rewrite (or with --check, compare) the quoted numbers "
                         "from the committed files")
    names = [job.name for job in JOBS] + ["counts"]
    ap.add_argument("--jobs", default=",".join(names),
                    help=f"with --check: only these, comma-separated (default: all of "
                         f"{','.join(names)})")
    ap.add_argument("--root", default=REPO,
                    help="the tree whose docs/ and docs/figures/ are written or checked "
                         "(default: this repository)")
    ap.add_argument("--timeout", type=float, default=900,
                    help="seconds allowed to each command (default 900)")
    args = ap.parse_args()
    global ROOT, FIG
    ROOT = os.path.abspath(args.root)
    FIG = os.path.join(ROOT, "docs", "figures")
    selected = set(args.jobs.split(","))
    if selected - set(names):
        ap.error(f"--jobs: unknown {', '.join(sorted(selected - set(names)))} "
                 f"(known: {', '.join(names)})")
    if (args.quick or selected != set(names)) and not args.check:
        ap.error("--quick and --jobs need --check (the committed files are always the full set)")
    if args.numbers_only:
        errors = []
        try:
            apply_claims(Data(FIG), write=not args.check, errors=errors)
        except Failure as e:
            errors.append(str(e))
        for e in errors:
            print(f"figures: {e}", file=sys.stderr)
        if not errors and args.check:
            print("figures: the quoted numbers match the committed files")
        return 1 if errors else 0
    for path, flag in ((args.evasion, "--evasion"), (args.closed_form_test, "--closed-form-test")):
        if not os.access(path, os.X_OK):
            ap.error(f"{flag}: {path} is not an executable (build it first)")
    out = tempfile.mkdtemp(prefix="figures-")
    errors = []
    try:
        run_jobs(args.evasion, args.closed_form_test, out, args.quick, args.timeout, selected)
        if args.check:
            errors = compare_all(out, not args.quick, selected)
            # Quoted numbers from the committed files (just checked against the code).
            apply_claims(Data(FIG), write=False, errors=errors)
        else:
            for name in os.listdir(out):
                shutil.copyfile(os.path.join(out, name), os.path.join(FIG, name))
                print(f"figures: wrote docs/figures/{name}")
            apply_claims(Data(FIG), write=True, errors=errors)
    except Failure as e:
        errors.append(str(e))
    except subprocess.TimeoutExpired as e:
        errors.append(f"`{' '.join(e.cmd)}` took more than {e.timeout} s")
    finally:
        shutil.rmtree(out, ignore_errors=True)
    for e in errors:
        print(f"figures: {e}", file=sys.stderr)
    if errors:
        print(f"figures: {len(errors)} difference(s); regenerate with scripts/figures.sh "
              f"(docs/experiments.md, 'Regenerating')", file=sys.stderr)
        return 1
    print("figures: " + ("committed figures and quoted numbers match the code"
                         if args.check else "done"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
