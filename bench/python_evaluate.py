#!/usr/bin/python3
"""law.evaluate from Python against the C++ locator, on a law of about 1,000+ regions.

Usage (from the source tree, after the build):
    PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate.py [--build build]
        [--config configs/mass_spring_2m_n4.yaml] [--states 1000000] [--repeats 3]

It solves the config (or reads --law), draws 10^6 uniform states of the parameter box (a
C-contiguous float64 (k, n) array: evaluate reads it in place, no copy) and prints, best of
--repeats, for those states and for as many states of the law's domain (a controller's; the
box's inside states, repeated):
  - Python: law.evaluate(X) in one call, on every core and with threads=1 (wall seconds; with
    threads=1 also the calling thread's CPU seconds, which is where all the work runs);
  - C++: build/bench/law_evaluate_bench on the same states (X.tofile), the same loop in a C++
    program (the law's default locator, locate, region_u0), with 1 thread and every core;
  - the ratios Python / C++ (the target: at most 1.5x);
  - for reference, `plcbc eval LAW --points X.csv --format csv` (CSV parsing and printing
    included) and the law's rows of `pwa_locate_bench` (the safe answer over a widened box).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import plcbc


def best_wall(f, repeats, clock=time.perf_counter):
    """The best of `repeats` calls of f, in seconds of `clock`."""
    best = float("inf")
    for _ in range(repeats):
        start = clock()
        f()
        best = min(best, clock() - start)
    return best


def compare(label, law, law_path, X, tmp, args):
    """Python's law.evaluate(X) against law_evaluate_bench on the same states."""
    u, region = law.evaluate(X)
    ns = 1e9 / len(X)
    print(f"states of {label}: {len(X)}, {100 * np.mean(region >= 0):.1f} % inside the domain")
    py_all = best_wall(lambda: law.evaluate(X), args.repeats)
    py_one = best_wall(lambda: law.evaluate(X, threads=1), args.repeats)
    py_cpu = best_wall(lambda: law.evaluate(X, threads=1), args.repeats, time.thread_time)
    print(f"  python law.evaluate(X), every core: {py_all:.3f} s wall ({py_all * ns:.0f} ns/state)")
    print(f"  python law.evaluate(X, threads=1): {py_one:.3f} s wall, {py_cpu:.3f} s thread "
          f"CPU ({py_cpu * ns:.0f} ns/state)")
    bench = os.path.join(args.build, "bench", "law_evaluate_bench")
    raw = os.path.join(tmp, "X.f64")
    X.tofile(raw)
    cpp = {}
    for threads in (1, 0):
        out = subprocess.run([bench, law_path, raw, str(X.shape[1]), "--threads", str(threads),
                              "--repeats", str(args.repeats)], check=True,
                             capture_output=True, text=True).stdout.splitlines()
        cpp[threads] = dict(zip(out[0].split(","), out[1].split(",")))
        assert int(cpp[threads]["inside"]) == int(np.sum(region >= 0))
    checksum = float(np.sum(u[region >= 0, 0]))
    assert abs(float(cpp[1]["checksum"]) - checksum) <= 1e-9 * max(1.0, abs(checksum))
    c_one, c_cpu = float(cpp[1]["wall_s"]), float(cpp[1]["thread_cpu_s"])
    c_all = float(cpp[0]["wall_s"])
    print(f"  C++ law_evaluate_bench, threads 1: {c_one:.3f} s wall, {c_cpu:.3f} s thread CPU "
          f"({c_cpu * ns:.0f} ns/state)")
    print(f"  C++ law_evaluate_bench, every core: {c_all:.3f} s wall ({c_all * ns:.0f} ns/state)")
    print(f"  python / C++: one thread {py_cpu / c_cpu:.2f}x (CPU), {py_one / c_one:.2f}x "
          f"(wall); every core {py_all / c_all:.2f}x (wall)")


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(here, "build"))
    ap.add_argument("--config", default=os.path.join(here, "configs", "mass_spring_2m_n4.yaml"))
    ap.add_argument("--law", help="a solved law (.json/.bin) instead of solving --config")
    ap.add_argument("--states", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        if args.law:
            law_path = args.law
            law = plcbc.Law.load(law_path)
        else:
            start = time.perf_counter()
            law = plcbc.solve(plcbc.load_problem(args.config))
            print(f"solved {args.config}: {len(law)} regions in {time.perf_counter() - start:.1f} s")
            law_path = os.path.join(tmp, "law.bin")
            law.save(law_path)
        problem = law.problem
        lo, hi = np.asarray(problem.theta_min), np.asarray(problem.theta_max)
        X = np.random.default_rng(0).uniform(lo, hi, size=(args.states, lo.size))
        assert X.flags.c_contiguous and X.dtype == np.float64
        law.evaluate(X[:10])  # builds the locator (once per law)
        u, region = law.evaluate(X)
        print(f"law: {len(law)} regions, {lo.size}-D")

        compare("the parameter box", law, law_path, X, tmp, args)
        # A controller's states: those of the domain (the box's inside states, repeated).
        compare("the domain", law, law_path, np.resize(X[region >= 0], X.shape), tmp, args)

        cli = os.path.join(args.build, "plcbc")
        if os.path.exists(cli):
            points = os.path.join(tmp, "X.csv")
            np.savetxt(points, X, delimiter=",", fmt="%.17g")
            for threads in ("1",):
                wall = best_wall(lambda: subprocess.run(
                    [cli, "eval", law_path, "--points", points, "--format", "csv",
                     "--threads", threads], check=True, stdout=subprocess.DEVNULL), 1)
                print(f"plcbc eval --points (box states, CSV in and out) --threads {threads}: "
                      f"{wall:.3f} s ({wall * 1e9 / len(X):.0f} ns/state)")
        locate_bench = os.path.join(args.build, "bench", "pwa_locate_bench")
        if os.path.exists(locate_bench):
            out = subprocess.run([locate_bench, law_path], check=True, capture_output=True,
                                 text=True).stdout
            print("pwa_locate_bench (safe_region, thread CPU ns/query, widened box):")
            for line in out.splitlines():
                print("  " + line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
