"""The Python envs: Gymnasium's checker, seeding, the vector env, bad input."""

import numpy as np
import pytest
import gymnasium as gym
from gymnasium.utils.env_checker import check_env

import slither


@pytest.mark.parametrize("env_id", ["slither/LocalNav-v0", "slither/JointSpace-v0"])
def test_check_env_passes(env_id):
    env = gym.make(env_id).unwrapped
    check_env(env, skip_render_check=True)


def test_seeding_reproduces():
    def run(seed):
        env = slither.LocalNavEnv()
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        rng = np.random.default_rng(0)
        for _ in range(5):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, 7).astype(np.float32))
            trace.append(obs)
            trace.append(np.array([reward], dtype=np.float32))
        return np.concatenate(trace)

    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


def test_vector_env_matches_single_envs():
    n = 3
    vec = slither.VectorLocalNavEnv(n)
    obs = vec.reset(seed=10)
    singles = [slither._core.LocalNav() for _ in range(n)]
    single_obs = np.asarray([e.reset(10 + k) for k, e in enumerate(singles)], dtype=np.float32)
    assert np.array_equal(obs, single_obs)
    rng = np.random.default_rng(1)
    for _ in range(3):
        actions = rng.uniform(-1, 1, (n, 7)).astype(np.float32)
        vobs, vrew, _, _ = vec.step(actions)
        for k, e in enumerate(singles):
            o, r, *_ = e.step(actions[k].tolist())
            assert np.array_equal(vobs[k], np.asarray(o, dtype=np.float32))
            assert vrew[k] == np.float32(r)


def test_bad_arguments_raise_python_exceptions():
    env = slither._core.LocalNav()
    env.reset(0)
    with pytest.raises(ValueError, match="7 entries"):
        env.step([0.0] * 3)
    with pytest.raises(ValueError, match="finite"):
        env.step([float("nan")] * 7)
    with pytest.raises(ValueError, match="n must be"):
        slither._core.VecLocalNav(0)
    vec = slither._core.VecLocalNav(2)
    with pytest.raises(ValueError, match="one seed per env"):
        vec.reset([1])
