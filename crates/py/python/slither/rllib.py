"""RLlib on slither/LocalNav-v0, and its policy exported as a slither policy
file that `slither navigate --policy` runs.

    pip install "slither-cobra[rllib]"    # ray[rllib] and torch
    python -m slither.rllib --iterations 200 --export rllib-sac.safetensors
    slither navigate --maze 8x8 --policy rllib-sac.safetensors

RLlib's new API stack has no TD3 or DDPG; SAC is its off-policy algorithm
for continuous actions. The actor is built the way slither's own actors are,
so it exports without loss: ReLU hidden layers (`hidden`, default 256-256)
and a head whose first 7 outputs are the mean action before tanh. SAC's
deterministic action is tanh(mean), which is exactly what a slither policy
file computes. Every env runner imports `slither` and steps its own Rust
envs, so the package must be installed on every node of a cluster
(`--address`).
"""

import argparse
import json
import sys

import numpy as np

import slither
from slither import _core

ENV_NAME = "slither-localnav"


def _make_env(env_config):
    import slither  # imported in the env runner's process

    return slither.LocalNavEnv(**env_config)


def sac_config(*, hidden=(256, 256), env_runners=1, envs_per_runner=2, seed=0, env_config=None, **training):
    """An RLlib `SACConfig` on LocalNav-v0 with an actor slither can run.
    `training` goes to `.training(...)` (defaults: γ 0.95, the local task's
    horizon in decisions; learning starts after 1,000 steps)."""
    from ray.rllib.algorithms.sac import SACConfig
    from ray.tune.registry import register_env

    register_env(ENV_NAME, _make_env)
    options = {"gamma": 0.95, "num_steps_sampled_before_learning_starts": 1000, **training}
    return (
        SACConfig()
        .environment(ENV_NAME, env_config=dict(env_config or {}))
        .env_runners(num_env_runners=env_runners, num_envs_per_env_runner=envs_per_runner)
        .rl_module(model_config={"fcnet_hiddens": list(hidden), "fcnet_activation": "relu"})
        .training(**options)
        .debugging(seed=seed)
    )


def _linear_layers(sequential):
    import torch

    layers = [m for m in sequential if isinstance(m, torch.nn.Linear)]
    activations = {type(m).__name__ for m in sequential if not isinstance(m, torch.nn.Linear)}
    if activations - {"ReLU"}:
        raise ValueError(f"the actor's hidden activations are {sorted(activations)}; slither's are ReLU (fcnet_activation='relu')")
    return layers


def export(algo, path, *, extra=None):
    """Writes the SAC actor of `algo` (or an RLModule) as a slither policy
    file at `path`: the encoder's layers, then the first 7 rows of the head
    (the mean); tanh on top, as the file's output activation."""
    module = algo.get_module() if hasattr(algo, "get_module") else algo
    layers = _linear_layers(module.pi_encoder.net.mlp) + _linear_layers(module.pi.net.mlp)
    action_dim = slither._ACT_DIM["local-nav"]
    weights = [layer.weight.detach().cpu().numpy().astype(np.float32) for layer in layers]
    biases = [layer.bias.detach().cpu().numpy().astype(np.float32) for layer in layers]
    if weights[-1].shape[0] != 2 * action_dim:
        raise ValueError(f"the head has {weights[-1].shape[0]} outputs; a diagonal Gaussian over {action_dim} actions has {2 * action_dim}")
    weights[-1], biases[-1] = weights[-1][:action_dim], biases[-1][:action_dim]
    header = {"method": "rllib-sac", "trained_by": "ray.rllib", **(extra or {})}
    _core.save_policy(str(path), [w.tolist() for w in weights], [b.tolist() for b in biases], json.dumps(header))
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m slither.rllib", description="RLlib SAC on slither/LocalNav-v0, exported for slither navigate")
    ap.add_argument("--iterations", type=int, default=200)
    ap.add_argument("--env-runners", type=int, default=2, help="parallel sampling processes (Ray actors)")
    ap.add_argument("--envs-per-runner", type=int, default=4)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--address", default=None, help="a Ray cluster, HOST:PORT (default: a local Ray)")
    ap.add_argument("--connect-timeout", type=float, default=5.0)
    ap.add_argument("--export", default="rllib-sac.safetensors", help="the slither policy file to write")
    args = ap.parse_args(argv)
    from slither.ray import connect

    try:
        ray = connect(args.address, args.connect_timeout)
    except (ConnectionError, ImportError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    algo = sac_config(env_runners=args.env_runners, envs_per_runner=args.envs_per_runner, seed=args.seed).build_algo()
    for i in range(args.iterations):
        result = algo.train()
        runners = result.get("env_runners", {})
        print(f"iteration {i + 1}: {runners.get('num_env_steps_sampled_lifetime', '?')} steps, mean episode return {runners.get('episode_return_mean')}")
    export(algo, args.export, extra={"iterations": args.iterations, "seed": args.seed})
    print(f"wrote {args.export}; run it with: slither navigate --maze 8x8 --policy {args.export}")
    algo.stop()
    ray.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
