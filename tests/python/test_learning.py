"""The learning part: plcbc.clone (the exact network) and plcbc.train on Python environments."""
import csv
import math
import os
import subprocess

import numpy as np
import pytest

import plcbc

SOURCE = os.environ.get("PLCBC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PENDULUM_CONFIG = os.path.join(SOURCE, "configs", "rl", "pendulum", "plcbc.yaml")


class MT19937_64:
    """std::mt19937_64: the built-in envs draw their starts from it (envs/seeded_rng.h)."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.mt = [seed & self.MASK]
        for i in range(1, 312):
            prev = self.mt[-1]
            self.mt.append((6364136223846793005 * (prev ^ (prev >> 62)) + i) & self.MASK)
        self.index = 312

    def next(self):
        if self.index >= 312:
            mt = self.mt
            for i in range(312):
                x = (mt[i] & 0xFFFFFFFF80000000) | (mt[(i + 1) % 312] & 0x7FFFFFFF)
                mt[i] = mt[(i + 156) % 312] ^ (x >> 1) ^ (0xB5026F5AA96619E9 if x & 1 else 0)
            self.index = 0
        x = self.mt[self.index]
        self.index += 1
        x ^= (x >> 29) & 0x5555555555555555
        x ^= (x << 17) & 0x71D67FFFEDA60000
        x ^= (x << 37) & 0xFFF7EEE000000000
        return (x ^ (x >> 43)) & self.MASK

    def uniform(self, low, high):
        return low + (high - low) * ((self.next() >> 11) * 2.0**-53)


def test_the_generator_is_std_mt19937_64():
    rng = MT19937_64(5489)  # the standard's default seed: its 10000th output is fixed
    for _ in range(9999):
        rng.next()
    assert rng.next() == 9981545732273789042


class PyPendulum:
    """Gymnasium's Pendulum-v1 in Python, with the built-in pendulum's reset draws (mt19937_64
    from the episode seed, where Gymnasium uses numpy's generator): the same seed starts both at
    the same state, and the step is the same arithmetic, so their episodes are equal."""

    def __init__(self, max_episode_steps=200):
        self.observation_space = plcbc.Box([-1.0, -1.0, -8.0], [1.0, 1.0, 8.0])
        self.action_space = plcbc.Box([-2.0], [2.0])
        self.max_episode_steps = max_episode_steps
        self.th = self.thdot = 0.0
        self.steps = 0

    def _obs(self):
        return np.array([np.float32(math.cos(self.th)), np.float32(math.sin(self.th)),
                         np.float32(self.thdot)], dtype=np.float64)

    def mpc_state(self):
        """The MPC's state: the angle normalised into [-pi, pi), the speed."""
        a = (self.th + math.pi) % (2 * math.pi) - math.pi
        return np.array([a - 2 * math.pi if a >= math.pi else a, self.thdot])

    def reset(self, seed=None, options=None):
        rng = MT19937_64(seed)
        self.th = rng.uniform(-math.pi, math.pi)
        self.thdot = rng.uniform(-1.0, 1.0)
        self.steps = 0
        return self._obs(), {}

    def step(self, action):
        u = min(max(float(action[0]), -2.0), 2.0)
        th, thdot = self.th, self.thdot
        an = (th + math.pi) % (2 * math.pi) - math.pi
        costs = an * an + 0.1 * (thdot * thdot) + 0.001 * (u * u)
        g, m, l, dt = 10.0, 1.0, 1.0, 0.05  # the expressions and their order: pendulum.py's
        newthdot = thdot + (3 * g / (2 * l) * math.sin(th) + 3.0 / (m * (l * l)) * u) * dt
        violations = 1 if abs(newthdot) > 8.0 + 1e-6 else 0  # the built-in's count: the clip acts
        newthdot = min(max(newthdot, -8.0), 8.0)
        self.th = th + newthdot * dt
        self.thdot = newthdot
        self.steps += 1
        return (self._obs(), -costs, False, self.steps >= self.max_episode_steps,
                {"violations": violations})


@pytest.fixture(scope="module")
def pendulum_law():
    return plcbc.solve(plcbc.make_env("pendulum").mpc_problem())


def write_config(tmp_path, text):
    path = tmp_path / "overrides.yaml"
    path.write_text(text)
    return [PENDULUM_CONFIG, str(path)]


def builtin_mpc_evaluation(law, episodes, eval_seed=1000000):
    """The mean return of the MPC on the built-in pendulum from the evaluation's seeds (the
    trainer's evaluation episode i has seed eval_seed + i)."""
    env = plcbc.make_env("pendulum")
    returns = []
    for i in range(episodes):
        obs, _ = env.reset(seed=eval_seed + i)
        copy = PyPendulum()
        np.testing.assert_array_equal(copy.reset(seed=eval_seed + i)[0], obs)  # the same start
        state, total, truncated = copy.mpc_state(), 0.0, False
        while not truncated:
            u, _ = law.safe_evaluate(state[None, :])
            _, reward, _, truncated, info = env.step(np.clip(u[0], -2.0, 2.0))
            total += reward
            state = info["mpc_parameter"]
        returns.append(total)
    return float(np.mean(returns))


def test_plcbc_on_a_python_pendulum_starts_at_the_mpc(tmp_path, pendulum_law):
    env = PyPendulum()
    config = write_config(tmp_path, "train:\n  eval_every: 2\n  eval_episodes: 2\n")
    rows = plcbc.train(env, "plcbc", episodes=2, seed=3, out=tmp_path / "run", law=pendulum_law,
                       to_mpc_state=lambda obs: env.mpc_state(), config=config)
    assert [r["episode"] for r in rows] == [0, 1]
    assert rows[0]["steps"] == 200 and rows[1]["eval_return"] is None
    # The untrained network is the law: its evaluation is the MPC's on the built-in env.
    mpc = builtin_mpc_evaluation(pendulum_law, 2)
    assert rows[0]["eval_return"] == pytest.approx(mpc, rel=1e-9)
    assert rows[0]["eval_return"] < -100  # a real episode's cost, not an empty one
    for f in ("progress.csv", "checkpoint.pt", "config.yaml", "run.yaml", "law.json",
              "final_episode.csv"):
        assert (tmp_path / "run" / f).exists(), f
    header = (tmp_path / "run" / "progress.csv").read_text().splitlines()[0]
    assert header.split(",") == list(rows[0].keys())


def test_the_mpc_baseline_equals_the_builtin_pendulum(tmp_path, pendulum_law):
    env = PyPendulum()
    config = write_config(tmp_path, "train:\n  eval_every: 1\n  eval_episodes: 2\n")[1:]
    rows = plcbc.train(env, "mpc", episodes=1, seed=3, out=tmp_path / "run", law=pendulum_law,
                       to_mpc_state=lambda obs: env.mpc_state(), config=config)
    assert rows[0]["eval_return"] == pytest.approx(builtin_mpc_evaluation(pendulum_law, 2),
                                                   rel=1e-12)


def test_the_python_pendulum_trains_as_plcbc_train_does(tmp_path, pendulum_law):
    """Equal transitions, MPC states and violation counts give equal progress rows."""
    overrides = write_config(tmp_path, "train:\n  eval_every: 10\n")[1]
    env = PyPendulum()
    rows = plcbc.train(env, "plcbc", 25, 1, tmp_path / "py", law=pendulum_law,
                       to_mpc_state=lambda obs: env.mpc_state(),
                       config=[PENDULUM_CONFIG, overrides])
    subprocess.run([os.environ["PLCBC_BINARY"], "train", "--env", "pendulum", "--algo", "plcbc",
                    "--episodes", "25", "--seed", "1", "--out", str(tmp_path / "cli"),
                    "--config", overrides, "--quiet"], check=True, capture_output=True)
    with open(tmp_path / "cli" / "progress.csv") as f:
        cli = list(csv.DictReader(f))
    assert sum(int(r["violations"]) for r in cli) > 0  # counted alike (episodes 22 and 24)
    assert rows[-1]["updates"] > 1000
    assert rows[20]["eval_return"] > rows[0]["eval_return"] + 100  # it learnt beyond the MPC
    for py_row, cli_row in zip(rows, cli, strict=True):
        for key, value in py_row.items():
            if key != "seconds":
                assert str(value if value is not None else "") == cli_row[key] or \
                    float(value) == float(cli_row[key]), (py_row["episode"], key)


class Raising(PyPendulum):
    def __init__(self, after):
        super().__init__(max_episode_steps=20)
        self.after, self.calls = after, 0

    def step(self, action):
        self.calls += 1
        if self.calls > self.after:
            raise KeyError("the plant is offline")
        return super().step(action)


def test_an_exception_in_step_stops_training_and_the_run_resumes(tmp_path, pendulum_law):
    config = write_config(tmp_path, "train:\n  eval_every: 100\n  eval_episodes: 1\n"
                                    "  checkpoint_every: 1\n")
    out = tmp_path / "run"
    # Evaluation (20 steps), then episodes 0 and 1 (20 steps each) and half of episode 2.
    def train(env, out, resume=False):
        return plcbc.train(env, "plcbc", 4, 5, out, law=pendulum_law, config=config,
                           to_mpc_state=lambda obs: env.mpc_state(), resume=resume)

    with pytest.raises(KeyError, match="the plant is offline"):
        train(Raising(after=70), out)
    assert len((out / "progress.csv").read_text().splitlines()) == 1 + 2
    resumed = train(Raising(after=10**9), out, resume=True)
    whole = train(Raising(after=10**9), tmp_path / "whole")
    strip = [{k: v for k, v in r.items() if k != "seconds"} for r in resumed]
    assert strip == [{k: v for k, v in r.items() if k != "seconds"} for r in whole]


def test_a_step_of_the_wrong_arity_raises_value_error(tmp_path, pendulum_law):
    class OldApi(PyPendulum):
        def step(self, action):
            obs, reward, terminated, truncated, info = super().step(action)
            return obs, reward, terminated or truncated, info  # gym's old 4-tuple

    env = OldApi()
    with pytest.raises(ValueError, match="env.step: expected a tuple of 5.*got 4 values"):
        plcbc.train(env, "mpc", 1, 0, tmp_path / "run", law=pendulum_law,
                    to_mpc_state=lambda obs: env.mpc_state())


def test_a_nan_observation_raises_value_error(tmp_path, pendulum_law):
    class Broken(PyPendulum):
        def step(self, action):
            obs, *rest = super().step(action)
            obs[2] = np.nan
            return (obs, *rest)

    with pytest.raises(ValueError, match="env.step: observation: component 2 is NaN"):
        plcbc.train(Broken(), "mpc", 1, 0, tmp_path / "run", law=pendulum_law,
                    to_mpc_state=lambda obs: np.array([0.0, 0.0]))


def test_bad_arguments_name_themselves(tmp_path, pendulum_law):
    env = PyPendulum()
    with pytest.raises(ValueError, match="problem: the MPC problem"):
        plcbc.train(env, "ddpg", 1, 0, tmp_path / "b")
    with pytest.raises(ValueError, match=r"env.reset: observation \(the MPC state without "
                                         r"to_mpc_state\): expected 2 numbers"):
        plcbc.train(env, "mpc", 1, 0, tmp_path / "c", law=pendulum_law)
    with pytest.raises(ValueError, match="unknown algorithm 'ppo'"):
        plcbc.train(env, "ppo", 1, 0, tmp_path / "d", law=pendulum_law)


def test_the_clone_is_the_law(tmp_path, pendulum_law):
    net = plcbc.clone(pendulum_law)
    assert net.regions == len(pendulum_law)
    rng = np.random.default_rng(0)
    X = rng.uniform([-math.pi, -8.0], [math.pi, 8.0], size=(2000, 2))
    u_net, r_net = net.forward(X)
    u_law, r_law = pendulum_law.evaluate(X)
    inside = r_law >= 0
    assert inside.mean() > 0.5  # the law's domain: the feasible part of the box
    np.testing.assert_array_equal(r_net[inside], r_law[inside])
    np.testing.assert_allclose(u_net[inside], u_law[inside], rtol=0, atol=1e-9)
    # Beyond the box the network gives the safe answer.
    far = rng.uniform([-9.0, -20.0], [9.0, 20.0], size=(500, 2))
    u_net, r_net = net.forward(far)
    u_safe, r_safe = pendulum_law.safe_evaluate(far)
    np.testing.assert_array_equal(r_net, r_safe)
    np.testing.assert_allclose(u_net, u_safe, rtol=0, atol=1e-9)
    path = tmp_path / "net.pt"
    net.save(str(path))
    again = plcbc.Clone.load(str(path))
    np.testing.assert_array_equal(again.forward(X)[0], net.forward(X)[0])
    with pytest.raises(ValueError, match=r"X: expected shape \(k, 2\)"):
        net.forward(np.zeros((3, 3)))


def test_violations_are_the_problems_bounds_the_step_leaves(tmp_path):
    class Drift:
        """x+ = x + 0.5 whatever the action: from 0, x = 0.5, 1, 1.5, 2 leaves |x| <= 1 twice."""
        observation_space = plcbc.Box([-10.0], [10.0])
        action_space = plcbc.Box([-1.0], [1.0])
        max_episode_steps = 4

        def reset(self, seed=None, options=None):
            self.x = 0.0
            return np.array([self.x]), {}

        def step(self, action):
            self.x += 0.5
            return np.array([self.x]), -self.x**2, False, False, {}

    problem = plcbc.Problem(A=[[1]], B=[[1]], Q=1, R=1, horizon=2, x_min=[-1], x_max=[1],
                            u_min=[-1], u_max=[1])
    config = write_config(tmp_path, "train:\n  eval_every: 1\n  eval_episodes: 1\n")[1:]
    rows = plcbc.train(Drift(), "mpc", 2, 0, tmp_path / "run", problem=problem, config=config)
    assert [r["violations"] for r in rows] == [2, 2]
    assert [r["steps"] for r in rows] == [4, 4]  # max_episode_steps ends the episode
    assert rows[0]["eval_violations"] == 2.0


def test_ctrl_c_stops_training(tmp_path, pendulum_law):
    import signal
    import threading
    import time

    env = PyPendulum()
    main = threading.main_thread().ident
    timer = threading.Timer(0.5, lambda: signal.pthread_kill(main, signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        plcbc.train(env, "plcbc", 100000, 0, tmp_path / "run", law=pendulum_law,
                    to_mpc_state=lambda obs: env.mpc_state())
    timer.join()
    assert time.monotonic() - start < 10


@pytest.mark.parametrize("algo", ["ddpg", "td3", "sp-ddpg"])
def test_the_other_learners_train_on_a_python_env(tmp_path, pendulum_law, algo):
    env = PyPendulum(max_episode_steps=50)
    config = write_config(tmp_path, "train:\n  eval_every: 2\n  eval_episodes: 1\n"
                                    "off_policy:\n  learning_starts: 20\n  random_steps: 20\n"
                                    "supervised:\n  rollout_episodes: 2\n  sampled_states: 50\n"
                                    "  epochs: 2\n")[1:]
    rows = plcbc.train(env, algo, 3, 2, tmp_path / "run", law=pendulum_law, config=config,
                       to_mpc_state=lambda obs: env.mpc_state())
    assert [r["steps"] for r in rows] == [50, 50, 50]
    assert rows[-1]["updates"] > 0
    assert (tmp_path / "run" / "checkpoint.pt").exists()


def test_resuming_with_another_law_is_refused(tmp_path, pendulum_law):
    env = PyPendulum(max_episode_steps=20)
    config = write_config(tmp_path, "train:\n  eval_every: 5\n  eval_episodes: 1\n")[1:]
    plcbc.train(env, "mpc", 1, 0, tmp_path / "run", law=pendulum_law, config=config,
                to_mpc_state=lambda obs: env.mpc_state())
    problem = plcbc.make_env("pendulum").mpc_problem()
    other = plcbc.Problem(A=problem.A, B=problem.B, Q=problem.Q, R=problem.R, horizon=2,
                          terminal=problem.P, x_min=problem.x_min, x_max=problem.x_max,
                          u_min=problem.u_min, u_max=problem.u_max,
                          parameter_box=(problem.theta_min, problem.theta_max))
    with pytest.raises(ValueError, match="law: differs from the law of the run"):
        plcbc.train(env, "mpc", 2, 0, tmp_path / "run", law=plcbc.solve(other), config=config,
                    to_mpc_state=lambda obs: env.mpc_state(), resume=True)
    with pytest.raises(ValueError, match="already holds a run"):
        plcbc.train(env, "mpc", 2, 0, tmp_path / "run", law=pendulum_law, config=config,
                    to_mpc_state=lambda obs: env.mpc_state())


def pendulum_mpc_state(obs):
    """The MPC state of a pendulum observation alone (as DPPO's copies of the env need)."""
    return np.array([math.atan2(obs[1], obs[0]), obs[2]])


def test_dppo_runs_its_workers_on_copies_of_a_python_env(tmp_path, pendulum_law):
    config = write_config(tmp_path, "train:\n  eval_every: 4\n  eval_episodes: 1\n"
                                    "ppo:\n  workers: 4\n")[1:]
    env = PyPendulum(max_episode_steps=50)
    runs = [plcbc.train(env, "dppo", 8, 3, tmp_path / name, law=pendulum_law, config=config,
                        to_mpc_state=pendulum_mpc_state) for name in ("a", "b")]
    assert [r["steps"] for r in runs[0]] == [50] * 8 and runs[0][-1]["updates"] > 0
    # Four threads, one deep copy each: the rows do not depend on their scheduling.
    strip = [[{k: v for k, v in r.items() if k != "seconds"} for r in rows] for rows in runs]
    assert strip[0] == strip[1]
    assert env.steps == 0  # the env given was copied, never stepped

    class FailsInTraining(PyPendulum):
        def reset(self, seed=None, options=None):
            if not 1000000 <= seed < 1000100:  # a training episode (not an evaluation's seed)
                raise ArithmeticError(f"worker episode with seed {seed}")
            return super().reset(seed)

    with pytest.raises(ArithmeticError, match="worker episode with seed"):
        plcbc.train(FailsInTraining(50), "dppo", 8, 3, tmp_path / "c", law=pendulum_law,
                    config=config, to_mpc_state=pendulum_mpc_state)


def test_progress_rows_as_a_structured_array(tmp_path, pendulum_law):
    env = PyPendulum(max_episode_steps=20)
    config = write_config(tmp_path, "train:\n  eval_every: 2\n  eval_episodes: 1\n")[1:]
    table = plcbc.train(env, "mpc", 3, 0, tmp_path / "run", law=pendulum_law, config=config,
                        to_mpc_state=lambda obs: env.mpc_state(), as_array=True)
    with open(tmp_path / "run" / "progress.csv") as f:
        reader = csv.DictReader(f)
        csv_rows = list(reader)
        header = reader.fieldnames
    assert isinstance(table, np.ndarray) and table.dtype.names == tuple(header)
    assert table.dtype["episode"] == np.int64 and table.dtype["return"] == np.float64
    assert table.shape == (3,) and list(table["episode"]) == [0, 1, 2]
    for row, cells in zip(table, csv_rows, strict=True):
        for column in header:
            if cells[column] == "":  # no evaluation due: NaN in the array
                assert np.isnan(row[column]), column
            else:
                assert row[column] == float(cells[column]), column
    assert np.isnan(table["eval_return"][1]) and not np.isnan(table["eval_return"][2])
    from_csv = plcbc.progress_array(tmp_path / "run" / "progress.csv")
    rows = plcbc.train(env, "mpc", 3, 0, tmp_path / "again", law=pendulum_law, config=config,
                       to_mpc_state=lambda obs: env.mpc_state())
    for column in header:
        if column != "seconds":
            np.testing.assert_array_equal(from_csv[column], table[column])
            np.testing.assert_array_equal(plcbc.progress_array(rows)[column], table[column])
    with pytest.raises(ValueError, match=r"rows\[0\]: expected a dict with progress.csv's"):
        plcbc.progress_array([{"episode": 0}])


def test_a_variant_applies_the_files_of_plcbc_train_variant(tmp_path, pendulum_law):
    """variant="NAME" on the built-in env (its name is "pendulum") and "pendulum/NAME" on the
    Python copy resolve to the config of `plcbc train --env pendulum --variant NAME`."""
    overrides = write_config(tmp_path, "train:\n  eval_every: 5\n  eval_episodes: 1\n")[1]
    subprocess.run([os.environ["PLCBC_BINARY"], "train", "--env", "pendulum", "--algo", "plcbc",
                    "--episodes", "1", "--seed", "2", "--out", str(tmp_path / "cli"),
                    "--variant", "plcbc-no-filter", "--config", overrides, "--quiet"],
                   check=True, capture_output=True)
    cli_config = (tmp_path / "cli" / "config.yaml").read_text()
    assert "safety_filter: false" in cli_config and 'kl_reference: "previous"' in cli_config
    builtin = plcbc.make_env("pendulum")
    plcbc.train(builtin, "plcbc", 1, 2, tmp_path / "builtin", law=pendulum_law,
                to_mpc_state=pendulum_mpc_state, variant="plcbc-no-filter", config=overrides)
    assert (tmp_path / "builtin" / "config.yaml").read_text() == cli_config
    env = PyPendulum()
    plcbc.train(env, "plcbc", 1, 2, tmp_path / "copy", law=pendulum_law,
                to_mpc_state=lambda obs: env.mpc_state(), variant="pendulum/plcbc-no-filter",
                config=overrides)
    assert (tmp_path / "copy" / "config.yaml").read_text() == cli_config
    with pytest.raises(ValueError, match="variant 'no-such': unknown variant of pendulum "
                                         r"\(configs/rl/pendulum/variants/: .*plcbc-no-filter"):
        plcbc.train(builtin, "plcbc", 1, 2, tmp_path / "x", law=pendulum_law, variant="no-such")
    with pytest.raises(ValueError, match="variant 'plcbc-no-filter': the variants are those of a "
                                         "built-in env .* this env's name is None; name the env "
                                         "as variant='ENV/plcbc-no-filter'"):
        plcbc.train(env, "plcbc", 1, 2, tmp_path / "y", law=pendulum_law,
                    variant="plcbc-no-filter")
    with pytest.raises(ValueError, match="unknown variant of traffic"):
        plcbc.train(env, "plcbc", 1, 2, tmp_path / "z", law=pendulum_law,
                    variant="traffic/plcbc-no-filter")
