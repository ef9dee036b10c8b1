"""The Python package's explicit-MPC part against the command line on the same problems."""
import json
import os
import subprocess

import numpy as np
import pytest

import plcbc

SOURCE = os.environ["PLCBC_SOURCE_DIR"]
BINARY = os.environ["PLCBC_BINARY"]
DI5 = os.path.join(SOURCE, "configs", "double_integrator_n5.yaml")


def double_integrator(**changes):
    """configs/double_integrator_n5.yaml, written as numpy arrays."""
    args = dict(A=np.array([[1.0, 1.0], [0.0, 1.0]]), B=np.array([[1.0], [0.5]]), Q=np.array([1.0, 1.0]),
                R=1.0, horizon=5, x_min=[-5, -5], x_max=[5, 5], u_min=[-1], u_max=[1],
                name="double_integrator_n5")
    args.update(changes)
    return plcbc.Problem(**args)


def states(k, seed=0):
    return np.random.default_rng(seed).uniform(-6, 6, size=(k, 2))


def test_numpy_problem_solves_to_the_cli_law(tmp_path):
    law = plcbc.solve(double_integrator(), threads=1)
    assert law.status == "solved"
    out = tmp_path / "cli.json"
    subprocess.run([BINARY, "solve", DI5, "-o", str(out)], check=True, capture_output=True)
    cli = plcbc.Law.load(str(out))
    assert len(law) == len(cli) == 21  # the region count the oracle test of tests/mpqp checks
    assert law.info["regions"] == 21 and law.info["facets"]["uncovered"] == 0
    for a, b in zip(law.regions(), cli.regions()):
        np.testing.assert_allclose(a["H"], b["H"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(a["k"], b["k"], rtol=0, atol=1e-12)
        assert a["active_set"] == b["active_set"]
    X = states(2000)
    u, r = law.evaluate(X)
    u_cli, r_cli = cli.evaluate(X)
    np.testing.assert_array_equal(r, r_cli)
    np.testing.assert_allclose(u, u_cli, rtol=0, atol=1e-12)
    # The CLI's own answers for a few of them (eval --format jsonl).
    pts = tmp_path / "p.csv"
    np.savetxt(pts, X[:50], delimiter=",", fmt="%.17g")
    lines = subprocess.run([BINARY, "eval", str(out), "--points", str(pts), "--json"], check=True,
                           capture_output=True, text=True).stdout.splitlines()
    for i, line in enumerate(lines):
        row = json.loads(line)
        assert row["region"] == r[i]
        if row["region"] >= 0:
            assert abs(row["u"][0] - u[i, 0]) <= 1e-12


def test_outside_is_nan_and_minus_one_and_safe_evaluate_answers_everywhere():
    law = plcbc.solve(double_integrator())
    u, r = law.evaluate([[9.0, 0.0], [0.0, 0.0]])
    assert r[0] == -1 and np.isnan(u[0, 0])
    assert r[1] >= 0 and u[1, 0] == pytest.approx(0.0, abs=1e-12)  # the origin: u = 0
    u, r = law.safe_evaluate([[9.0, 0.0]])
    assert r[0] >= 0 and -1.0 <= u[0, 0] <= 1.0


def test_verify_is_the_cli_certificate(tmp_path):
    law = plcbc.solve(double_integrator())
    report = law.verify(samples=2000, seed=3, certify=True)
    assert report["passed"] and report["holes"] == 0 and report["overlaps"] == 0
    assert report["kkt"]["regions"] == 21 and report["kkt"]["passed"]
    path = tmp_path / "law.bin"
    law.save(str(path))
    cli = json.loads(subprocess.run([BINARY, "verify", str(path), "--samples", "2000", "--seed", "3",
                                     "--certify", "--json"], capture_output=True, text=True).stdout)
    for key in ("holes", "overlaps", "infeasible", "max_error", "passed"):
        assert cli[key] == report[key], key


def test_bad_matrices_raise_value_error_naming_the_field():
    with pytest.raises(ValueError, match="B"):
        double_integrator(B=np.ones((3, 1)))
    with pytest.raises(ValueError, match="A"):
        double_integrator(A=np.array([[1.0, np.nan], [0.0, 1.0]]))
    with pytest.raises(ValueError, match="R"):
        double_integrator(R=-1.0)
    with pytest.raises(ValueError, match="terminal"):
        double_integrator(terminal="riccati")
    with pytest.raises(ValueError, match="time_limit"):
        plcbc.solve(double_integrator(), time_limit=float("inf"))


def test_states_are_converted_or_refused_by_shape():
    law = plcbc.solve(double_integrator())
    X = states(100)
    u, r = law.evaluate(X)
    u2, r2 = law.evaluate(np.asfortranarray(X))  # not C-contiguous: converted
    np.testing.assert_array_equal(r, r2)
    _, r3 = law.evaluate(np.zeros((3, 2), dtype=np.int64))  # integers: converted
    assert list(r3) == [law.evaluate([[0.0, 0.0]])[1][0]] * 3
    with pytest.raises(ValueError, match=r"X: expected shape \(k, 2\)"):
        law.evaluate(np.zeros((4, 3)))


def test_yaml_round_trip_and_lqr_terminal(tmp_path):
    p = plcbc.Problem.from_yaml(DI5)
    path = tmp_path / "p.yaml"
    p.to_yaml(str(path))
    q = plcbc.Problem.from_yaml(str(path))
    np.testing.assert_array_equal(p.A, q.A)
    assert (p.horizon, p.nx, p.nu) == (5, 2, 1)
    lqr = double_integrator(terminal="lqr")
    assert np.all(np.linalg.eigvalsh(lqr.P) > 0)  # the Riccati solution is positive definite


def test_c_export_compiles_and_agrees(tmp_path):
    law = plcbc.solve(double_integrator())
    header = tmp_path / "di.h"
    law.export_c(str(header), prefix="di")
    main = tmp_path / "main.c"
    main.write_text('#include <stdio.h>\n#include "di.h"\nint main(void){double x[2]={1.5,-0.5},u[1];'
                    'int r=di_eval(x,u);printf("%d %.17g\\n",r,u[0]);return 0;}\n')
    exe = tmp_path / "a.out"
    subprocess.run(["cc", "-std=c99", "-O2", "-o", str(exe), str(main), "-I", str(tmp_path)], check=True)
    region, u0 = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()
    u, r = law.evaluate([[1.5, -0.5]])
    assert int(region) == r[0] and abs(float(u0) - u[0, 0]) <= 1e-12


def test_regions_describe_the_law():
    law = plcbc.solve(double_integrator())
    regions = law.regions()
    assert len(regions) == len(law)
    X = states(300, seed=5)
    _, r = law.evaluate(X)
    for x, ri in zip(X, r):
        if ri >= 0:  # the region's inequalities hold there (tie rule: within 1e-9)
            assert np.all(regions[ri]["H"] @ x <= regions[ri]["k"] + 1e-9)


def test_evaluate_on_one_thread_is_evaluate_on_every_core():
    law = plcbc.solve(double_integrator())
    X = states(5000, seed=2)
    u, r = law.evaluate(X)
    u1, r1 = law.evaluate(X, threads=1)
    np.testing.assert_array_equal(r1, r)
    np.testing.assert_array_equal(u1, u)  # the same arithmetic per state, whatever the thread
    s, rs = law.safe_evaluate(X, threads=1)
    np.testing.assert_array_equal(s, law.safe_evaluate(X)[0])
    with pytest.raises(ValueError, match=r"threads: expected >= 0 \(0: every core\), got -1"):
        law.evaluate(X, threads=-1)
