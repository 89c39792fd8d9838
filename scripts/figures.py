#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Regenerates every committed figure and table under docs/figures/ and the numbers the
docs quote from them; with --check, verifies instead of writing (scripts/figures.sh).

Sources, all seeded and deterministic:
  * `evasion experiment sims|upperbound|tsp|plan` and `evasion generate|render` (JOBS);
  * the `[ counts ]` / `[ example ]` lines of closed_form_test (docs/paper-notes.md's
    counts), kept as docs/figures/closed_form_counts.txt.
Quoted numbers: CLAIMS (scripts/figures_claims.py) lists (doc file, text template, value
per placeholder). Without --check the templates' numbers are rewritten in the docs; with
--check each must equal the value computed from the committed CSVs, which themselves must
equal a fresh run.
Timing columns (seconds) are measurements: they are written, never compared.
"""

import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

from figures_claims import CLAIMS, COUNTS_FILE, RANGE_U, UB_TABLE_N, UB_TABLE_U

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
                          f"(want once; update CLAIMS in scripts/figures_claims.py with the doc)")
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
