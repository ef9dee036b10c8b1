#!/usr/bin/python3
"""Training curves like the paper's Figs. 3-5: cumulative reward per episode, mean across seeds
with the 95 % confidence band, one line per series.
Usage: /usr/bin/python3 scripts/plot_study.py SUMMARY.csv OUT.png TITLE"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

summary, out, title = sys.argv[1], sys.argv[2], sys.argv[3]
series = defaultdict(lambda: ([], [], []))
with open(summary) as f:
    for row in csv.DictReader(f):
        if not row["return_mean"]:
            continue
        # progress.csv counts episodes from 0; the paper's axis starts at 1.
        ep, mean = float(row["episode"]) + 1, float(row["return_mean"])
        ci = float(row["return_ci95"]) if row["return_ci95"] else 0.0
        s = series[row["series"]]
        s[0].append(ep)
        s[1].append(mean)
        s[2].append(ci)

labels = {"ddpg": "DDPG", "mpc": "MPC", "sp-ddpg": "SP+DDPG", "plcbc": "PLCBC", "dppo": "DPPO"}
fig, ax = plt.subplots(figsize=(7, 4.5))
for name, (ep, mean, ci) in series.items():
    algo, _, eps = name.partition("@")
    label = labels.get(algo, algo) + (f" (eps {eps})" if eps else "")
    (line,) = ax.plot(ep, mean, label=label, linewidth=1.4)
    lo = [m - c for m, c in zip(mean, ci)]
    hi = [m + c for m, c in zip(mean, ci)]
    ax.fill_between(ep, lo, hi, color=line.get_color(), alpha=0.2, linewidth=0)
ax.set_xlabel("Episode")
ax.set_ylabel("Cumulative reward")
ax.set_title(title)
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)
