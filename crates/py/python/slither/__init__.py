"""slither: the snake-robot local-navigation task as Gymnasium environments.

    import gymnasium as gym, slither
    env = gym.make("slither/LocalNav-v0")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The physics, gaits and rewards are the Rust core's (`slither._core`), the
same code `slither train` uses, so observations and rewards match it for a
given seed.
"""

import numpy as np
import gymnasium as gym
from gymnasium import spaces

from . import _core

OBS_DIM = _core.OBS_DIM

_OBS_SPACE = spaces.Box(-np.inf, np.inf, shape=(OBS_DIM,), dtype=np.float32)


def _seed_from(np_random):
    return int(np_random.integers(0, 2**63 - 1))


class _CoreEnv(gym.Env):
    """A Gymnasium face on one of the core's envs (actions in [-1, 1])."""

    metadata = {"render_modes": []}

    def __init__(self, core, action_dim):
        self._env = core
        self.observation_space = _OBS_SPACE
        self.action_space = spaces.Box(-1.0, 1.0, shape=(action_dim,), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        obs = self._env.reset(_seed_from(self.np_random))
        return np.asarray(obs, dtype=np.float32), {}

    def step(self, action):
        a = np.asarray(action, dtype=np.float32).reshape(-1)
        obs, reward, terminated, truncated, reached = self._env.step(a.tolist())
        return np.asarray(obs, dtype=np.float32), float(reward), bool(terminated), bool(truncated), {"goals_reached": reached}


class LocalNavEnv(_CoreEnv):
    """SPEC §4: 21 observations, 7 CPG parameters in [-1, 1] held for 2 s,
    80 decisions per episode (the limit is `truncated`)."""

    def __init__(self):
        super().__init__(_core.LocalNav(), 7)


class JointSpaceEnv(_CoreEnv):
    """The joint-space baseline: 11 joint targets in [-1, 1] (× π/2) at 50 Hz,
    8,000 steps per episode."""

    def __init__(self):
        super().__init__(_core.JointSpace(), 11)


class VectorLocalNavEnv:
    """n LocalNav envs stepped together in Rust threads with the GIL released."""

    def __init__(self, n):
        self._env = _core.VecLocalNav(int(n))
        self.num_envs = int(n)

    def reset(self, seed=0):
        obs = self._env.reset([int(seed) + k for k in range(self.num_envs)])
        return np.asarray(obs, dtype=np.float32)

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, -1)
        out = self._env.step(a.tolist())
        obs = np.asarray([o[0] for o in out], dtype=np.float32)
        rew = np.asarray([o[1] for o in out], dtype=np.float32)
        term = np.asarray([o[2] for o in out], dtype=bool)
        trunc = np.asarray([o[3] for o in out], dtype=bool)
        return obs, rew, term, trunc


gym.register(id="slither/LocalNav-v0", entry_point=LocalNavEnv)
gym.register(id="slither/JointSpace-v0", entry_point=JointSpaceEnv)
