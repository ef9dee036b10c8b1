#!/usr/bin/python3
"""Fig. 6 of the paper: each link's occupancy x_z / x_z,max per time step of one evaluation
episode, under the MPC and under the trained PLCBC (the final_episode.csv of `plcbc train`).
Usage: /usr/bin/python3 scripts/plot_occupancy.py MPC.csv PLCBC.csv OUT.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def occupancy(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    links = sorted((k for k in rows[0] if k.startswith("occ")), key=lambda k: int(k[3:]))
    if not links:
        sys.exit(f"{path}: no occupancy columns (occ1, occ2, ...): not a traffic trajectory")
    steps = [int(r["step"]) for r in rows]
    return steps, {k: [float(r[k]) for r in rows] for k in links}


mpc_path, plcbc_path, out = sys.argv[1], sys.argv[2], sys.argv[3]
t_mpc, mpc = occupancy(mpc_path)
t_pl, pl = occupancy(plcbc_path)
links = list(mpc)
cols = 4
rows = math.ceil(len(links) / cols)
fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.4 * rows), sharex=True, sharey=True)
for i, ax in enumerate(axes.flat):
    if i >= len(links):
        ax.axis("off")
        continue
    k = links[i]
    ax.plot(t_mpc, mpc[k], label="MPC", color="tab:gray")
    ax.plot(t_pl, pl.get(k, []), label="PLCBC (trained)", color="tab:red")
    ax.set_title(f"link {k[3:]}", fontsize=9)
    ax.set_ylim(0.0, 1.05)
    ax.grid(alpha=0.3)
for ax in axes[-1]:
    ax.set_xlabel("time step")
for ax in axes[:, 0]:
    ax.set_ylabel("occupancy x / x_max")
axes.flat[0].legend(fontsize=8)
fig.suptitle("Fig. 6: link occupancy, one evaluation episode")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(out)
