"""General mpQPs from Python (plcbc.MpqpProblem, plcbc.load_problem) against the command line."""
import json
import os
import subprocess

import numpy as np
import pytest

import plcbc

SOURCE = os.environ["PLCBC_SOURCE_DIR"]
BINARY = os.environ["PLCBC_BINARY"]
FIXTURES = os.path.join(SOURCE, "tests", "mpqp", "fixtures", "mpqp")
FACTORY = os.path.join(FIXTURES, "ppopt_factory.yaml")
# Two laws of the same problem from the same solver: their numbers agree to round-off.
SAME_SOLVER_TOL = 1e-12
# The fixture's reference z*(theta) (make_fixtures.py, numpy's KKT solves) against the law.
REFERENCE_RTOL = 1e-6
FACTORY_REGIONS = 4  # PPOPT's test of the factory problem (tests/other_tests/test_solve_mpqp.py)


def factory(**changes):
    """tests/mpqp/fixtures/mpqp/ppopt_factory.yaml as numpy arrays (make_fixtures.py's data)."""
    args = dict(H=2.0 * np.diag([153.0, 162.0, 162.0, 126.0]), f=np.full(4, 25.0),
                A=np.array([[1, 1, 0, 0], [0, 0, 1, 1], [-1, 0, -1, 0], [0, -1, 0, -1],
                            [-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [0, 0, 0, -1]]),
                b=np.array([350, 600, 0, 0, 0, 0, 0, 0]),
                B=np.array([[0, 0], [0, 0], [-1, 0], [0, -1], [0, 0], [0, 0], [0, 0], [0, 0]]),
                theta_min=[0, 0], theta_max=[1000, 1000], name="ppopt_factory")
    args.update(changes)
    return plcbc.MpqpProblem(**args)


@pytest.fixture(scope="module")
def cli_law(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "factory.json"
    subprocess.run([BINARY, "solve", FACTORY, "-o", str(out)], check=True, capture_output=True)
    return out


def reference_points():
    data = np.loadtxt(os.path.join(FIXTURES, "ppopt_factory_points.csv"), delimiter=",")
    return data[:, :2], data[:, 2:]  # theta, z*(theta)


def test_the_numpy_factory_solves_to_the_cli_law(cli_law, tmp_path):
    problem = factory()
    assert problem.kind == "mpqp" and problem.n_vars == 4 and problem.n_parameters == 2
    assert problem.output == 4  # default: every variable
    law = plcbc.solve(problem, threads=1)
    cli = plcbc.Law.load(str(cli_law))
    assert law.status == "solved" and len(law) == len(cli) == FACTORY_REGIONS
    assert law.info["regions"] == FACTORY_REGIONS and law.info["facets"]["uncovered"] == 0
    for a, b in zip(law.regions(), cli.regions(), strict=True):
        np.testing.assert_allclose(a["H"], b["H"], rtol=0, atol=SAME_SOLVER_TOL)
        np.testing.assert_allclose(a["k"], b["k"], rtol=0, atol=SAME_SOLVER_TOL)
        np.testing.assert_allclose(a["F"], b["F"], rtol=0, atol=SAME_SOLVER_TOL)
        assert a["F"].shape == (4, 2) and a["g"].shape == (4,)
        assert a["active_set"] == b["active_set"]
    theta, z_ref = reference_points()
    z, region = law.evaluate(theta)
    z_cli, region_cli = cli.evaluate(theta)
    np.testing.assert_array_equal(region, region_cli)
    assert (region >= 0).all()  # every reference point is feasible
    np.testing.assert_allclose(z, z_cli, rtol=0, atol=SAME_SOLVER_TOL)
    np.testing.assert_allclose(z, z_ref, rtol=REFERENCE_RTOL, atol=REFERENCE_RTOL)
    # `plcbc eval --points --format jsonl` on the CLI's law gives the same regions and z.
    points = tmp_path / "theta.csv"
    np.savetxt(points, theta, delimiter=",", fmt="%.17g")
    lines = subprocess.run([BINARY, "eval", str(cli_law), "--points", str(points), "--format",
                            "jsonl"], check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(lines) == len(theta)
    for i, line in enumerate(lines):
        row = json.loads(line)
        assert row["region"] == region[i]
        np.testing.assert_allclose(row["u"], z[i], rtol=0, atol=SAME_SOLVER_TOL)


def test_the_closed_form_point(cli_law):
    # tests/cli/mpqp_cli_test.cpp's point: both demand rows active, both capacities slack,
    # z1 = 162 * 300 / 315, z3 = 300 - z1, z2 = 126 * 200 / 288, z4 = 200 - z2.
    z, region = plcbc.solve(factory(output=2)).evaluate([300, 200])
    assert region[0] >= 0 and z.shape == (1, 2)  # output=2: the first two entries of z
    np.testing.assert_allclose(z[0], [162 * 300 / 315, 126 * 200 / 288], rtol=1e-12)


def test_the_general_law_verifies_saves_exports_and_clones(cli_law, tmp_path):
    law = plcbc.solve(factory())
    report = law.verify(samples=2000, seed=3, certify=True)
    assert report["passed"] and report["holes"] == 0 and report["kkt"]["passed"]
    assert report["kkt"]["regions"] == FACTORY_REGIONS
    cli = json.loads(subprocess.run([BINARY, "verify", str(cli_law), "--samples", "2000",
                                     "--seed", "3", "--certify", "--json"],
                                    capture_output=True, text=True).stdout)
    for key in ("holes", "overlaps", "infeasible", "passed"):
        assert cli[key] == report[key], key
    theta, _ = reference_points()
    for name in ("law.json", "law.bin"):
        law.save(str(tmp_path / name))
        back = plcbc.Law.load(str(tmp_path / name))
        assert back.problem.kind == "mpqp"
        np.testing.assert_array_equal(back.problem.B, factory().B)
        np.testing.assert_array_equal(back.evaluate(theta)[0], law.evaluate(theta)[0])
    law.export_c(str(tmp_path / "factory.h"), prefix="fac")
    assert "fac_" in (tmp_path / "factory.h").read_text()
    if plcbc.Clone is not None:
        net = plcbc.clone(law)
        assert net.regions == FACTORY_REGIONS
        z_net, r_net = net.forward(theta)
        z, r = law.evaluate(theta)
        np.testing.assert_array_equal(r_net, r)
        np.testing.assert_allclose(z_net, z, rtol=1e-9, atol=1e-9)


def test_load_problem_reads_either_kind(cli_law):
    qp = plcbc.load_problem(FACTORY)
    assert isinstance(qp, plcbc.MpqpProblem) and qp.name == "ppopt_factory"
    expected = factory()
    for field in ("H", "f", "F", "A", "b", "B", "theta_min", "theta_max"):
        np.testing.assert_array_equal(getattr(qp, field), getattr(expected, field), field)
    assert plcbc.MpqpProblem.from_yaml(FACTORY).output == 4
    mpc = plcbc.load_problem(os.path.join(SOURCE, "configs", "double_integrator_n5.yaml"))
    assert isinstance(mpc, plcbc.Problem) and mpc.kind == "mpc" and mpc.horizon == 5
    with pytest.raises(ValueError, match="an MPC problem file.*plcbc.load_problem"):
        plcbc.MpqpProblem.from_yaml(os.path.join(SOURCE, "configs", "double_integrator_n5.yaml"))
    with pytest.raises(ValueError, match="field 'kind': a general mpQP"):
        plcbc.Problem.from_yaml(FACTORY)
    assert plcbc.Law.load(str(cli_law)).problem.kind == "mpqp"


def test_bad_sizes_raise_the_yaml_readers_message(tmp_path):
    """Each bad field raises ValueError with the message the file reader gives for it."""
    good = open(FACTORY).read()
    cases = [
        (dict(B=np.zeros((8, 3))), "B: [" + ", ".join(["[0, 0, 0]"] * 8) + "]",
         "field 'B' must be 8x2"),
        (dict(F=np.zeros((3, 2))), "F: [[0, 0], [0, 0], [0, 0]]", "field 'F' must be 4x2"),
        (dict(b=np.zeros(7)), "b: [0, 0, 0, 0, 0, 0, 0]", "field 'b' must have 8 entries"),
        (dict(A=np.ones((8, 3))), "A: [" + ", ".join(["[1, 1, 1]"] * 8) + "]",
         "field 'A' must be 8x4"),
        (dict(f=np.zeros(5)), "f: [0, 0, 0, 0, 0]", "field 'f' must have 4 entries"),
        (dict(H=-np.eye(4)), "H: [-1, -1, -1, -1]", "field 'H' must be positive definite"),
        (dict(theta_max=[1000, 0]), "theta_max: [1000, 0]", "field 'theta_min' is not below"),
        (dict(output=5), "output: 5", "field 'output' must be in 1..4"),
        (dict(output=0), "output: 0", "field 'output' must be in 1..4"),
    ]
    for i, (change, line, message) in enumerate(cases):
        with pytest.raises(ValueError, match=message) as from_numpy:
            factory(**change)
        key = line.split(":")[0]
        text = "\n".join(l for l in good.splitlines() if not l.startswith(key + ":"))
        path = tmp_path / f"bad{i}.yaml"
        path.write_text(text + "\n" + line + "\n")
        with pytest.raises(ValueError) as from_file:
            plcbc.load_problem(str(path))
        assert str(from_file.value) == f"{path}: {from_numpy.value}"
    with pytest.raises(ValueError, match="field 'b' has a NaN entry"):
        factory(b=[350, np.nan, 0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="field 'output': expected an integer"):
        factory(output=2.5)
    with pytest.raises(ValueError, match="field 'A': expected a 2-D array"):
        factory(A=np.ones(4))


def test_a_box_infeasible_everywhere_is_a_law_of_no_regions():
    # z >= 1 + theta with z <= 0 on theta in [0, 1]: no feasible z anywhere.
    law = plcbc.solve(plcbc.MpqpProblem(H=[[1.0]], A=[[1.0], [-1.0]], b=[0.0, -1.0],
                                        B=[[0.0], [-1.0]], theta_min=[0.0], theta_max=[1.0]))
    assert len(law) == 0 and law.status == "empty parameter set"  # no theta admits a z
    z, region = law.evaluate([[0.5]])
    assert region[0] == -1 and np.isnan(z[0, 0])


def test_mpc_formulation_keys_compile_to_a_general_mpqp(tmp_path):
    """An MPC file with tracking and rate (docs/mpqp.md's keys) reads as an MpqpProblem whose
    parameter is [x; r; u_prev], and solves to the CLI's law of the same file."""
    path = tmp_path / "tracking.yaml"
    path.write_text(open(os.path.join(SOURCE, "configs", "double_integrator_n5.yaml")).read() +
                    "tracking: {C: [[1, 0]], weight: 10, y_min: [-4], y_max: [4],"
                    " reference_box: {min: [-1], max: [1]}}\n"
                    "rate: {weight: 0.1, du_min: [-0.3], du_max: [0.3]}\n")
    qp = plcbc.load_problem(str(path))
    assert isinstance(qp, plcbc.MpqpProblem)
    assert qp.n_parameters == 2 + 1 + 1 and qp.output == 1 and qp.n_vars == 5
    law = plcbc.solve(qp)
    out = tmp_path / "cli.json"
    subprocess.run([BINARY, "solve", str(path), "-o", str(out)], check=True, capture_output=True)
    cli = plcbc.Law.load(str(out))
    assert law.status == "solved" and len(law) == len(cli) > 1
    X = np.random.default_rng(1).uniform([-5, -5, -1, -1], [5, 5, 1, 1], size=(3000, 4))
    u, r = law.evaluate(X)
    u_cli, r_cli = cli.evaluate(X)
    np.testing.assert_array_equal(r, r_cli)
    np.testing.assert_allclose(u, u_cli, rtol=0, atol=SAME_SOLVER_TOL, equal_nan=True)
    inside = r >= 0
    assert inside.any() and (np.abs(u[inside] - X[inside, 3:4]) <= 0.3 + 1e-9).all()  # |du| <= 0.3


def test_training_needs_an_mpc_law(tmp_path):
    env = plcbc.make_env("pendulum")
    with pytest.raises(ValueError if plcbc.Clone is not None else RuntimeError,
                       match="needs an MPC law" if plcbc.Clone is not None else "libtorch"):
        plcbc.train(env, "mpc", 1, 0, tmp_path / "run", law=plcbc.solve(factory()))


def test_formulate_is_the_files_formulation_keys(tmp_path):
    """Problem.formulate(tracking=..., rate=..., soft_states=...) compiles to the MpqpProblem
    that load_problem reads from the MPC file holding the same keys."""
    base = open(os.path.join(SOURCE, "configs", "double_integrator_n5.yaml")).read()
    path = tmp_path / "formulated.yaml"
    path.write_text(base + "tracking: {C: [[1, 0]], weight: 10, y_min: [-4], y_max: [.inf],"
                    " reference_box: {min: [-1], max: [1]}}\n"
                    "rate: {weight: 0.1, du_min: [-0.3], du_max: [0.3]}\n"
                    "soft_states: {linear: 1000}\n")
    from_file = plcbc.load_problem(str(path))
    mpc = plcbc.load_problem(os.path.join(SOURCE, "configs", "double_integrator_n5.yaml"))
    qp = mpc.formulate(tracking=dict(C=np.array([[1.0, 0.0]]), weight=10, y_min=[-4],
                                     y_max=[np.inf], reference_box=dict(min=[-1], max=[1])),
                       rate=dict(weight=0.1, du_min=np.array([-0.3]), du_max=[0.3]),
                       soft_states=dict(linear=1000))
    assert qp.n_vars == 5 + 1  # the inputs and the slack
    for field in ("H", "f", "F", "A", "b", "B", "theta_min", "theta_max", "output"):
        np.testing.assert_array_equal(getattr(qp, field), getattr(from_file, field), field)
    with pytest.raises(ValueError, match=r"Problem.formulate: field 'rate.du_mx': unknown field"):
        mpc.formulate(rate=dict(weight=0.1, du_mx=[0.3]))
    with pytest.raises(ValueError, match=r"field 'rate.du_min'"):
        mpc.formulate(rate=dict(weight=0.1, du_min=[-0.3, -0.3]))
    with pytest.raises(ValueError, match=r"field 'tracking': expected a dict"):
        mpc.formulate(tracking=[1])
    with pytest.raises(ValueError, match=r"field 'soft_states.linear': expected a number"):
        mpc.formulate(soft_states=dict(linear="much"))
    with pytest.raises(ValueError, match="give tracking, rate or soft_states"):
        mpc.formulate()
