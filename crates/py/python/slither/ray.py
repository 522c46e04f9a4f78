"""slither on Ray: evaluations split into tasks, and the shipped recipe swept
with Ray Tune, on this machine or a cluster.

    pip install "slither-cobra[ray]"      # ray[tune]; RLlib adds torch: slither.rllib

- `evaluate(episodes, ...)` is `slither.evaluate` split into Ray tasks of a
  few episodes each. Episode k has seed `seed + k` wherever it runs, and the
  shards' episodes are summed up by the same Rust code, so the result
  equals `slither.evaluate`'s field for field (the replan search times,
  wall-clock measurements, aside).
- `sweep(search_space, ...)` runs one full `slither train` per Tune trial.
  A search-space key is a seed (`"seed"`) or any training-config key in
  dotted form (`"rollout.updates_per_step"`), laid over a base config. Each
  trial reports every evaluation to Tune as `metrics.csv` gains it. The
  best trial's policy (highest success, ties to the fastest) is copied out.
  `slither navigate --policy` runs it.

Both take the cluster from `ray.init` (call it first with `address=` for a
cluster; otherwise a local Ray starts). From a shell:

    python -m slither.ray eval --episodes 40 --address 127.0.0.1:6379
    python -m slither.ray sweep --seeds 1 2 3 --set rollout.n_step=1,3 --minutes 5 --out sweep

An address that nobody answers is one line and exit status 2 after the
connect timeout (`--connect-timeout`, 5 s), not a hang.
"""

import argparse
import csv
import inspect
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import slither

# The keyword arguments `slither.evaluate` takes besides `episodes`, with their defaults.
_EVAL_DEFAULTS = {
    name: p.default for name, p in inspect.signature(slither.evaluate).parameters.items() if p.kind is inspect.Parameter.KEYWORD_ONLY
}


def _ray():
    try:
        import ray
    except ImportError:
        raise ImportError('slither.ray needs Ray: pip install "slither-cobra[ray]" (or "ray[tune]")') from None
    return ray


def _evaluation_args(kwargs):
    """`slither.evaluate`'s keyword arguments, completed with its defaults."""
    unknown = set(kwargs) - set(_EVAL_DEFAULTS)
    if unknown:
        raise TypeError(f"unexpected keyword arguments {sorted(unknown)}; evaluate takes {', '.join(_EVAL_DEFAULTS)}")
    return {**_EVAL_DEFAULTS, **kwargs}


def _shard(first, stop, args):
    """Episodes first..stop of the evaluation `args` describes (a Ray task
    of one CPU: its episodes run one after another)."""
    # Before the core's first parallel loop in this worker sizes its pool.
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    import ray

    import slither as core  # imported in the worker

    return json.loads(core._evaluation(**args).shard(first, stop)), ray.get_runtime_context().get_node_id(), os.getpid()


def evaluate(episodes, *, episodes_per_task=4, **kwargs):
    """`slither.evaluate(episodes, **kwargs)` in Ray tasks of
    `episodes_per_task` episodes each, each task one CPU. The result equals
    `slither.evaluate`'s; `result["shards"]` adds, per task, its episodes and
    the Ray node and process that ran it."""
    ray = _ray()
    episodes, per_task = int(episodes), int(episodes_per_task)
    if episodes < 1 or per_task < 1:
        raise ValueError(f"episodes and episodes_per_task must be ≥ 1, got {episodes} and {per_task}")
    args = _evaluation_args(kwargs)
    # Fail here, not in a worker: the same checks, with no episode run.
    evaluation = slither._evaluation(**args)
    task = ray.remote(num_cpus=1)(_shard)
    bounds = [(lo, min(lo + per_task, episodes)) for lo in range(0, episodes, per_task)]
    results = ray.get([task.remote(lo, hi, args) for lo, hi in bounds])
    runs = [run for shard_runs, _, _ in results for run in shard_runs]
    report = json.loads(evaluation.report(json.dumps(runs)))
    report["shards"] = [{"episodes": [lo, hi], "node": node, "pid": pid} for (lo, hi), (_, node, pid) in zip(bounds, results)]
    return report


def slither_binary():
    """The `slither` command a sweep trains with: `$SLITHER_BIN`, else
    `slither` on the PATH, else this checkout's target/release/slither."""
    candidates = [os.environ.get("SLITHER_BIN"), shutil.which("slither"), str(Path(__file__).resolve().parents[4] / "target" / "release" / "slither")]
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    raise FileNotFoundError("slither.ray.sweep trains with the slither binary: cargo install --path crates/cli, or set SLITHER_BIN")


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"a config value must be a number, string, bool or list, got {value!r}")


def _toml_text(table, prefix=""):
    """A nested dict as TOML: plain keys first, then each sub-table."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    text = "\n".join(lines) + ("\n" if lines else "")
    for k, v in table.items():
        if isinstance(v, dict):
            name = f"{prefix}{k}"
            text += f"\n[{name}]\n" + _toml_text(v, name + ".")
    return text


def trial_config(base_text, overrides):
    """The TOML text of `base_text` with each dotted key of `overrides`
    (`"rollout.n_step"`) set: the config a sweep's trial trains with."""
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib
    config = tomllib.loads(base_text)
    for key, value in overrides.items():
        *tables, name = key.split(".")
        table = config
        for t in tables:
            table = table.setdefault(t, {})
            if not isinstance(table, dict):
                raise ValueError(f"{key}: {t} is a value, not a table, in the base config")
        table[name] = value
    return _toml_text(config)


def _rows(path):
    if not path.exists():
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def _score(row):
    """Higher is better: success first, then a shorter median time."""
    return (float(row["success_rate"]), -float(row.get("median_time_s") or "inf"))


def _train_trial(trial):
    """One Tune trial: a full `slither train` run, each evaluation reported
    as it lands in metrics.csv."""
    from ray import tune

    out = Path(trial["out"])
    out.mkdir(parents=True, exist_ok=True)
    overrides = {k: v for k, v in trial["space"].items() if k != "seed"}
    config = out / "config-in.toml"
    config.write_text(trial_config(trial["base"], overrides))
    command = [trial["binary"], "train", "--config", str(config), "--out", str(out)]
    if "seed" in trial["space"]:
        command += ["--seed", str(int(trial["space"]["seed"]))]
    if trial.get("minutes") is not None:
        command += ["--minutes", str(trial["minutes"])]
    log = open(out / "train.log", "w")
    run = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
    reported = 0
    while True:
        done = run.poll() is not None
        rows = _rows(out / "metrics.csv")
        for row in rows[reported:]:
            tune.report({**{k: float(v) for k, v in row.items() if v not in ("", None)}, "done": False})
        reported = len(rows)
        if done:
            break
        time.sleep(0.5)
    log.close()
    if run.returncode != 0:
        raise RuntimeError(f"slither train exited {run.returncode}: {(out / 'train.log').read_text()[-2000:]}")
    tune.report({"success_rate": max((_score(r)[0] for r in rows), default=0.0), "policy": str(out / "policy.safetensors"), "done": True})


def sweep(search_space, *, config=None, minutes=None, out="slither-out/sweep", num_samples=1):
    """The shipped recipe (or `config`, a training TOML) under Ray Tune, one
    `slither train` per trial. `search_space` maps `"seed"` or a dotted
    config key to a value or a Tune domain (`tune.grid_search([...])`).
    Returns `{"best": {...}, "trials": [...]}`. The best trial is the one
    whose saved policy scored highest in the evaluation `slither train`
    saved it at (its header's `success_rate`; ties to the trial listed
    first); its policy.safetensors and metrics.csv are copied to
    `out/best.safetensors` and `out/best-metrics.csv`. On a cluster, `out`
    must be a folder every node sees (a shared file system)."""
    ray = _ray()
    from ray import tune

    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    # No config: `slither train`'s defaults, which are the shipped recipe.
    base = Path(config).read_text() if config is not None else ""
    binary = slither_binary()

    def trainable(space):
        # The trial's id too: samples of one setting must not share a folder.
        name = "-".join(f"{k}={v}" for k, v in sorted(space.items())).replace("/", "_") + "-" + tune.get_context().get_trial_id()
        _train_trial({"out": str(out / "trials" / name), "space": space, "base": base, "binary": binary, "minutes": minutes})

    tuner = tune.Tuner(
        tune.with_resources(trainable, {"cpu": 1}),
        param_space=search_space,
        # One actor per CPU for every trial: starting a worker costs seconds.
        tune_config=tune.TuneConfig(num_samples=num_samples, reuse_actors=True),
        run_config=tune.RunConfig(storage_path=str(out / "tune"), name="sweep", verbose=0),
    )
    results = tuner.fit()
    trials = []
    for r in results:
        if r.error is not None:
            raise RuntimeError(f"a trial failed: {r.error}")
        rows = [row for row in r.metrics_dataframe.to_dict("records") if not row.get("done")]
        policy = Path(r.metrics["policy"])
        saved = json.loads(policy.with_suffix(".json").read_text())["extra"]["success_rate"] if policy.exists() else None
        trials.append({"config": r.config, "policy": str(policy), "evaluations": len(rows), "saved_success_rate": saved})
    ranked = [t for t in trials if t["saved_success_rate"] is not None]
    if not ranked:
        raise RuntimeError(f"no trial saved a policy: give them more decisions than their first evaluation ({out / 'trials'})")
    best = max(ranked, key=lambda t: t["saved_success_rate"])
    shutil.copyfile(best["policy"], out / "best.safetensors")
    shutil.copyfile(Path(best["policy"]).parent / "metrics.csv", out / "best-metrics.csv")
    summary = {"best": {**best, "policy": str(out / "best.safetensors")}, "trials": trials}
    (out / "sweep.json").write_text(json.dumps(summary, indent=2, default=str))
    return summary


def connect(address, timeout_s=5.0):
    """`ray.init(address=address)`, after checking within `timeout_s` that
    something answers there: Ray itself retries an address for a minute."""
    ray = _ray()
    # HOST:PORT only: `ray://…` and other forms go to Ray as they are.
    if address is not None and re.fullmatch(r"[\w.\-]+:\d+", address):
        host, _, port = address.rpartition(":")
        try:
            socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout_s).close()
        except (OSError, ValueError) as e:
            raise ConnectionError(f"no Ray cluster answers at {address} within {timeout_s:g} s ({e}); start one with `ray start --head`") from None
    ray.init(address=address, log_to_driver=False)
    return ray


def _parse_set(text):
    key, _, values = text.partition("=")
    if not key or not values:
        raise argparse.ArgumentTypeError(f"--set expects KEY=V1,V2,… (a dotted config key), got {text!r}")

    def number(v):
        if v in ("true", "false"):
            return v == "true"
        for kind in (int, float):
            try:
                return kind(v)
            except ValueError:
                pass
        return v

    return key, [number(v) for v in values.split(",")]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m slither.ray", description=__doc__.split("\n\n")[0])
    ap.add_argument("--address", default=None, help="a Ray cluster, HOST:PORT (default: a local Ray)")
    ap.add_argument("--connect-timeout", type=float, default=5.0, help="seconds to wait for the address to answer")
    sub = ap.add_subparsers(dest="command", required=True)
    ev = sub.add_parser("eval", help="slither eval in Ray tasks; prints its JSON")
    ev.add_argument("--episodes", type=int, default=100)
    ev.add_argument("--episodes-per-task", type=int, default=4)
    ev.add_argument("--sizes", type=int, nargs=2, default=(4, 8))
    ev.add_argument("--map")
    ev.add_argument("--seed", type=int, default=0)
    ev.add_argument("--policy")
    ev.add_argument("--knowledge")
    sw = sub.add_parser("sweep", help="slither train under Ray Tune; prints the best trial")
    sw.add_argument("--config", help="base training TOML (default: the shipped recipe)")
    sw.add_argument("--seeds", type=int, nargs="+", default=[1])
    sw.add_argument("--set", type=_parse_set, action="append", default=[], metavar="KEY=V1,V2", help="a config key and its values")
    sw.add_argument("--minutes", type=float)
    sw.add_argument("--out", default="slither-out/sweep")
    args = ap.parse_args(argv)
    try:
        ray = connect(args.address, args.connect_timeout)
        if args.command == "eval":
            report = evaluate(
                args.episodes,
                episodes_per_task=args.episodes_per_task,
                sizes=tuple(args.sizes),
                map=args.map,
                seed=args.seed,
                policy=args.policy,
                knowledge=args.knowledge,
            )
            print(json.dumps(report))
        else:
            from ray import tune

            space = {"seed": tune.grid_search(args.seeds)}
            space.update({key: tune.grid_search(values) for key, values in args.set})
            print(json.dumps(sweep(space, config=args.config, minutes=args.minutes, out=args.out)["best"], default=str))
        ray.shutdown()
    except (ConnectionError, ValueError, TypeError, FileNotFoundError, ImportError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
