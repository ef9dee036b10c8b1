"""PLCBC fine-tuned on an environment written in Python, against DDPG from scratch.

A room heated through its walls: x = (room, wall) temperature deviations from the set point,
u = heating power deviation in [-1, 1]. The MPC's model is linear; the plant's walls lose heat
faster when they are warm (a loss the model leaves out), so the MPC is good but not optimal.
Writes the two runs' directories and a plot of their evaluation returns.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/own_env.py OUT_DIR
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import plcbc  # noqa: E402

DT = 0.5  # hours per step


class Room:
    """The Gymnasium API without Gymnasium: reset, step, the spaces, max_episode_steps."""

    max_episode_steps = 40

    def __init__(self):
        self.observation_space = plcbc.Box([-10.0, -10.0], [10.0, 10.0])
        self.action_space = plcbc.Box([-1.0], [1.0])
        self.x = np.zeros(2)
        self.steps = 0

    def reset(self, seed=None, options=None):
        rng = np.random.default_rng(seed)
        self.x = rng.uniform([-3.0, -2.0], [3.0, 2.0])
        self.steps = 0
        return self.x.copy(), {}

    def step(self, action):
        u = float(np.clip(action, -1.0, 1.0)[0])
        room, wall = self.x
        reward = -(room**2 + 0.1 * wall**2 + 0.1 * u**2)
        loss = 0.1 * wall * abs(wall)  # the unmodelled loss
        self.x = np.array([room + DT * (0.4 * (wall - room) + 0.8 * u),
                           wall + DT * (0.2 * (room - wall) - 0.1 * wall - loss)])
        self.steps += 1
        return self.x.copy(), reward, False, self.steps >= self.max_episode_steps, {}


def model():
    """The linear model (without the loss) and the MPC's bounds."""
    A = np.eye(2) + DT * np.array([[-0.4, 0.4], [0.2, -0.3]])
    B = DT * np.array([[0.8], [0.0]])
    return plcbc.Problem(A=A, B=B, Q=[1.0, 0.1], R=0.1, horizon=5, terminal="lqr",
                         x_min=[-5, -4], x_max=[5, 4], u_min=[-1], u_max=[1], name="room")


def main(out):
    os.makedirs(out, exist_ok=True)
    law = plcbc.solve(model())
    print(f"law: {len(law)} regions")
    config = os.path.join(out, "overrides.yaml")
    with open(config, "w") as f:
        f.write("train:\n  eval_every: 2\n  eval_episodes: 3\n"
                "off_policy:\n  learning_starts: 200\n  random_steps: 200\n")
    runs = {}
    for algo in ("plcbc", "ddpg"):
        rows = plcbc.train(Room(), algo, episodes=16, seed=1, out=os.path.join(out, algo),
                           law=law, config=config)
        runs[algo] = [(r["episode"], r["eval_return"]) for r in rows
                      if r["eval_return"] is not None]
        print(algo, " ".join(f"{e}:{v:.3f}" for e, v in runs[algo]))

    fig, ax = plt.subplots(figsize=(6, 4))
    for algo, points in runs.items():
        ax.plot(*zip(*points), marker="o", label=algo)
    ax.set_xlabel("training episode")
    ax.set_ylabel("evaluation return")
    ax.legend()
    fig.savefig(os.path.join(out, "progress.png"), dpi=100)
    print(f"plot: {os.path.join(out, 'progress.png')}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "own_env_runs")
