"""Train slither/LocalNav-v0 with Ray RLlib — on this machine, or across a
Ray cluster by pointing `--address` at it. RLlib's new API stack has no TD3;
SAC is its off-policy algorithm for continuous actions (PPO works too:
`--algo ppo`).

    pip install "ray[rllib]>=2.40" torch
    python examples/rllib_sac.py --iterations 200                   # local
    ray start --head    # on the head node; `ray start --address=HEAD:6379` on the others
    python examples/rllib_sac.py --address auto --env-runners 32    # the cluster

Every env runner imports `slither` and steps its own Rust envs, so the
package must be installed (`pip install crates/py`, or a wheel from
`maturin build --release`) on every node. Not run in CI (it needs ray and torch).
"""

import argparse

import ray
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.algorithms.sac import SACConfig
from ray.tune.registry import register_env


def make_env(_config):
    import slither  # imported inside the runner process

    return slither.LocalNavEnv()


def main():
    ap = argparse.ArgumentParser(description="RLlib on slither/LocalNav-v0")
    ap.add_argument("--algo", choices=["sac", "ppo"], default="sac")
    ap.add_argument("--iterations", type=int, default=200)
    ap.add_argument("--env-runners", type=int, default=2, help="parallel sampling processes (Ray actors)")
    ap.add_argument("--envs-per-runner", type=int, default=4)
    ap.add_argument("--address", default=None, help="a Ray cluster ('auto' inside one); default: start Ray here")
    ap.add_argument("--out", default="rllib-localnav")
    args = ap.parse_args()

    ray.init(address=args.address)
    register_env("slither-localnav", make_env)
    config = SACConfig() if args.algo == "sac" else PPOConfig()
    config = (
        config.environment("slither-localnav")
        .env_runners(num_env_runners=args.env_runners, num_envs_per_env_runner=args.envs_per_runner)
        .training(gamma=0.95)
    )
    algo = config.build_algo()
    for i in range(args.iterations):
        result = algo.train()
        ret = result.get("env_runners", {}).get("episode_return_mean")
        print(f"iteration {i + 1}: mean episode return {ret}")
    print("saved to", algo.save_to_path(args.out))


if __name__ == "__main__":
    main()
