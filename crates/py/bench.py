"""Env steps per second from Python: slither's envs vs MuJoCo's Swimmer-v5,
measured in the same run. `python crates/py/bench.py` (after maturin develop)."""

import time

import gymnasium as gym
import numpy as np

import slither


def rate(env, seconds, batch=1):
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = env.action_space.shape
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, shape).astype(np.float32))
        steps += 1
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - start)


def vec_rate(n, seconds):
    env = slither.VectorLocalNavEnv(n)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(rng.uniform(-1, 1, (n, 7)).astype(np.float32))
        steps += n
    return steps / (time.perf_counter() - start)


if __name__ == "__main__":
    swimmer = rate(gym.make("Swimmer-v5"), 3.0)
    joint = rate(gym.make("slither/JointSpace-v0"), 3.0)
    local = rate(gym.make("slither/LocalNav-v0"), 3.0)
    vec = vec_rate(4, 3.0)
    print(f"Swimmer-v5 (MuJoCo): {swimmer:.0f} steps/s")
    print(f"slither/JointSpace-v0 (20 ms of simulation per step): {joint:.0f} steps/s ({joint / swimmer:.2f}× Swimmer)")
    print(f"slither/LocalNav-v0 (2 s of simulation per step): {local:.1f} steps/s")
    print(f"VectorLocalNavEnv(4): {vec:.1f} steps/s")
