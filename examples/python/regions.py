"""The explicit law of a double integrator, from numpy matrices, and a plot of its regions.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/regions.py regions.png
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import plcbc  # noqa: E402


def polygon(H, k):
    """The vertices of {x in R^2 : H x <= k}, counter-clockwise (pairs of facets meeting)."""
    points = []
    for i in range(len(k)):
        for j in range(i + 1, len(k)):
            M = H[[i, j]]
            if abs(np.linalg.det(M)) < 1e-12:
                continue
            p = np.linalg.solve(M, k[[i, j]])
            if np.all(H @ p <= k + 1e-9):
                points.append(p)
    points = np.array(points)
    centre = points.mean(axis=0)
    return points[np.argsort(np.arctan2(*(points - centre).T[::-1]))]


def main(png):
    problem = plcbc.Problem(A=[[1, 1], [0, 1]], B=[[1], [0.5]], Q=[1, 1], R=1, horizon=5,
                            x_min=[-5, -5], x_max=[5, 5], u_min=[-1], u_max=[1])
    law = plcbc.solve(problem)
    report = law.verify(samples=2000, certify=True)
    print(f"{len(law)} regions, certified: {report['passed']}")

    fig, ax = plt.subplots(figsize=(6, 5))
    colours = plt.cm.viridis
    for r in law.regions():
        v = polygon(r["H"], r["k"])
        # The colour is the input at the region's centre (u0 = F x + g).
        u = float(r["F"][0] @ v.mean(axis=0) + r["g"][0])
        ax.fill(v[:, 0], v[:, 1], facecolor=colours((u + 1) / 2), edgecolor="k", linewidth=0.5)
    ax.set_xlabel("x1 (position)")
    ax.set_ylabel("x2 (velocity)")
    ax.set_title(f"double integrator, N = 5: {len(law)} regions")
    fig.colorbar(plt.cm.ScalarMappable(cmap=colours, norm=plt.Normalize(-1, 1)), ax=ax,
                 label="u0")
    fig.savefig(png, dpi=100)
    print(f"plot: {png}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "regions.png")
