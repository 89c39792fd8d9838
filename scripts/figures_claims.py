# SPDX-License-Identifier: Apache-2.0
"""The numbers the docs quote, for scripts/figures.py: CLAIMS lists (doc file, text
template, value per placeholder); a value (V) is a function of the committed data (a
figures.Data: its CSVs and closed_form_test's counts), a formatter and where it comes from.
Also the sweeps' parameters that both the jobs and the claims name."""

import math
import re

UB_TABLE_U = ((0.1, 0.5), (0.2, 0.8), (0.5, 0.9), (0.1, 0.9))
UB_TABLE_N = (10, 1000, 100000)
RANGE_U = ((0.01, 0.99), (0.1, 0.9), (0.2, 0.8), (0.5, 0.9), (0.1, 0.5), (0.4, 0.6),
           (0.2, 0.3), (0.05, 0.1))
COUNTS_FILE = "closed_form_counts.txt"


# ---- Formatters and values ------------------------------------------------------------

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


def cells(name, fmt, key, **columns):
    """{placeholder: cell(name, column, fmt, **key)} for each placeholder=column: several
    columns of one row, in one format."""
    return {p: cell(name, col, fmt, **key) for p, col in columns.items()}


def ratio(name, num, den, fmt, **key):
    label = ", ".join(f"{k}={v}" for k, v in key.items())
    return V(lambda d: d.cell(name, num, **key) / d.cell(name, den, **key), fmt,
             f"{name} ({label}) {num} / {den}")


def number(t):
    return int(t) if re.fullmatch(r"\d+", t) else float(t)


def count(pattern, group=1, fmt=thousands, label=None):
    label = label or f"/{pattern}/ group {group}"
    return V(lambda d: number(d.count(pattern, group)), fmt, f"{COUNTS_FILE} {label}")


def groups(pattern, name, **placeholders):
    """count(pattern, group) for each placeholder=(group, what), labelled "(name: what)":
    several groups of one line of the counts file."""
    return {p: count(pattern, group, label=f"({name}: {what})")
            for p, (group, what) in placeholders.items()}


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

def tsp_row(m, seconds_digits, kicks10=True):
    """docs/experiments.md's tsp table at m: tsp.csv's greedy and final path lengths and
    seconds, and (kicks10) the 10-kick run's final length and seconds."""
    values = {"g": cell("tsp.csv", "greedy_per_sqrt_mA", fixed(4), m=m),
              "f": cell("tsp.csv", "final_per_sqrt_mA", fixed(4), m=m),
              "t_s": cell("tsp.csv", "seconds", fixed(seconds_digits), m=m)}
    if kicks10:
        values["k"] = cell("tsp_kicks10.csv", "final_per_sqrt_mA", fixed(4), m=m)
        values["t_k"] = cell("tsp_kicks10.csv", "seconds", fixed(seconds_digits), m=m)
    return values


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
     {**cells("upperbound.csv", fixed(1), {"n": 100}, a="random_mean", b="random_sd",
              c="bound_star"),
      **cells("upperbound.csv", fixed(1), {"n": 200}, d="random_mean", e="random_sd",
              f="bound_star")}),
    (EXP, "The bound at n_max* is {r} times the measured tours",
     {"r": V(ub_ratio_range, text, "upperbound.csv: bound_star / random_mean, all n")}),
    (EXP, "its tours ({a} ± {b} at\n  n = 200) are *shorter* than with random n_max ({c})",
     cells("upperbound.csv", fixed(1), {"n": 200}, a="star_tour_mean", b="star_tour_sd",
           c="random_mean")),
    (EXP, "Choosing the bound's true argmax\n  does ({a} ± {b}), and the bound at the argmax "
          "({c}) is {g}% above the bound at n_max*\n  ({e})",
     {**cells("upperbound.csv", fixed(1), {"n": 200}, a="argmax_tour_mean",
              b="argmax_tour_sd", c="bound_argmax", e="bound_star"),
      "g": V(lambda d: d.cell("upperbound.csv", "bound_argmax", n=200)
             / d.cell("upperbound.csv", "bound_star", n=200) - 1, pct(0),
             "upperbound.csv (n=200) bound_argmax / bound_star - 1")}),
    (EXP, "to ≤ {g} relative, column\n`max_rel_sim_gap`",
     {"g": V(lambda d: max(float(r["max_rel_sim_gap"]) for r in d.csv["upperbound.csv"]),
             lambda x: f"{x:.1e}", "upperbound.csv: max max_rel_sim_gap")}),
    (EXP, "moves the evaders' tour at n = 200 from {a} (random n_max)\n  to {b} (n_max*) or "
          "{c} (argmax), while the bound is {d} to {e}",
     cells("upperbound.csv", fixed(1), {"n": 200}, a="random_mean", b="star_tour_mean",
           c="argmax_tour_mean", d="bound_star", e="bound_argmax")),
    (EXP, "{a} times the tour at n = 10 and {b} at n = 200 ({c} against\n  {d})",
     {"a": ratio("upperbound.csv", "instance_bound_mean", "random_mean", fixed(2), n=10),
      "b": ratio("upperbound.csv", "instance_bound_mean", "random_mean", fixed(2), n=200),
      **cells("upperbound.csv", fixed(1), {"n": 200}, c="instance_bound_mean",
              d="random_mean")}),
    (EXP, "at n = 10, {a} of 50 tours took longer\n  than their own bound (none from n = {b} on)",
     {"a": cell("upperbound.csv", "trials_over_instance_bound", fixed(0), n=10),
      "b": V(lambda d: min(int(r["n"]) for r in d.csv["upperbound.csv"]
                           if all(int(q["trials_over_instance_bound"]) == 0
                                  for q in d.csv["upperbound.csv"]
                                  if int(q["n"]) >= int(r["n"]))), text,
             "upperbound.csv: smallest n from which trials_over_instance_bound = 0")}),
    # docs/experiments.md, tsp table ({t_...}: seconds, rewritten but never compared)
    (EXP, "| 1 000 | {g} | {f} | {t_s} | | |", tsp_row(1000, 2, kicks10=False)),
    (EXP, "| 10 000 | {g} | {f} | {t_s} | {k} | {t_k} |", tsp_row(10000, 1)),
    (EXP, "| 100 000 | {g} | {f} | {t_s} | {k} | {t_k} |", tsp_row(100000, 1)),
    (EXP, "divided by √m: {a} at m = 1 000, {b} at\nm = 100 000, tending to √2. The measured "
          "paths are at about half of it ({c} / {a2} and\n{d} / {b2})",
     {**cells("tsp.csv", fixed(5), {"m": 1000}, a="lemma41_bound_per_sqrt_mA",
              a2="lemma41_bound_per_sqrt_mA"),
      **cells("tsp.csv", fixed(5), {"m": 100000}, b="lemma41_bound_per_sqrt_mA",
              b2="lemma41_bound_per_sqrt_mA"),
      **cells("tsp.csv", fixed(4), {"m": 1000}, c="final_per_sqrt_mA"),
      **cells("tsp.csv", fixed(4), {"m": 100000}, d="final_per_sqrt_mA")}),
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
     groups(r"Single evader optimal strategy': (\d+)/(\d+) agree", "Single evader",
            a=(1, "agree"), b=(2, "instances"))),
    (PN, "| {a}/{b} ({c} u_max), seed 202 |",
     groups(r"E_2's greedy strategy\": (\d+)/(\d+) agree \((\d+) u_max", "E_2's greedy",
            a=(1, "agree"), b=(2, "instances"), c=(3, "u_max"))),
    (PN, "| {a}/{b} stages, seed 203 |",
     groups(r"Evader k's greedy strategy\": (\d+)/(\d+) stages", "Evader k's greedy",
            a=(1, "agree"), b=(2, "stages"))),
    (PN, "| {a}/{b}, seed 301 |",
     groups(TWO, "2 evaders", a=(2, "agree"), b=(1, "scored"))),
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
