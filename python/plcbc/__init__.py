"""plcbc: explicit MPC, its exact neural clone, and RL fine-tuning.

    import numpy as np, plcbc
    problem = plcbc.Problem(A, B, Q, R, horizon=8, x_min=..., x_max=..., u_min=..., u_max=...)
    law = plcbc.solve(problem)            # the explicit law (critical regions)
    qp = plcbc.MpqpProblem(H, A, b, theta_min, theta_max, f=f, F=F, B=B)  # any mpQP
    problem = plcbc.load_problem("p.yaml")  # a problem file of either kind
    u, region = law.evaluate(X)           # X of shape (k, n); NaN and -1 outside
    law.verify(certify=True)["passed"]    # the dict of `plcbc verify --json`
    law.export_c("law.h", prefix="ctl")   # C99 header

    env = plcbc.make_env("pendulum")      # the Gymnasium API, without depending on Gymnasium
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    net = plcbc.clone(law)                # the exact PLCBC network: net.forward(X), net.save(path)
    rows = plcbc.train(my_env, "plcbc", episodes=20, seed=1, out="run", law=law)  # your own env

Errors in the input raise ValueError with the message of the command line.
"""
import os as _os

import numpy as _np

from . import _plcbc
from ._plcbc import Law, MpqpProblem, Problem, env_names, load_problem, solve  # noqa: F401
from ._plcbc import _Env

__all__ = ["Box", "Clone", "Env", "Law", "MpqpProblem", "Problem", "clone", "env_names",
           "load_problem", "make_env", "progress_array", "solve", "train"]
Clone = getattr(_plcbc, "Clone", None)


class Box:
    """A box of real vectors, as gymnasium.spaces.Box: `low`, `high`, `shape`, `dtype`, `sample()`."""

    def __init__(self, low, high, seed=None):
        self.low = _np.asarray(low, dtype=_np.float64)
        self.high = _np.asarray(high, dtype=_np.float64)
        self.shape = self.low.shape
        self.dtype = _np.dtype(_np.float64)
        self._rng = _np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = _np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform in the box (components with an infinite bound: a standard normal there)."""
        low = _np.where(_np.isfinite(self.low), self.low, -1.0)
        high = _np.where(_np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def contains(self, x):
        x = _np.asarray(x, dtype=_np.float64)
        return x.shape == self.shape and bool(_np.all(x >= self.low) and _np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Env:
    """A built-in environment with Gymnasium's API (reset, step, observation_space, action_space).

    Episodes end by truncation after `max_episode_steps` steps. `info` holds the step's
    constraint `violations`, the true `state` and the `mpc_parameter` (the MPC's state).
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, name, mass_error=0.0, demand_noise=0.0):
        self._env = _Env(name, float(mass_error), float(demand_noise))
        self.observation_space = Box(self._env.observation_low, self._env.observation_high)
        self.action_space = Box(self._env.action_low, self._env.action_high)
        self.max_episode_steps = self._env.max_steps
        self._rng = _np.random.default_rng()
        self._started = False

    @property
    def name(self):
        return self._env.name

    def reset(self, seed=None, options=None):
        """Start an episode: the same seed gives the same episode; no seed draws one."""
        if seed is None:
            seed = int(self._rng.integers(0, 2**63))
        elif not isinstance(seed, (int, _np.integer)) or seed < 0:
            raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
        else:
            self._rng = _np.random.default_rng(seed)
            self.action_space.seed(seed)
        self._started = True
        obs = _np.asarray(self._env.reset(int(seed)), dtype=_np.float64)
        return obs, {}

    def step(self, action):
        if not self._started:
            raise RuntimeError("step() before reset()")
        action = _np.asarray(action, dtype=_np.float64).reshape(self.action_space.shape)
        obs, reward, terminated, truncated, info = self._env.step(action)
        return _np.asarray(obs, dtype=_np.float64), float(reward), bool(terminated), bool(truncated), info

    def mpc_problem(self):
        """The MPC problem of this environment's linear model (a Problem)."""
        return self._env.mpc_problem()

    def action_from_mpc(self, u0):
        """The environment's action for the MPC's first input u0."""
        return _np.asarray(self._env.action_from_mpc(_np.asarray(u0, dtype=_np.float64)))

    def close(self):
        pass


def make_env(name, **options):
    """A built-in environment by name ("pendulum", "quadcopter", "traffic", "traffic-sumo" in a
    build with libsumo), with the Gymnasium API.

    Options: mass_error (quadcopter), demand_noise (traffic).
    """
    unknown = set(options) - {"mass_error", "demand_noise"}
    if unknown:
        raise ValueError(f"make_env: unknown option(s) {sorted(unknown)} (mass_error, demand_noise)")
    return Env(name, **options)


def clone(law):
    """The exact PLCBC network of `law` (no training), as `plcbc clone` builds it.

    `net.forward(X)` -> (u, region) for states X of shape (k, n): inside the law's domain the
    law's input and region (law.evaluate), outside the safe answer (law.safe_evaluate);
    `net.save(path)` writes the NET.pt of `plcbc clone LAW -o NET.pt`, `plcbc.Clone.load(path)`
    reads one.
    """
    if not hasattr(_plcbc, "clone"):
        raise RuntimeError("plcbc.clone: this plcbc was built without libtorch")
    return _plcbc.clone(law)


# progress.csv's columns that hold real numbers (the others are counts; docs/rl.md).
_FLOAT_COLUMNS = frozenset({"return", "eval_return", "seconds", "eval_violations"})


def progress_array(rows):
    """Progress rows as a numpy structured array with progress.csv's columns, in its order.

    rows: plcbc.train's list of dicts, or the path of a progress.csv (read by the trainer's own
    parser). Counts are int64, the rest float64; an empty cell (None: no evaluation that
    episode) is NaN.
    """
    if not hasattr(_plcbc, "progress_header"):
        raise RuntimeError("plcbc.progress_array: this plcbc was built without libtorch")
    if isinstance(rows, (str, _os.PathLike)):
        rows = _plcbc.read_progress(_os.fspath(rows))
    columns = _plcbc.progress_header().split(",")
    dtype = _np.dtype([(c, _np.float64 if c in _FLOAT_COLUMNS else _np.int64) for c in columns])
    out = _np.empty(len(rows), dtype=dtype)
    for i, row in enumerate(rows):
        if not isinstance(row, dict) or set(row) != set(columns):
            raise ValueError(f"rows[{i}]: expected a dict with progress.csv's columns {columns}")
        out[i] = tuple(_np.nan if row[c] is None else row[c] for c in columns)
    return out


def _variant_configs(env, algo, variant):
    """The files `plcbc train --env ENV --algo ALGO --variant NAME` applies: the per-env
    configs/rl/ENV/ALGO.yaml (when there is one), then configs/rl/ENV/variants/NAME.yaml.
    ENV is the env's `name` (a built-in env's), or given as variant="ENV/NAME"."""
    if not isinstance(variant, str) or not variant:
        raise ValueError(f"variant: expected a variant name, got {variant!r}")
    env_name, _, name = variant.rpartition("/")
    if not env_name:
        env_name = getattr(env, "name", None)
    if env_name not in env_names():
        raise ValueError(
            f"variant '{variant}': the variants are those of a built-in env "
            f"({', '.join(env_names())}) and this env's name is {env_name!r}; "
            f"name the env as variant='ENV/{name}'")
    directory = _os.path.join(_plcbc.source_dir, "configs", "rl", env_name)
    variants_dir = _os.path.join(directory, "variants")
    known = sorted(f[:-5] for f in (_os.listdir(variants_dir) if _os.path.isdir(variants_dir)
                                    else []) if f.endswith(".yaml"))
    if name not in known:
        raise ValueError(f"variant '{variant}': unknown variant of {env_name} "
                         f"(configs/rl/{env_name}/variants/: {', '.join(known) or 'none'})")
    files = []
    per_env = _os.path.join(directory, f"{algo}.yaml")
    if _os.path.isfile(per_env):
        files.append(per_env)
    files.append(_os.path.join(variants_dir, f"{name}.yaml"))
    return files


def train(env, algo, episodes, seed, out, problem=None, law=None, to_mpc_state=None, config=None,
          variant=None, resume=False, progress=False, as_array=False):
    """Train on a Python environment with the trainer of `plcbc train`; returns the progress rows.

    env: any object with Gymnasium's API: reset(seed=...) -> (obs, info), step(action) -> (obs,
    reward, terminated, truncated, info), observation_space and action_space with 1-D `low` and
    `high`, and `max_episode_steps` (or spec.max_episode_steps). The trainer resets it with a
    seed at the start of every training and evaluation episode, holding the GIL per call;
    every episode uses this one object, one episode at a time, except with "dppo", whose
    parallel workers each run a copy.deepcopy(env) (to_mpc_state then must not read env).
    algo: "plcbc", "ddpg", "td3", "sp-ddpg", "dppo" or "mpc".
    problem: the plcbc.Problem of the env's linear model; or law: its solved plcbc.Law (the law
    of plcbc, sp-ddpg and mpc; solved from the problem when not given, cached in out/law.json).
    The env's action is the MPC's input: action_space must have the problem's nu components.
    to_mpc_state(obs) -> x: the MPC's state of an observation (default: the observation). The
    law, the network and the safety filter act on x. The violations of a step are the env's
    own count when its info has "violations" (an int), else the problem's state and input bounds
    that x and the action leave (by more than 1e-6).
    config: a YAML file of overrides (or a list of them), as `plcbc train --config`.
    variant: a named variant as `plcbc train --variant NAME`: configs/rl/ENV/ALGO.yaml (when
    present) and configs/rl/ENV/variants/NAME.yaml, applied before `config`. ENV is env.name
    (a built-in env's), or given as "ENV/NAME" (e.g. "pendulum/plcbc-no-filter" for your own
    copy of the pendulum). An unknown variant raises ValueError listing the env's variants.
    out: the run directory, laid out as `plcbc train --out` writes it (progress.csv,
    checkpoint.pt, final_episode.csv, ...); resume=True continues it (same checks as --resume).
    An exception raised by the env (or to_mpc_state) stops the training and is raised here; a
    step returning another arity than 5, or an observation holding NaN, raises ValueError. The
    run directory then resumes from its last checkpoint.
    Returns a list of dicts, one per episode, with progress.csv's columns (None where empty);
    with as_array=True the numpy structured array of progress_array(rows).
    """
    if not hasattr(_plcbc, "train"):
        raise RuntimeError("plcbc.train: this plcbc was built without libtorch")
    if not isinstance(episodes, (int, _np.integer)) or isinstance(episodes, bool):
        raise ValueError(f"episodes: expected an integer, got {episodes!r}")
    if not isinstance(seed, (int, _np.integer)) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    if isinstance(config, (str, _os.PathLike)):
        config = [config]
    config = [_os.fspath(c) for c in config] if config is not None else []
    if variant is not None:
        config = _variant_configs(env, str(algo), variant) + config
    rows = _plcbc.train(env, str(algo), int(episodes), int(seed), _os.fspath(out), problem, law,
                        to_mpc_state, config or None, bool(resume), bool(progress))
    return progress_array(rows) if as_array else rows
