#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Seq-GreC vs random sampling through the service, plotted into a PNG (matplotlib, Agg).

The paper's Fig. 3 experiment in small (docs/experiments.md has the full one, by the CLI):
for each n, `trials` scenarios with the pursuer and n evaders uniform in [0, side]^2 and
speeds in [u_min, u_max]; each scenario is solved by SEQ_GREC, RANDOM_SAMPLING and EXACT
(the proven optimum), all of them on one ComputeStrategyBatch stream (compute_many). The
evaders want the capture late, so a heuristic's total time over EXACT's is its fraction
of the optimum (at most 1). Prints a CSV table (n, mean fraction of each heuristic, mean
EXACT total) and writes the plot.

Usage: sweep.py [--server HOST:PORT] [--n-max 12] [--trials 10] [--out sweep.png]
"""

import argparse
import random
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import evasion_client as ec  # noqa: E402

ALGORITHMS = [ec.Algorithm.SEQ_GREC, ec.Algorithm.RANDOM_SAMPLING, ec.Algorithm.EXACT]


def scenarios(ns, trials, side, u_min, u_max, seed):
    """(n, trial, algorithm, Scenario) for every cell of the sweep, seeded per (n, trial)."""
    for n in ns:
        for trial in range(trials):
            rnd = random.Random(f"{seed}/{n}/{trial}")
            pursuer = (rnd.uniform(0, side), rnd.uniform(0, side))
            evaders = [(rnd.uniform(0, side), rnd.uniform(0, side)) for _ in range(n)]
            for algorithm in ALGORITHMS:
                yield n, trial, algorithm, ec.Scenario(
                    evaders, u_min, u_max, pursuer=pursuer, algorithm=algorithm,
                    seed=trial + 1, include_intercepts=False)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--server", default="localhost:50051")
    ap.add_argument("--token", help="bearer token, when the server has --auth-token-file")
    ap.add_argument("--tls-ca", help="PEM CA of the server's certificate (TLS)")
    ap.add_argument("--n-min", type=int, default=2)
    ap.add_argument("--n-max", type=int, default=12)
    ap.add_argument("--n-step", type=int, default=2)
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--side", type=float, default=10.0)
    ap.add_argument("--u-min", type=float, default=0.1)
    ap.add_argument("--u-max", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="sweep.png")
    args = ap.parse_args(argv)
    if not 1 <= args.n_min <= args.n_max or args.n_step < 1 or args.trials < 1:
        print("sweep: need 1 <= --n-min <= --n-max, --n-step >= 1, --trials >= 1",
              file=sys.stderr)
        return 2
    ns = list(range(args.n_min, args.n_max + 1, args.n_step))
    cells = list(scenarios(ns, args.trials, args.side, args.u_min, args.u_max, args.seed))
    totals = {}  # (n, trial, algorithm) -> total time
    with ec.Client(args.server, token=args.token, tls=args.tls_ca) as client:
        answers = client.compute_many((s for _, _, _, s in cells), timeout=600,
                                      errors="raise")
        for (n, trial, algorithm, _), result in zip(cells, answers):
            totals[n, trial, algorithm] = result.total_time
    print("n,seq_grec_fraction,random_sampling_fraction,exact_mean_total")
    fraction = {a: [] for a in ALGORITHMS[:2]}
    for n in ns:
        exact = [totals[n, t, ec.Algorithm.EXACT] for t in range(args.trials)]
        row = []
        for a in ALGORITHMS[:2]:
            f = statistics.mean(totals[n, t, a] / exact[t] for t in range(args.trials))
            fraction[a].append(f)
            row.append(f"{f:.4f}")
        print(f"{n},{row[0]},{row[1]},{statistics.mean(exact):.6g}")
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(ns, fraction[ec.Algorithm.SEQ_GREC], "o-", label="Seq-GreC (Algorithm 1)")
    ax.plot(ns, fraction[ec.Algorithm.RANDOM_SAMPLING], "s--", label="random sampling")
    ax.set_xlabel("number of evaders n")
    ax.set_ylabel("mean total time / optimum (EXACT)")
    ax.set_title(f"{args.trials} trials per n, u in [{args.u_min:g}, {args.u_max:g}]")
    ax.set_ylim(0, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
