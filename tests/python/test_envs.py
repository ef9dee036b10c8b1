"""The built-in environments with Gymnasium's API (reset/step/spaces), without Gymnasium."""
import numpy as np
import pytest

import plcbc


@pytest.mark.parametrize("name", ["pendulum", "quadcopter", "traffic"])
def test_reset_and_step_follow_gymnasium(name):
    env = plcbc.make_env(name)
    obs, info = env.reset(seed=4)
    assert isinstance(info, dict)
    assert obs.shape == env.observation_space.shape and obs.dtype == np.float64
    a = env.action_space.sample()
    assert env.action_space.contains(a)
    obs2, reward, terminated, truncated, info = env.step(a)
    assert obs2.shape == obs.shape and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert "violations" in info and "mpc_parameter" in info
    # The same seed gives the same episode.
    again, _ = plcbc.make_env(name).reset(seed=4)
    np.testing.assert_array_equal(obs, again)


def test_pendulum_truncates_after_its_episode_length():
    env = plcbc.make_env("pendulum")
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        _, _, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
        assert not terminated
        steps += 1
    assert steps == env.max_episode_steps == 200  # Pendulum-v1's limit (shared/reference)


def test_the_mpc_problem_solves_and_drives_the_env():
    env = plcbc.make_env("pendulum")
    law = plcbc.solve(env.mpc_problem())
    assert len(law) == 15  # the pendulum law's regions (tests/mpqp's oracle count)
    obs, _ = env.reset(seed=1)
    _, _, _, _, info = env.step(np.zeros(1))
    u, region = law.safe_evaluate(info["mpc_parameter"][None, :])
    assert region[0] >= 0
    a = env.action_from_mpc(u[0])  # within the action box up to the scaling's round-off
    assert np.all(a >= env.action_space.low - 1e-12) and np.all(a <= env.action_space.high + 1e-12)


def test_bad_options_and_seeds():
    with pytest.raises(ValueError, match="unknown option"):
        plcbc.make_env("pendulum", gravity=3)
    with pytest.raises(ValueError):
        plcbc.make_env("cartpole")
    with pytest.raises(ValueError, match="seed"):
        plcbc.make_env("pendulum").reset(seed=-1)
    with pytest.raises(ValueError):
        plcbc.make_env("pendulum", mass_error=0.1)  # an option the pendulum does not use


def _assert_same(a, b):
    """Equal step results, as Gymnasium's data_equivalence compares them."""
    assert type(a) is type(b)
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for key in a:
            _assert_same(a[key], b[key])
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            _assert_same(x, y)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)
    else:
        assert a == b


@pytest.mark.parametrize("name", ["pendulum", "quadcopter", "traffic"])
def test_the_contract_gymnasiums_env_checker_checks(name):
    """The checks of gymnasium.utils.env_checker.check_env (Gymnasium 0.29/1.0), by hand:
    Gymnasium is not installed here, so check_env itself is not run. Its checks: the spaces'
    bounds have the space's shape; reset(seed=s) -> (obs, info dict) with obs in
    observation_space and of its dtype, the same obs for the same seed, a seeded reset then an
    unseeded one reproducible, options accepted; step -> 5-tuple (obs in the space, a float
    reward, bool terminated and truncated, an info dict), the same from the same seed and
    action; action_space.sample() in action_space; metadata["render_modes"]; close()."""
    env = plcbc.make_env(name)
    for space in (env.observation_space, env.action_space):
        assert space.low.shape == space.high.shape == space.shape and len(space.shape) == 1
        assert space.low.dtype == space.high.dtype == space.dtype
        assert np.all(space.low < space.high)
    assert isinstance(env.metadata["render_modes"], list) and env.render_mode is None

    result = env.reset(seed=123)
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert isinstance(info, dict)
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
    assert env.observation_space.contains(obs)
    _assert_same(env.reset(seed=123), result)
    # A seeded reset fixes the episodes after it: reset() continues from that seed's stream.
    env.reset(seed=123)
    unseeded, _ = env.reset()
    env.reset(seed=123)
    np.testing.assert_array_equal(env.reset()[0], unseeded)
    assert env.observation_space.contains(unseeded)
    obs, info = env.reset(seed=7, options={})
    assert env.observation_space.contains(obs)

    # Steps from the same seed with the same actions are the same; every result in its space.
    actions = [env.action_space.sample() for _ in range(30)]
    runs = []
    for _ in range(2):
        env.reset(seed=123)
        steps = []
        for a in actions:
            assert env.action_space.contains(a)
            step = env.step(a)
            assert isinstance(step, tuple) and len(step) == 5
            obs, reward, terminated, truncated, info = step
            assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_space.dtype
            assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs), obs
            assert isinstance(reward, float) and np.isfinite(reward)
            assert isinstance(terminated, bool) and isinstance(truncated, bool)
            assert isinstance(info, dict)
            steps.append(step)
            if terminated or truncated:
                break
        runs.append(steps)
    _assert_same(runs[0], runs[1])
    env.close()
