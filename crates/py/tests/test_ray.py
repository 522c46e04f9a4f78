"""slither on Ray (`slither.ray`, the `[ray]` extra): an evaluation split
into Ray tasks equals the single-process one; a Tune sweep of `slither
train` runs reports each evaluation and hands back a policy that
`slither navigate` runs; an address nobody answers is one line and exit 2.
A cluster of two nodes: test_ray_cluster.py."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")
from ray import tune  # noqa: E402

import slither  # noqa: E402
import slither.ray as slither_ray  # noqa: E402

# Wall-clock measurements: they differ from run to run.
TIMING = {"replan_ms_median", "replan_ms_p99"}

# The shipped recipe, small: 120 decisions and 3 evaluations, about 5 s a run.
TINY_RECIPE = """\
[prior]
decisions = 20
teacher_acts = 10
critic_warmup_updates = 50

[schedule]
max_decisions = 120
eval_every = 40
eval_episodes = 2
"""


def comparable(report):
    return {k: v for k, v in report.items() if k not in TIMING | {"shards"}}


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_sharded_evaluation_equals_the_single_process_one(local_ray):
    kwargs = dict(sizes=(3, 4), seed=11, knowledge="stale:2")
    sharded = slither_ray.evaluate(7, episodes_per_task=3, **kwargs)
    single = slither.evaluate(7, **kwargs)
    assert [s["episodes"] for s in sharded["shards"]] == [[0, 3], [3, 6], [6, 7]]
    assert comparable(sharded) == comparable(single)
    assert sharded["episodes"] == 7


def test_bad_arguments_fail_before_any_task(local_ray):
    with pytest.raises(ValueError, match="knowledge"):
        slither_ray.evaluate(2, knowledge="psychic")
    with pytest.raises(TypeError, match="unexpected keyword"):
        slither_ray.evaluate(2, size=3)


def test_a_tune_sweep_of_slither_train_returns_a_policy_navigate_runs(local_ray, tmp_path, slither_binary, monkeypatch):
    monkeypatch.setenv("SLITHER_BIN", str(slither_binary))
    config = tmp_path / "tiny.toml"
    config.write_text(TINY_RECIPE)
    space = {"seed": tune.grid_search([1, 2, 3]), "rollout.updates_per_step": tune.grid_search([1.0, 2.0])}
    result = slither_ray.sweep(space, config=config, out=tmp_path / "sweep")
    trials = result["trials"]
    assert len(trials) == 6
    assert sorted((t["config"]["seed"], t["config"]["rollout.updates_per_step"]) for t in trials) == [
        (s, u) for s in (1, 2, 3) for u in (1.0, 2.0)
    ]
    # Each evaluation of each run reached Tune as it happened: 3 per run.
    assert all(t["evaluations"] == 3 for t in trials), [t["evaluations"] for t in trials]
    # The copy is the saved policy of a trial whose header scored highest.
    policy = tmp_path / "sweep" / "best.safetensors"
    top = max(json.loads(Path(t["policy"]).with_suffix(".json").read_text())["extra"]["success_rate"] for t in trials)
    chosen = [t for t in trials if Path(t["policy"]).read_bytes() == policy.read_bytes()]
    assert chosen and chosen[0]["saved_success_rate"] == top
    assert (tmp_path / "sweep" / "best-metrics.csv").exists()
    # Each trial trained with its own setting, written into its config.
    for t in trials:
        trained = (tmp_path / "sweep" / "trials").glob(f"*seed={t['config']['seed']}*")
        texts = [p.joinpath("config.toml").read_text() for p in trained]
        assert any(f"updates_per_step = {t['config']['rollout.updates_per_step']}" in x for x in texts)
    done = subprocess.run(
        [str(slither_binary), "navigate", "--maze", "3x3", "--seed", "1", "--policy", str(policy), "--out", str(tmp_path / "nav"), "--json"],
        capture_output=True,
        text=True,
    )
    assert done.returncode in (0, 1), done.stderr
    summary = json.loads(done.stdout)
    assert summary["provenance"]["policy"]["path"] == str(policy)


def test_an_address_nobody_answers_is_one_line_and_exit_2():
    started = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-m", "slither.ray", "--address", "127.0.0.2:9", "--connect-timeout", "2", "eval", "--episodes", "1"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "no Ray cluster answers at 127.0.0.2:9" in lines[0], done.stderr
    assert time.monotonic() - started < 30
