#!/usr/bin/python3
"""Training curves like the paper's Figs. 3-5, mean across seeds with the 95 % confidence band,
one line per series. Left: cumulative reward of each training episode (the paper's axis;
exploration on, random start states). Right: the deterministic evaluation return (fixed start
states, no exploration noise), which shows what the policy has learnt with far less noise.
Usage: /usr/bin/python3 scripts/plot_study.py SUMMARY.csv OUT.png TITLE"""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

summary, out, title = sys.argv[1], sys.argv[2], sys.argv[3]
train = defaultdict(lambda: ([], [], []))
evals = defaultdict(lambda: ([], [], []))
with open(summary) as f:
    for row in csv.DictReader(f):
        # progress.csv counts episodes from 0; the paper's axis starts at 1. An evaluation in row
        # e ran before episode e: it is plotted at e episodes trained.
        for store, key, ep in ((train, "return", float(row["episode"]) + 1),
                               (evals, "eval_return", float(row["episode"]))):
            if row[key + "_mean"]:
                s = store[row["series"]]
                s[0].append(ep)
                s[1].append(float(row[key + "_mean"]))
                s[2].append(float(row[key + "_ci95"]) if row[key + "_ci95"] else 0.0)

labels = {"ddpg": "DDPG", "td3": "TD3", "mpc": "MPC", "sp-ddpg": "SP+DDPG", "plcbc": "PLCBC", "dppo": "DPPO"}


def symlog_threshold(store):
    """The linear range of a symmetric log axis when the returns span many orders of magnitude
    (a diverging quadcopter costs 1e8 per episode, the MPC ~6e2), which would flatten every good
    curve onto zero on a linear axis; None otherwise."""
    values = sorted(abs(v) for (_, mean, _) in store.values() for v in mean if v == v and v != 0)
    if values and values[-1] > 1e3 * values[len(values) // 4]:
        return 10 ** math.floor(math.log10(values[0]))
    return None


def near_mpc(name):
    return name.partition("@")[0].split("-")[0] in ("mpc", "plcbc")


def extent(store, keep):
    vals = [v for n, (_, mean, ci) in store.items() if keep(n)
            for m, c in zip(mean, ci) for v in (m - c, m + c) if v == v]
    return max(vals) - min(vals) if vals else 0.0


# A second row shows the MPC and PLCBC series alone when the others stretch the first row's axis
# more than tenfold: there the gap between them (a few percent) is below its resolution.
zoom = any(extent(store, near_mpc) > 0 and
           extent(store, lambda n: True) > 10 * extent(store, near_mpc) for store in (train, evals))
fig, grid = plt.subplots(2 if zoom else 1, 2, figsize=(13, 9 if zoom else 4.5), squeeze=False)
colors = {}
for row in range(grid.shape[0]):
    for ax, store, heading in ((grid[row][0], train, "training episodes"),
                               (grid[row][1], evals, "deterministic evaluation")):
        shown = {n: v for n, v in store.items() if row == 0 or near_mpc(n)}
        for name, (ep, mean, ci) in shown.items():
            algo, _, eps = name.partition("@")
            label = labels.get(algo, algo) + (f" (eps {eps})" if eps else "")
            (line,) = ax.plot(ep, mean, label=label, linewidth=1.4, color=colors.get(name),
                              marker="." if store is evals else None)
            colors[name] = line.get_color()
            lo = [m - c for m, c in zip(mean, ci)]
            hi = [m + c for m, c in zip(mean, ci)]
            ax.fill_between(ep, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
        threshold = symlog_threshold(shown) if row == 0 else None
        if threshold is not None:
            ax.set_yscale("symlog", linthresh=threshold)
        ax.set_xlabel("Episode" if store is train else "Episodes trained")
        ax.set_ylabel("Cumulative reward")
        ax.set_title(f"{title}: {heading}" if row == 0 else f"{heading}: MPC and PLCBC only")
        ax.grid(alpha=0.3)
    grid[row][0].legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)
