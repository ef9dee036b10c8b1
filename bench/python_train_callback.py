#!/usr/bin/python3
"""The cost of training on a Python environment: plcbc.train on a pure-Python Pendulum-v1
(tests/python/test_learning.py's PyPendulum, whose transitions equal the built-in env's)
against `plcbc train --env pendulum` on the built-in C++ pendulum, the same run (algo, seed,
config, law: their progress rows are equal).

Usage (from the source tree, after the build):
    PYTHONPATH=build/python /usr/bin/python3 bench/python_train_callback.py [--build build]
        [--episodes 30] [--algo plcbc] [--repeats 2]

Prints, best of --repeats, for each algorithm (the given one, and "mpc", the MPC baseline with
no learning, where the env's share of the time is largest): the training's CPU seconds (every
thread; a run of M episodes less a run of 0, so the command's start-up and loading libtorch
do not count) and the trainer's own wall `seconds` of the last progress row, for the command
line's run and plcbc.train's, with the ratios Python / C++ (the target: at most 1.3x). The
trainer writes progress.csv with fsync after every episode, so on a busy disk its wall time
is mostly waiting; the CPU figure is the matched one.
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(HERE, "tests", "python"))

import plcbc  # noqa: E402
from test_learning import PyPendulum  # noqa: E402


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_cli(build, algo, episodes, seed, out, law_path, overrides):
    wall0, cpu0 = time.perf_counter(), children_cpu()
    subprocess.run([os.path.join(build, "plcbc"), "train", "--env", "pendulum", "--algo", algo,
                    "--episodes", str(episodes), "--seed", str(seed), "--out", out, "--law",
                    law_path, "--config", overrides, "--quiet"], check=True,
                   capture_output=True)
    return time.perf_counter() - wall0, children_cpu() - cpu0


def run_python(algo, episodes, seed, out, law, overrides):
    env = PyPendulum()
    per_env = os.path.join(HERE, "configs", "rl", "pendulum", f"{algo}.yaml")
    config = ([per_env] if os.path.exists(per_env) else []) + [overrides]
    wall0, cpu0 = time.perf_counter(), time.process_time()
    rows = plcbc.train(env, algo, episodes, seed, out, law=law, config=config,
                       to_mpc_state=lambda obs: env.mpc_state())
    return time.perf_counter() - wall0, time.process_time() - cpu0, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(HERE, "build"))
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--algo", default="plcbc")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    law = plcbc.solve(plcbc.make_env("pendulum").mpc_problem())
    with tempfile.TemporaryDirectory() as tmp:
        law_path = os.path.join(tmp, "law.json")
        law.save(law_path)
        overrides = os.path.join(tmp, "overrides.yaml")
        with open(overrides, "w") as f:
            f.write("train:\n  eval_every: 10\n  checkpoint_every: 1000\n")
        for algo in dict.fromkeys([args.algo, "mpc"]):
            # CPU seconds of a run of M episodes less those of a run of 0 (start-up, law,
            # run directory): the training's own CPU, whatever the machine's load and disk.
            cpu = {"cli": [], "py": []}
            seconds = {"cli": [], "py": []}  # the trainer's own wall time (last row)
            for i in range(args.repeats):
                for episodes in (0, args.episodes):
                    out = os.path.join(tmp, f"cli-{algo}-{i}-{episodes}")
                    _, c = run_cli(args.build, algo, episodes, args.seed, out, law_path, overrides)
                    cpu["cli"].append((episodes, c))
                    _, p, rows = run_python(algo, episodes, args.seed,
                                            os.path.join(tmp, f"py-{algo}-{i}-{episodes}"), law,
                                            overrides)
                    cpu["py"].append((episodes, p))
                    if episodes:
                        with open(os.path.join(out, "progress.csv")) as f:
                            seconds["cli"].append(float(f.read().splitlines()[-1].split(",")[5]))
                        seconds["py"].append(rows[-1]["seconds"])
                        steps = sum(r["steps"] for r in rows)
            train_cpu = {k: min(c for e, c in v if e) - min(c for e, c in v if not e)
                         for k, v in cpu.items()}
            print(f"{algo}, {args.episodes} episodes ({steps} training steps, evaluations every "
                  f"10), best of {args.repeats}:")
            for key, label in (("cli", "plcbc train --env pendulum"),
                               ("py", "plcbc.train(PyPendulum)   ")):
                print(f"  {label}: training CPU {train_cpu[key]:.3f} s, trainer's wall "
                      f"{min(seconds[key]):.3f} s")
            print(f"  Python / C++: {train_cpu['py'] / train_cpu['cli']:.2f}x training CPU, "
                  f"{min(seconds['py']) / min(seconds['cli']):.2f}x trainer's wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
