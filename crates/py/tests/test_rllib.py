"""`slither.rllib` (the `[rllib]` extra: ray[rllib] and torch): a few SAC
iterations on LocalNav-v0, the actor exported as a slither policy file that
computes what RLlib's deterministic action computes, and `slither navigate`
running it. Skipped where torch or RLlib is not installed; ci.sh runs it
with Debian's CPU torch (the PyPI torch wheel brings 6 GB of CUDA
libraries) and sets SLITHER_REQUIRE_RLLIB, so CI cannot skip it."""

import json
import os
import subprocess

import numpy as np
import pytest

if not os.environ.get("SLITHER_REQUIRE_RLLIB"):
    pytest.importorskip("torch")
    pytest.importorskip("ray.rllib")
import ray  # noqa: E402
import torch  # noqa: E402

import slither  # noqa: E402
import slither.rllib as slither_rllib  # noqa: E402


def test_rllib_sac_trains_exports_and_navigates(tmp_path, slither_binary):
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        config = slither_rllib.sac_config(
            hidden=(64, 64), env_runners=0, envs_per_runner=1, seed=3,
            num_steps_sampled_before_learning_starts=20, train_batch_size_per_learner=32,
        )
        algo = config.build_algo()
        for _ in range(2):
            algo.train()
        path = slither_rllib.export(algo, tmp_path / "sac.safetensors", extra={"iterations": 2})
        module = algo.get_module()
        obs = np.random.default_rng(0).normal(size=(16, 21)).astype(np.float32)
        with torch.no_grad():
            out = module.pi(module.pi_encoder({"obs": torch.from_numpy(obs)})["encoder_out"]).numpy()
        expected = np.tanh(out[:, :7])
        policy = slither.Policy(path)
        got = np.array([policy(o) for o in obs])
        np.testing.assert_allclose(got, expected, atol=1e-5)
        algo.stop()
    finally:
        ray.shutdown()
    header = json.loads((tmp_path / "sac.json").read_text())
    assert header["kind"] == "continuous" and header["extra"]["method"] == "rllib-sac"
    done = subprocess.run(
        [str(slither_binary), "navigate", "--maze", "4x4", "--seed", "1", "--policy", str(path), "--out", str(tmp_path / "nav"), "--json"],
        capture_output=True,
        text=True,
    )
    assert done.returncode in (0, 1), done.stderr
    summary = json.loads(done.stdout)
    assert summary["provenance"]["policy"]["kind"] == "continuous" and summary["provenance"]["policy"]["method"] == "rllib-sac"
