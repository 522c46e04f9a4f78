"""Env steps per second from Python: slither's envs, single and vector, against
MuJoCo's Swimmer-v5 (single, and Gymnasium's SyncVectorEnv of n), measured in
the same run, interleaved over several rounds (the median is reported).

    pip install "gymnasium[mujoco]"      # for Swimmer-v5
    python crates/py/bench.py [--seconds 2] [--rounds 3] [--n 4] [--json]
"""

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import slither


def rate(make, seconds):
    """Env steps per second (summed over the envs of a vector env, which
    resets its own envs; a single env is reset here when its episode ends)."""
    env = make()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    shape = env.action_space.shape
    n = getattr(env, "num_envs", None)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, shape).astype(np.float32))
        steps += n or 1
        if n is None and (term or trunc):
            env.reset()
    return steps / (time.perf_counter() - start)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=2.0, help="per measurement")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--n", type=int, default=4, help="envs in the vector envs")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    n = args.n
    cases = {
        "swimmer_v5": lambda: gym.make("Swimmer-v5"),
        "joint_space": lambda: gym.make("slither/JointSpace-v0"),
        "local_nav": lambda: gym.make("slither/LocalNav-v0"),
        f"swimmer_v5_sync_vector_{n}": lambda: gym.make_vec("Swimmer-v5", num_envs=n, vectorization_mode="sync"),
        f"joint_space_vector_{n}": lambda: slither.VectorJointSpaceEnv(n),
        f"local_nav_vector_{n}": lambda: slither.VectorLocalNavEnv(n),
    }
    samples = {name: [] for name in cases}
    for _ in range(args.rounds):
        for name, make in cases.items():
            samples[name].append(rate(make, args.seconds))
    steps_per_s = {name: float(np.median(v)) for name, v in samples.items()}
    swimmer, swimmer_vec = steps_per_s["swimmer_v5"], steps_per_s[f"swimmer_v5_sync_vector_{n}"]
    for name, v in steps_per_s.items():
        base = swimmer_vec if "vector" in name else swimmer
        print(f"{name:32s} {v:10.1f} env steps/s   ({v / base:.2f}× Swimmer-v5{' vector' if 'vector' in name else ''})")
    print("(a joint-space step is 20 ms of simulation, a local-nav step 2 s: 100 CPG ticks)")
    if args.json:
        print(json.dumps({"steps_per_s": steps_per_s, "rounds": args.rounds, "seconds": args.seconds, "n": n}))


if __name__ == "__main__":
    main()
