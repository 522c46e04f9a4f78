"""A Ray cluster of two nodes on this machine, on loopback addresses only
(127.0.0.2 and 127.0.0.3: Ray turns 127.0.0.1 into the machine's own
address), with a generated authentication token: a sharded evaluation runs
tasks on both nodes. `ray stop --force` at the end stops every Ray process
on the machine."""

import json
import os
import secrets
import shutil
import subprocess
import sys
import tempfile

import pytest

pytest.importorskip("ray")


def ray_cli(*args, env, timeout=60):
    ray_bin = os.path.join(os.path.dirname(sys.executable), "ray")
    return subprocess.run([ray_bin, *args], env=env, capture_output=True, text=True, timeout=timeout)


def test_a_two_node_cluster_on_loopback_runs_tasks_on_both_nodes():
    env = dict(os.environ, RAY_AUTH_TOKEN=secrets.token_hex(32), RAY_USAGE_STATS_ENABLED="0")
    # Short: Ray's socket paths under it must fit AF_UNIX's 107 bytes.
    temp_dir = tempfile.mkdtemp(prefix="ray-", dir="/tmp")
    port = "6391"
    try:
        head = ray_cli(
            "start", "--head", "--node-ip-address=127.0.0.2", f"--port={port}", "--num-cpus=1", "--include-dashboard=false",
            f"--temp-dir={temp_dir}", env=env,
        )
        assert head.returncode == 0, head.stderr
        node = ray_cli("start", f"--address=127.0.0.2:{port}", "--node-ip-address=127.0.0.3", "--num-cpus=1", f"--temp-dir={temp_dir}", env=env)
        assert node.returncode == 0, node.stderr
        code = f"""
import json, ray, slither.ray as sr
sr.connect("127.0.0.2:{port}")
addresses = sorted(n["NodeManagerAddress"] for n in ray.nodes() if n["Alive"])
report = sr.evaluate(8, episodes_per_task=1, sizes=(3, 3), seed=3)
nodes = {{s["node"] for s in report["shards"]}}
print(json.dumps({{"addresses": addresses, "nodes": len(nodes), "episodes": report["episodes"]}}))
"""
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=180)
        assert done.returncode == 0, done.stderr[-3000:]
        seen = json.loads(done.stdout.strip().splitlines()[-1])
        assert seen == {"addresses": ["127.0.0.2", "127.0.0.3"], "nodes": 2, "episodes": 8}
    finally:
        ray_cli("stop", "--force", env=env)
        shutil.rmtree(temp_dir, ignore_errors=True)


