#!/usr/bin/python3
"""plcbc against PPOPT (TAMUparametric/PPOPT) on the same mpQPs: region counts and wall times.

Usage:
  /usr/bin/python3 bench/ppopt_compare.py PPOPT_DIR [--plcbc BIN] [--cases LIST]
      [--algorithms graph,combinatorial] [--timeout SECONDS] [--workdir DIR] [--markdown]
  /usr/bin/python3 bench/ppopt_compare.py PPOPT_DIR --self-test     (checks the QP shim below)

PPOPT is NOT a dependency of plcbc: PPOPT_DIR is a checkout of github.com/TAMUparametric/PPOPT
that you provide (its package is PPOPT_DIR/src/ppopt; the figures in docs/mpqp.md used commit
cdc79a3). Nothing is downloaded and nothing is installed by this script. It needs, for
/usr/bin/python3: numpy, scipy, PyYAML and Debian's python3-cvxopt (cvxopt with GLPK:
`apt-get install python3-cvxopt`), which is PPOPT's own LP back-end ('glpk' through cvxopt).

Every case is one general mpQP  min 1/2 z'Hz + (f + F th)'z  s.t.  A z <= b + B th,
th in [theta_min, theta_max], written both as a plcbc problem file (kind: mpqp, docs/mpqp.md)
and as PPOPT's MPQP_Program(A, b, c=f, H=F, Q=H, A_t=[I; -I], b_t=[max; -min], F=B): both
tools get the same numbers. Cases (--cases, comma separated; default all but the slow ones):
  mpc:NAME      configs/NAME.yaml condensed in numpy exactly as src/control/condense.cpp does
                (the LQR terminal's P is read from the law plcbc writes for the MPC file; the
                condensed file must give the MPC law's region count, checked)
  fixture:NAME  tests/mpqp/fixtures/mpqp/NAME.yaml
  random:NZ:M:NT:SLACK:SEED   random_problem(SEED, NZ, M, NT, SLACK) of
                tests/mpqp/general_mpqp_random_test.cpp, replicated bit for bit (std::mt19937
                and libstdc++'s std::normal_distribution): H = M'M + I strictly convex,
                b = SLACK + |randn|, th in [-1, 1]^NT
Each case runs `plcbc solve FILE.yaml -o LAW.json --json --threads 1` and then PPOPT in a
child process, one at a time, killed after --timeout seconds (default 1200); each tool's best of
--repeat runs (default 3; a single run once one takes over 10 s). Columns: `plcbc s` is the
solver's time (`seconds` of --json: solve_mpqp, scaling included), `plcbc cmd s` the whole
command's wall time (process start, YAML parsing, law writing; about 0.03-0.05 s of it is the
binary's start-up); `PPOPT s` is MPQP_Program's construction (its constraint processing) plus
solve_mpqp, in the child, without the interpreter's start or the imports; ratio = PPOPT s /
plcbc s.

How PPOPT is run (nothing in PPOPT_DIR is changed; all of it happens in the child process):
  - LPs: PPOPT's 'glpk' back-end (cvxopt.solvers.lp with GLPK), its default when cvxopt is
    installed: Solver({'lp': 'glpk', 'qp': 'quadprog'}).
  - QPs: PPOPT's 'quadprog' back-end, with a module named quadprog put in sys.modules that
    provides quadprog.solve_qp (quadprog is not packaged in Debian, daqp neither). It solves the
    strictly convex QP exactly as a least-distance problem via scipy.optimize.nnls (Lawson &
    Hanson 1974, ch. 23): an active-set method, so inactive multipliers are exactly 0 as
    quadprog's (PPOPT reads the active set from them). The graph algorithm uses QPs only to
    find its first active sets (100 sampled parameters); the combinatorial algorithm uses none.
    --self-test compares it with cvxopt.solvers.qp on random QPs.
  - PPOPT's critical_region.CriticalRegion.is_full_dimension calls chebyshev_ball with its
    default back-end, 'gurobi' (not installed): that one name is rebound to the same function
    with deterministic_solver='glpk'.
  - pathos (imported at module load by PPOPT's parallel solvers, which solve_mpqp imports but
    this script does not run) is stubbed if missing: its Pool raises if ever used.
  - PPOPT's graph algorithm draws its starting parameters from numpy.random.default_rng()
    without a seed; the child seeds it (0) so that a run can be repeated.
Region counts are compared as sets of active sets (PPOPT's rows mapped back to the file's rows:
PPOPT rescales rows and removes redundant ones; rows identical up to a positive factor count
as one, as plcbc merges them). For a difference, every region found by one tool only is
checked at its Chebyshev centre c independently of both tools: the KKT conditions of its active
set at c in exact rational arithmetic on the file's numbers (positive multipliers and slacks:
the set is the optimal one at c, and an exact ball around c lies in its region), and which
region of the other law holds c, with its error against that exact z*(c).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

DEFAULT_CASES = [
    "mpc:double_integrator_n5", "mpc:pendulum_n3", "mpc:double_integrator_n10",
    "mpc:mass_spring_2m_n4",
    "fixture:ppopt_factory", "fixture:ppopt_simple", "fixture:ppopt_portfolio",
    "fixture:ppopt_nnls", "fixture:bemporad2002_7_1",
    "random:10:30:4:3.0:1", "random:10:30:4:3.0:2", "random:10:30:4:3.0:3",
]


# ---------------------------------------------------------------------------------------------
# random_problem of tests/mpqp/general_mpqp_random_test.cpp, bit for bit

class _Mt19937Normal:
    """std::mt19937(seed) with libstdc++'s std::normal_distribution<double>(0, 1)."""

    def __init__(self, seed):
        self._bg = np.random.MT19937()
        self._bg._legacy_seeding(seed)  # = std::mt19937(seed)'s init_genrand
        self._buf, self._pos = [], 0
        self._saved = None

    def _u32(self):
        if self._pos == len(self._buf):
            self._buf, self._pos = self._bg.random_raw(4096).tolist(), 0
        self._pos += 1
        return self._buf[self._pos - 1]

    def _canonical(self):
        # std::generate_canonical<double, 53>: two 32-bit draws, (g1 + g2 2^32) / 2^64
        s = self._u32() + self._u32() * 2.0 ** 32
        r = s / 2.0 ** 64
        return r if r < 1.0 else math.nextafter(1.0, 0.0)

    def __call__(self):
        if self._saved is not None:
            v, self._saved = self._saved, None
            return v
        while True:  # Marsaglia's polar method, as libstdc++ writes it
            x = 2.0 * self._canonical() - 1.0
            y = 2.0 * self._canonical() - 1.0
            r2 = x * x + y * y
            if r2 <= 1.0 and r2 != 0.0:
                break
        mult = math.sqrt(-2.0 * math.log(r2) / r2)
        self._saved = x * mult
        return y * mult

    def randn(self, r, c):
        return np.array([[self() for _ in range(c)] for _ in range(r)])


def random_problem(seed, nz, m, nt, slack):
    g = _Mt19937Normal(seed)
    M = g.randn(nz, nz)
    H = M.T @ M + np.eye(nz)
    f = g.randn(nz, 1)[:, 0]
    F = g.randn(nz, nt)
    A = g.randn(m, nz)
    b = slack * np.ones(m) + np.abs(g.randn(m, 1)[:, 0])
    B = g.randn(m, nt)
    return dict(name=f"random{seed}", H=H, f=f, F=F, A=A, b=b, B=B,
                theta_min=-np.ones(nt), theta_max=np.ones(nt))


# ---------------------------------------------------------------------------------------------
# MPC problem -> condensed general mpQP (src/control/condense.cpp, row for row)

def _num(v):
    return float(v)  # the law file writes infinite bounds as "inf" / "-inf"


def condense(p):
    A = np.array(p["A"], float)
    B = np.array(p["B"], float)
    n, m = B.shape
    N = int(p["horizon"])
    c = np.array(p.get("c", [0.0] * n), float)
    Q = np.array(p["Q"], float)
    R = np.array(p["R"], float)
    P = np.array(p["P"], float) if p.get("terminal", "none") != "none" else None
    x_min = np.array([_num(v) for v in p["x_min"]])
    x_max = np.array([_num(v) for v in p["x_max"]])
    u_min = np.array([_num(v) for v in p["u_min"]])
    u_max = np.array([_num(v) for v in p["u_max"]])
    Phi = np.zeros((N * n, n))
    Gam = np.zeros((N * n, N * m))
    drift = np.zeros(N * n)
    Ak = np.eye(n)
    dk = np.zeros(n)
    for k in range(N):
        dk = A @ dk + c
        Ak = A @ Ak
        Phi[k * n:(k + 1) * n] = Ak
        drift[k * n:(k + 1) * n] = dk
        AjB = B.copy()
        for j in range(k, -1, -1):
            Gam[k * n:(k + 1) * n, j * m:(j + 1) * m] = AjB
            AjB = A @ AjB
    Qbar = np.zeros((N * n, N * n))
    for k in range(N - 1):
        Qbar[k * n:(k + 1) * n, k * n:(k + 1) * n] = Q
    if P is not None:
        Qbar[(N - 1) * n:, (N - 1) * n:] = P
    Rbar = np.kron(np.eye(N), R)
    QG = Qbar @ Gam
    H = 2.0 * (Gam.T @ QG + Rbar)
    H = 0.5 * (H + H.T)
    Fx = 2.0 * Phi.T @ QG          # n x Nm: the objective's x'F U
    f = 2.0 * QG.T @ drift
    G, W, E = [], [], []
    for k in range(N):
        for j in range(m):
            g = np.zeros(N * m)
            g[k * m + j] = 1.0
            if np.isfinite(u_max[j]):
                G.append(g); W.append(u_max[j]); E.append(np.zeros(n))
            if np.isfinite(u_min[j]):
                G.append(-g); W.append(-u_min[j]); E.append(np.zeros(n))
    for k in range(N):
        for j in range(n):
            row = k * n + j
            if np.isfinite(x_max[j]):
                G.append(Gam[row]); W.append(x_max[j] - drift[row]); E.append(-Phi[row])
            if np.isfinite(x_min[j]):
                G.append(-Gam[row]); W.append(-x_min[j] + drift[row]); E.append(Phi[row])
    box = p["parameter_box"]
    return dict(name=p["name"], H=H, f=f, F=Fx.T, A=np.array(G), b=np.array(W), B=np.array(E),
                theta_min=np.array(box["min"], float), theta_max=np.array(box["max"], float),
                output=m)


# ---------------------------------------------------------------------------------------------
# problem files

def write_yaml(prob, path):
    def mat(M):
        return "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]"
                               for row in np.atleast_2d(M)) + "]"

    def vec(v):
        return "[" + ", ".join(repr(float(x)) for x in np.ravel(v)) + "]"

    lines = ["# Written by bench/ppopt_compare.py", "kind: mpqp", f"name: {prob['name']}",
             f"H: {mat(prob['H'])}", f"f: {vec(prob['f'])}", f"F: {mat(prob['F'])}",
             f"A: {mat(prob['A'])}", f"b: {vec(prob['b'])}", f"B: {mat(prob['B'])}",
             f"theta_min: {vec(prob['theta_min'])}", f"theta_max: {vec(prob['theta_max'])}"]
    if prob.get("output"):
        lines.append(f"output: {int(prob['output'])}")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def read_mpqp_yaml(path):
    import yaml
    with open(path) as fh:
        d = yaml.safe_load(fh)
    H = np.array(d["H"], float)
    if H.ndim == 1:
        H = np.diag(H)
    nz = H.shape[0]
    A = np.array(d["A"], float)
    nt = len(d["theta_min"])
    m = A.shape[0]
    return dict(name=d["name"], H=H, f=np.array(d.get("f", [0.0] * nz), float),
                F=np.array(d["F"], float) if "F" in d else np.zeros((nz, nt)),
                A=A, b=np.array(d["b"], float),
                B=np.array(d["B"], float) if "B" in d else np.zeros((m, nt)),
                theta_min=np.array(d["theta_min"], float),
                theta_max=np.array(d["theta_max"], float), output=d.get("output"))


def canonical_rows(prob):
    """canon[j]: the first row identical to row j of [A, -B, b] up to a positive factor."""
    M = np.hstack([prob["A"], -prob["B"], prob["b"][:, None]])
    nrm = np.linalg.norm(M[:, :-1], axis=1)
    nrm[nrm == 0] = 1.0
    U = M / nrm[:, None]
    canon = list(range(len(U)))
    for j in range(len(U)):
        for i in range(j):
            if canon[i] == i and np.allclose(U[i], U[j], rtol=1e-9, atol=1e-12):
                canon[j] = i
                break
    return canon


def canonical_set(rows, canon):
    return tuple(sorted({canon[j] for j in rows}))


# ---------------------------------------------------------------------------------------------
# the child process that runs PPOPT

def install_quadprog_shim():
    """A module `quadprog` with quadprog.solve_qp's interface, for a strictly convex QP.

    quadprog.solve_qp(G, a, C, b, meq): min 1/2 x'Gx - a'x s.t. C'x >= b; returns
    (x, f, xu, iterations, lagrangian, iact). Here with meq = 0 only (PPOPT's programs in this
    benchmark have no equalities; raises otherwise). With G = LL', x0 = G^{-1}a and
    u = L'(x - x0) it is the least-distance problem min 1/2|u|^2 s.t. (C'L^{-T}) u >= b - C'x0,
    solved through its dual NNLS (Lawson & Hanson, ch. 23) by scipy.optimize.nnls; the
    multipliers are the NNLS weights scaled by 1/(1 - h'w) and are exactly 0 off its passive set.
    """
    import types

    import scipy.linalg
    from scipy.optimize import nnls

    def solve_qp(G, a, C=None, b=None, meq=0, factorized=False):
        if factorized:
            raise NotImplementedError("quadprog shim: factorized=True")
        if meq:
            raise NotImplementedError("quadprog shim: equality constraints")
        G = np.asarray(G, float)
        a = np.asarray(a, float).ravel()
        try:
            L = np.linalg.cholesky(G)
        except np.linalg.LinAlgError:
            raise ValueError("matrix G is not positive definite")
        x0 = scipy.linalg.cho_solve((L, True), a)
        if C is None or np.size(C) == 0:
            return x0, -0.5 * a @ x0, x0, np.array([1, 0]), np.zeros(0), np.zeros(0, int)
        C = np.asarray(C, float)
        b = np.asarray(b, float).ravel()
        Mt = scipy.linalg.solve_triangular(L, C, lower=True)   # (C'L^{-T})' = L^{-1}C, n x m
        h = b - C.T @ x0
        n, m = Mt.shape
        E = np.vstack([Mt, h[None, :]])
        rhs = np.zeros(n + 1)
        rhs[n] = 1.0
        w, _ = nnls(E, rhs, maxiter=50 * (m + n + 1))
        r = E @ w - rhs
        if not (r[n] < -1e-12 * max(1.0, np.abs(h).max())):
            raise ValueError("constraints are inconsistent, no solution")
        lam = w / (-r[n])
        u = -r[:n] / r[n]
        x = x0 + scipy.linalg.solve_triangular(L.T, u, lower=False)
        active = np.flatnonzero(lam > 0)
        if active.size:  # polish: the active rows' equalities hold exactly (least squares)
            Ca = C[:, active]
            Kkt = np.block([[G, -Ca], [Ca.T, np.zeros((active.size, active.size))]])
            sol = np.linalg.lstsq(Kkt, np.concatenate([a, b[active]]), rcond=None)[0]
            xp, lp = sol[:n], sol[n:]
            if np.all(lp >= 0) and np.all(C.T @ xp - b >= -1e-9 * (1 + np.abs(b))):
                x = xp
                lam = np.zeros(m)
                lam[active] = lp
        fval = 0.5 * x @ G @ x - a @ x
        return x, fval, x0, np.array([1, 0]), lam, active + 1

    mod = types.ModuleType("quadprog")
    mod.solve_qp = solve_qp
    mod.__doc__ = "plcbc bench: quadprog.solve_qp on scipy.optimize.nnls (ppopt_compare.py)"
    sys.modules["quadprog"] = mod
    return solve_qp


def import_ppopt(ppopt_dir):
    import types
    install_quadprog_shim()
    try:
        import pathos  # noqa: F401
    except ImportError:
        class _Pool:
            def __init__(self, *a, **k):
                raise RuntimeError("pathos is stubbed by ppopt_compare.py (parallel solvers unused)")
        pa = types.ModuleType("pathos")
        pm = types.ModuleType("pathos.multiprocessing")
        pm.ProcessingPool = _Pool
        pa.multiprocessing = pm
        sys.modules["pathos"] = pa
        sys.modules["pathos.multiprocessing"] = pm
    import cvxopt  # noqa: F401  (PPOPT's glpk back-end)
    sys.path.insert(0, os.path.join(ppopt_dir, "src"))
    import ppopt.critical_region as cr
    from ppopt.utils.chebyshev_ball import chebyshev_ball

    def chebyshev_ball_glpk(*args, **kw):
        kw.setdefault("deterministic_solver", "glpk")
        return chebyshev_ball(*args, **kw)

    cr.chebyshev_ball = chebyshev_ball_glpk
    import ppopt.mplp_program as mplp
    orig_rng = np.random.default_rng

    # ppopt.mplp_program's `numpy`: numpy itself but for random.default_rng(), seeded
    sn = types.ModuleType("numpy")
    sn.__dict__.update(np.__dict__)
    sr = types.ModuleType("numpy.random")
    sr.__dict__.update(np.random.__dict__)
    sr.default_rng = lambda seed=None: orig_rng(0 if seed is None else seed)
    sn.random = sr
    mplp.numpy = sn
    return mplp


def ppopt_worker(ppopt_dir, npz_path, algo, out_path):
    import io
    import contextlib
    import warnings
    warnings.simplefilter("ignore")
    import_ppopt(ppopt_dir)
    from ppopt.mpqp_program import MPQP_Program
    from ppopt.mp_solvers.solve_mpqp import mpqp_algorithm, solve_mpqp
    from ppopt.solver import Solver
    d = np.load(npz_path)
    nt = d["theta_min"].size
    A_t = np.vstack([np.eye(nt), -np.eye(nt)])
    b_t = np.concatenate([d["theta_max"], -d["theta_min"]])[:, None]
    solver = Solver({"lp": "glpk", "qp": "quadprog"})
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        prog = MPQP_Program(d["A"], d["b"][:, None], d["f"][:, None], d["F"], d["H"], A_t, b_t,
                            d["B"], solver=solver)
        t1 = time.perf_counter()
        sol = solve_mpqp(prog, getattr(mpqp_algorithm, algo))
    t2 = time.perf_counter()
    # PPOPT's rows -> the file's rows (PPOPT scales rows by |[A, -F]| and drops redundant ones)
    Mo = np.hstack([d["A"], -d["B"], d["b"][:, None]])
    no = np.linalg.norm(Mo[:, :-1], axis=1)
    no[no == 0] = 1.0
    Mo = Mo / no[:, None]
    Mp = np.hstack([prog.A, -prog.F, prog.b])
    npn = np.linalg.norm(Mp[:, :-1], axis=1)
    npn[npn == 0] = 1.0
    Mp = Mp / npn[:, None]
    row_map = []
    for i in range(len(Mp)):
        dist = np.abs(Mo - Mp[i]).max(axis=1)
        j = int(np.argmin(dist))
        row_map.append(j if dist[j] < 1e-7 else -1)
    regions = []
    for r in sol.critical_regions:
        regions.append(dict(active_set=[int(i) for i in r.active_set],
                            rows=[row_map[int(i)] for i in r.active_set],
                            E=r.E.tolist(), f=r.f.ravel().tolist(),
                            A=r.A.tolist(), b=r.b.ravel().tolist()))
    out = dict(algorithm=algo, regions=regions, n_regions=len(regions), build_s=t1 - t0,
               solve_s=t2 - t1, total_s=t2 - t0, rows_kept=len(row_map),
               equalities=len(prog.equality_indices), unmapped_rows=row_map.count(-1),
               backends=dict(solver.solvers))
    with open(out_path, "w") as fh:
        json.dump(out, fh)


def self_test(ppopt_dir):
    """The quadprog shim against cvxopt.solvers.qp on random strictly convex QPs."""
    solve_qp = install_quadprog_shim()
    from cvxopt import matrix, solvers
    solvers.options.update(show_progress=False, abstol=1e-12, reltol=1e-12, feastol=1e-12)
    rng = np.random.default_rng(5)
    worst = 0.0
    for t in range(300):
        n, m = int(rng.integers(1, 12)), int(rng.integers(1, 40))
        M = rng.standard_normal((n, n))
        G = M.T @ M + 0.1 * np.eye(n)
        a = rng.standard_normal(n) * 3
        C = rng.standard_normal((n, m))
        b = -np.abs(rng.standard_normal(m))
        x, fval, _, _, lam, _ = solve_qp(G, a, C, b)
        ref = solvers.qp(matrix(G), matrix(-a), matrix(-C.T), matrix(-b))
        xr = np.array(ref["x"]).ravel()
        err = np.abs(x - xr).max() / (1 + np.abs(xr).max())
        kkt = np.abs(G @ x - a - C @ lam).max()
        assert err < 1e-6 and kkt < 1e-8 and lam.min() >= 0, (t, err, kkt)
        assert np.all(C.T @ x - b >= -1e-9)
        worst = max(worst, err)
    print(f"quadprog shim: 300 random QPs, max |x - x_cvxopt| / (1 + |x|) = {worst:.1e}, KKT holds")
    import_ppopt(ppopt_dir)
    print("PPOPT imports with the shim, cvxopt/GLPK and the stubs")


# ---------------------------------------------------------------------------------------------
# the independent check of a region

def cheb_center(E, f):
    from scipy.optimize import linprog
    E = np.asarray(E, float)
    f = np.asarray(f, float)
    nrm = np.linalg.norm(E, axis=1)
    c = np.zeros(E.shape[1] + 1)
    c[-1] = -1
    res = linprog(c, A_ub=np.hstack([E, nrm[:, None]]), b_ub=f,
                  bounds=[(None, None)] * E.shape[1] + [(0, None)], method="highs")
    return (res.x[:-1], res.x[-1]) if res.status == 0 else (None, 0.0)


def _solve_exact(K, R):
    """Gauss-Jordan elimination in rationals: K X = R."""
    n = len(K)
    M = [list(K[i]) + list(R[i]) for i in range(n)]
    for c in range(n):
        piv = next((r for r in range(c, n) if M[r][c] != 0), None)
        if piv is None:
            return None
        M[c], M[piv] = M[piv], M[c]
        pv = M[c][c]
        M[c] = [v / pv for v in M[c]]
        for r in range(n):
            if r != c and M[r][c] != 0:
                fac = M[r][c]
                M[r] = [x - fac * y for x, y in zip(M[r], M[c])]
    return [row[n:] for row in M]


def exact_kkt(prob, S, th):
    """The KKT point of active set S at parameter th, in exact rational arithmetic on the file's
    doubles: (z, multipliers of S, slacks of every row), or None if S's KKT matrix is singular.
    With H positive definite, S is THE optimal active set at th when its multipliers are > 0
    and the other rows' slacks are > 0 (then z is z*(th) exactly)."""
    from fractions import Fraction as Fr
    H, f, F, A, b, B = (prob[k] for k in ("H", "f", "F", "A", "b", "B"))
    n, k, nt = H.shape[0], len(S), B.shape[1]
    q = [Fr(float(t)) for t in th]
    K = [[Fr(float(H[i, j])) for j in range(n)] + [Fr(float(A[S[a], i])) for a in range(k)]
         for i in range(n)] + \
        [[Fr(float(A[S[a], j])) for j in range(n)] + [Fr(0)] * k for a in range(k)]
    rhs = [[-Fr(float(f[i])) - sum(Fr(float(F[i, j])) * q[j] for j in range(nt))]
           for i in range(n)] + \
          [[Fr(float(b[S[a]])) + sum(Fr(float(B[S[a], j])) * q[j] for j in range(nt))]
           for a in range(k)]
    X = _solve_exact(K, rhs)
    if X is None:
        return None
    z, lam = [r[0] for r in X[:n]], [r[0] for r in X[n:]]
    slack = [Fr(float(b[i])) + sum(Fr(float(B[i, j])) * q[j] for j in range(nt))
             - sum(Fr(float(A[i, j])) * z[j] for j in range(n)) for i in range(len(b))]
    return z, lam, slack


def exact_inradius_bound(prob, S, th, canon):
    """Exact distances from th to the hyperplanes of S's critical region (multipliers = 0,
    inactive slacks = 0; both affine in th, gradients by exact differences), their minimum:
    > 0 proves th interior to the region, with a ball of that radius (up to the norms' float)."""
    from fractions import Fraction as Fr
    base = exact_kkt(prob, S, th)
    if base is None:
        return None
    inactive = [i for i in range(len(base[2])) if canon[i] not in S]
    vals = list(base[1]) + [base[2][i] for i in inactive]
    grads = []
    for j in range(len(th)):
        tj = np.array(th, float)
        tj[j] += 1.0
        kj = exact_kkt(prob, S, tj)
        dj = Fr(float(tj[j])) - Fr(float(th[j]))
        grads.append([(v1 - v0) / dj for v1, v0 in
                      zip(list(kj[1]) + [kj[2][i] for i in inactive], vals)])
    G = np.array([[float(g) for g in col] for col in grads]).T
    v = np.array([float(x) for x in vals])
    return float((v / np.maximum(np.linalg.norm(G, axis=1), 1e-300)).min())


def law_at(regions, th, key_H, key_k, affine, tol=1e-9):
    for i, r in enumerate(regions):
        if np.all(np.asarray(r[key_H]) @ th <= np.asarray(r[key_k]) + tol):
            return i, affine(r, th)
    return None, None


def plcbc_z(r, th):
    return np.asarray(r["F"]) @ th + np.asarray(r["g"])


def ppopt_z(r, th):
    return np.asarray(r["A"]) @ th + np.asarray(r["b"])


def diagnose(prob, canon, law, pp, only_plcbc, only_ppopt):
    """For each region of one tool only: its Chebyshev centre c, the exact KKT check of its
    active set at c (rational arithmetic), and what the other tool's law gives at c."""
    lines = []
    by_set_plcbc = {canonical_set(r["active_set"], canon): r for r in law["regions"]}
    by_set_pp = {canonical_set(r["rows"], canon): r for r in pp["regions"]}
    for tag, sets, src in (("plcbc only", only_plcbc, by_set_plcbc),
                           ("PPOPT only", only_ppopt, by_set_pp)):
        for s in sorted(sets):
            r = src[s]
            if tag == "plcbc only":
                th, rad = np.asarray(r["chebyshev_center"]), r["chebyshev_radius"]
            else:
                th, rad = cheb_center(r["E"], r["f"])
            if th is None:
                lines.append(f"  {tag} {list(s)}: no interior (Chebyshev LP failed)")
                continue
            kkt = exact_kkt(prob, list(s), th)
            if kkt is None:
                lines.append(f"  {tag} {list(s)}: its KKT matrix is singular (LICQ fails)")
                continue
            z, lam, slack = kkt
            inactive = [i for i in range(len(slack)) if canon[i] not in s]
            ml = float(min(lam)) if lam else float("inf")
            ms = float(min(slack[i] for i in inactive)) if inactive else float("inf")
            optimal = ml > 0 and ms > 0 and all(slack[i] == 0 for i in s)
            zx = np.array([float(v) for v in z])
            ib = exact_inradius_bound(prob, list(s), th, canon) if optimal else None
            i1, z1 = law_at(law["regions"], th, "H", "k", plcbc_z, tol=0.0)
            i2, z2 = law_at(pp["regions"], th, "E", "f", ppopt_z, tol=0.0)

            def err(zz):
                return "-" if zz is None else f"{np.abs(zz - zx).max():.1e}"
            lines.append(
                f"  {tag} {list(s)}: Chebyshev radius {rad:.2e} at c; exactly at c its min "
                f"multiplier {ml:.2e}, min inactive slack {ms:.2e}: "
                + (f"optimal there, a ball of radius {ib:.2e} in its region" if optimal
                   else "NOT the optimal active set there")
                + f"; |z*(c)| {np.abs(zx).max():.2g}; c in plcbc region "
                f"{i1 if i1 is not None else 'none'} (err {err(z1)}), PPOPT region "
                f"{i2 if i2 is not None else 'none'} (err {err(z2)})")
    return lines


# ---------------------------------------------------------------------------------------------
# the driver

def build_case(case, plcbc, work):
    kind, _, rest = case.partition(":")
    expect = None
    if kind == "mpc":
        src = os.path.join(ROOT, "configs", rest + ".yaml")
        law_path = os.path.join(work, rest + "_mpc.json")
        out = subprocess.run([plcbc, "solve", src, "-o", law_path, "--json", "--threads", "1",
                              "--quiet"], capture_output=True, text=True, check=True)
        expect = json.loads(out.stdout)["regions"]
        with open(law_path) as fh:
            prob = condense(json.load(fh)["problem"])
        name = rest
    elif kind == "fixture":
        prob = read_mpqp_yaml(os.path.join(ROOT, "tests", "mpqp", "fixtures", "mpqp",
                                           rest + ".yaml"))
        name = rest
    elif kind == "random":
        nz, m, nt, slack, seed = rest.split(":")
        prob = random_problem(int(seed), int(nz), int(m), int(nt), float(slack))
        name = f"random{nz}x{m}x{nt}_s{float(slack):g}_seed{seed}"
        prob["name"] = name
    else:
        raise SystemExit(f"unknown case kind '{kind}' in '{case}'")
    yaml_path = os.path.join(work, name + ".yaml")
    write_yaml(prob, yaml_path)
    npz_path = os.path.join(work, name + ".npz")
    np.savez(npz_path, **{k: prob[k] for k in ("H", "f", "F", "A", "b", "B", "theta_min",
                                              "theta_max")})
    return name, prob, yaml_path, npz_path, expect


def run_plcbc(plcbc, yaml_path, law_path, timeout, repeat):
    best = None
    for _ in range(repeat):
        cmd = [plcbc, "solve", yaml_path, "-o", law_path, "--json", "--threads", "1", "--quiet",
               "--time-limit", str(timeout)]
        t0 = time.perf_counter()
        out = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if out.returncode == 3:  # incomplete: written with its status, to compare it all the same
            t0 = time.perf_counter()
            out = subprocess.run(cmd + ["--allow-incomplete"], capture_output=True, text=True)
            wall = time.perf_counter() - t0
        if out.returncode != 0:
            return dict(status=f"exit {out.returncode}: {out.stderr.strip()[:200]}", wall=wall)
        info = json.loads(out.stdout)
        if best is None or info["seconds"] < best["seconds"]:
            best = dict(status=info["status"], wall=wall, seconds=info["seconds"],
                        regions=info["regions"])
        if wall > 10:
            break
    with open(law_path) as fh:
        best["law"] = json.load(fh)
    return best


def run_ppopt(ppopt_dir, npz_path, algo, out_path, timeout, repeat):
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        try:
            p = subprocess.run([sys.executable, os.path.abspath(__file__), ppopt_dir, "--worker",
                                npz_path, algo, out_path], capture_output=True, text=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            return dict(status=f"> {timeout:g} s (killed)", wall=time.perf_counter() - t0)
        if p.returncode != 0:
            return dict(status="failed: " + (p.stderr.strip().splitlines() or ["?"])[-1][:200])
        with open(out_path) as fh:
            res = json.load(fh)
        if best is not None and res["n_regions"] != best["n_regions"]:
            best.setdefault("counts", [best["n_regions"]]).append(res["n_regions"])
        if best is None or res["total_s"] < best["total_s"]:
            res["counts"] = best.get("counts") if best else None
            best = res
        if res["total_s"] > 10:
            break
    best["status"] = "ok"
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("ppopt_dir")
    ap.add_argument("--plcbc", default=os.path.join(ROOT, "build", "plcbc"))
    ap.add_argument("--cases", default=",".join(DEFAULT_CASES))
    ap.add_argument("--algorithms", default="graph")
    ap.add_argument("--timeout", type=float, default=1200.0)
    ap.add_argument("--repeat", type=int, default=3,
                    help="best of N runs of each tool (one run once a run takes over 10 s)")
    ap.add_argument("--workdir")
    ap.add_argument("--reuse", action="store_true",
                    help="take PPOPT's results already in --workdir instead of running it")
    ap.add_argument("--markdown", action="store_true", help="print the table as markdown")
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("--worker", nargs=3, metavar=("NPZ", "ALGO", "OUT"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    ppopt_dir = os.path.abspath(a.ppopt_dir)
    if a.worker:
        ppopt_worker(ppopt_dir, a.worker[0], a.worker[1], a.worker[2])
        return
    if not os.path.isfile(os.path.join(ppopt_dir, "src", "ppopt", "mpqp_program.py")):
        raise SystemExit(f"no {ppopt_dir}/src/ppopt/mpqp_program.py (is it a PPOPT checkout?)")
    if a.self_test:
        self_test(ppopt_dir)
        return
    work = a.workdir or tempfile.mkdtemp(prefix="ppopt_compare_")
    os.makedirs(work, exist_ok=True)
    algos = [s for s in a.algorithms.split(",") if s]
    head = ["case", "nz x m x nth", "plcbc regions"] + [f"PPOPT {al} regions" for al in algos] \
        + ["plcbc s", "plcbc cmd s"] + [f"PPOPT {al} s" for al in algos] \
        + [f"ratio {al}" for al in algos]
    rows, notes = [], []
    load0 = os.getloadavg()[0]
    for case in [c for c in a.cases.split(",") if c]:
        name, prob, yaml_path, npz_path, expect = build_case(case, a.plcbc, work)
        canon = canonical_rows(prob)
        dims = f"{prob['A'].shape[1]} x {prob['A'].shape[0]} x {prob['B'].shape[1]}"
        pl = run_plcbc(a.plcbc, yaml_path, os.path.join(work, name + "_law.json"), a.timeout,
                       a.repeat)
        if expect is not None and pl.get("regions") != expect:
            notes.append(f"{name}: the condensed file gives {pl.get('regions')} regions, "
                         f"the MPC file {expect}")
        pl_regions = pl.get("regions", pl["status"])
        if pl["status"] != "solved":
            pl_regions = f"{pl_regions} ({pl['status']})"
        counts, times, ratios = [], [], []
        for al in algos:
            pp_path = os.path.join(work, f"{name}_{al}.json")
            if a.reuse and os.path.exists(pp_path):
                with open(pp_path) as fh:
                    pp = dict(json.load(fh), status="ok")
            else:
                pp = run_ppopt(ppopt_dir, npz_path, al, pp_path, a.timeout, a.repeat)
            print(f"# {name} {al}: PPOPT {pp['status']}", file=sys.stderr, flush=True)
            if pp["status"] != "ok":
                counts.append(pp["status"])
                times.append("-")
                ratios.append("-")
                continue
            counts.append(str(pp["n_regions"]))
            if pp.get("counts"):
                notes.append(f"{name} {al}: PPOPT's region count varied over the runs: "
                             f"{pp['counts']}")
            times.append(f"{pp['total_s']:.3g}")
            ratios.append(f"{pp['total_s'] / pl['seconds']:.0f}x" if "seconds" in pl else "-")
            if pp["unmapped_rows"] or pp["equalities"]:
                notes.append(f"{name} {al}: {pp['unmapped_rows']} PPOPT rows not mapped to the "
                             f"file, {pp['equalities']} implicit equalities")
            if "law" in pl:
                s1 = {canonical_set(r["active_set"], canon) for r in pl["law"]["regions"]}
                s2 = {canonical_set(r["rows"], canon) for r in pp["regions"]}
                if s1 != s2:
                    notes.append(f"{name} {al}: {len(s1 - s2)} active sets only in plcbc's law, "
                                 f"{len(s2 - s1)} only in PPOPT's")
                    notes += diagnose(prob, canon, pl["law"], pp, s1 - s2, s2 - s1)[:40]
                else:
                    notes.append(f"{name} {al}: the same {len(s1)} active sets")
        rows.append([name, dims, str(pl_regions)] + counts
                    + [f"{pl['seconds']:.3g}" if "seconds" in pl else "-", f"{pl['wall']:.3g}"]
                    + times + ratios)
        print(f"# {name}: plcbc {pl_regions} regions {pl['wall']:.3g} s", file=sys.stderr,
              flush=True)
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        w = [max(len(str(x)) for x in col) for col in zip(head, *rows)]
        for r in [head] + rows:
            print("  ".join(str(x).ljust(n) for x, n in zip(r, w)))
    print()
    for n in notes:
        print(n)
    print(f"load average (1 min) {load0:.2f} at the start, {os.getloadavg()[0]:.2f} at the end; "
          f"problem files and laws in {work}")


if __name__ == "__main__":
    main()
