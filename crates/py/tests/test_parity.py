"""The Python front end and the CLI start navigation the same way (both go
through slither_nav's RunSetup and NavRun): the same arguments give the
same summary, field for field, but for the timings and the commit the two
builds recorded.

The `slither` binary comes from conftest.py's `slither_binary`."""

import json
import subprocess

import pytest

import slither

# Wall-clock measurements: they differ from run to run.
TIMING = {"wall_time_s", "plan_ms"}

# A params file that changes the planner and the navigator and sets the
# walls' height (a Maze then takes the setup's height, as `--maze` does).
PARAMS = """\
switch_m = 0.6
max_replans = 6
[plan]
margin_m = 0.25
[world]
wall_height_m = 1.2
"""


@pytest.fixture(scope="module")
def cli(slither_binary, repo_root):
    def run(*args):
        done = subprocess.run([str(slither_binary), *map(str, args)], cwd=repo_root, capture_output=True, text=True)
        assert done.stdout.strip(), f"slither {' '.join(map(str, args))} printed no JSON (exit {done.returncode}):\n{done.stderr}"
        return json.loads(done.stdout)

    return run


@pytest.fixture(scope="module")
def params_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("params") / "nav.toml"
    path.write_text(PARAMS)
    return path


def comparable(result):
    """`result` without its timings (at any depth), and without the git
    commit: the Python module and the binary may be built at different commits."""
    if isinstance(result, dict):
        return {k: comparable(v) for k, v in result.items() if k not in TIMING and k != "git_commit"}
    if isinstance(result, list):
        return [comparable(v) for v in result]
    return result


def differences(a, b, path=""):
    """Where `a` and `b` differ, as dotted paths with both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            where = f"{path}.{key}" if path else key
            if key not in a or key not in b:
                out.append(f"{where}: only in {'Python' if key in a else 'the CLI'}")
            else:
                out += differences(a[key], b[key], where)
        return out
    return [] if a == b else [f"{path}: Python {a!r}, CLI {b!r}"]


def assert_same(by_python, by_cli):
    diff = differences(comparable(by_python), comparable(by_cli))
    assert not diff, (
        "Python and the CLI differ (a target/release/slither older than the tree differs too:"
        " cargo build --release -p slither-cli):\n  " + "\n  ".join(diff)
    )


def test_navigate_matches_slither_navigate(cli, tmp_path):
    by_cli = cli("navigate", "--maze", "3x3", "--seed", 1, "--json", "--out", tmp_path / "out")
    by_python = slither.navigate(slither.Maze(3, 3, seed=1), seed=1)
    assert by_cli["reached"]
    assert_same(by_python, by_cli)
    # The maze's seed is in the world's provenance, as `--maze --seed` records it.
    assert by_python["provenance"]["world"]["seed"] == 1
    assert by_python["provenance"]["world"]["label"] == "3×3 maze, seed 1"


def test_navigate_with_params_and_terrain_matches_the_cli(cli, params_file, tmp_path):
    by_cli = cli(
        "navigate", "--maze", "3x3", "--seed", 1, "--json", "--out", tmp_path / "out",
        "--params", params_file, "--terrain", "rough:0.03",
    )
    by_python = slither.navigate(slither.Maze(3, 3, seed=1), seed=1, params=params_file, terrain="rough:0.03")
    assert_same(by_python, by_cli)
    p = by_python["provenance"]
    assert p["params"]["switch_m"] == 0.6 and p["params"]["plan"]["margin_m"] == 0.25
    assert p["params"]["local"]["sim"]["terrain"] == "rough:0.03" and p["params"]["local"]["sim"]["terrain_seed"] == 1
    assert p["world"]["wall_height_m"] == 1.2 and by_python["wall_height_m"] == 1.2


def test_navigate_with_a_wall_height_matches_the_cli(cli, tmp_path):
    by_cli = cli("navigate", "--maze", "3x3", "--seed", 2, "--json", "--out", tmp_path / "out", "--wall-height", 0.8)
    by_python = slither.navigate(slither.Maze(3, 3, seed=2), seed=2, wall_height_m=0.8)
    assert_same(by_python, by_cli)


def test_clutter_matches_the_cli(cli, tmp_path):
    by_cli = cli("navigate", "--maze", "3x3", "--seed", 1, "--json", "--out", tmp_path / "out", "--clutter", 8)
    by_python = slither.navigate(slither.Maze(3, 3, seed=1), seed=1, clutter=8)
    assert_same(by_python, by_cli)
    assert by_python["provenance"]["world"]["clutter_per_100m2"] == 8.0
    by_cli = cli("eval", "--episodes", 2, "--sizes", "3-3", "--seed", 5, "--json", "--clutter", 4)
    assert_same(slither.evaluate(2, sizes=(3, 3), seed=5, clutter=4), by_cli)


def test_realism_matches_the_cli(cli, tmp_path):
    by_cli = cli("navigate", "--maze", "3x3", "--seed", 1, "--json", "--out", tmp_path / "out", "--realism", "realistic")
    by_python = slither.navigate(slither.Maze(3, 3, seed=1), seed=1, realism="realistic")
    assert_same(by_python, by_cli)
    assert by_python["provenance"]["params"]["local"]["realism"]["latency_ms"] == 50.0
    with pytest.raises(ValueError, match="realism expects"):
        slither.navigate(slither.Maze(2, 2, seed=1), realism="noisy")


def test_evaluate_matches_slither_eval(cli):
    by_cli = cli("eval", "--episodes", 3, "--sizes", "3-3", "--seed", 5, "--json")
    by_python = slither.evaluate(3, sizes=(3, 3), seed=5)
    assert by_cli["episodes"] == 3
    assert_same(by_python, by_cli)


def test_evaluate_with_params_and_terrain_matches_the_cli(cli, params_file):
    args = ["--episodes", 3, "--sizes", "3-3", "--seed", 5, "--json", "--params", params_file, "--terrain", "rough:0.03"]
    by_cli = cli("eval", *args)
    by_python = slither.evaluate(3, sizes=(3, 3), seed=5, params=params_file, terrain="rough:0.03")
    assert_same(by_python, by_cli)
    assert by_python["wall_height_m"] == 1.2


def test_a_maze_keeps_its_wall_height_unless_the_run_sets_one(params_file):
    low = slither.Maze(2, 2, seed=1, wall_height_m=0.5)
    assert slither.navigate(low)["provenance"]["world"]["wall_height_m"] == 0.5
    assert slither.navigate(low, wall_height_m=0.9)["provenance"]["world"]["wall_height_m"] == 0.9
    assert slither.navigate(low, params=params_file)["provenance"]["world"]["wall_height_m"] == 1.2


def test_bad_params_and_terrain_raise_value_errors_naming_them(params_file, tmp_path):
    maze = slither.Maze(2, 2, seed=1)
    with pytest.raises(ValueError, match="bumpy"):
        slither.navigate(maze, terrain="bumpy:3")
    with pytest.raises(ValueError, match="contradicts"):
        slither.navigate(maze, params=params_file, wall_height_m=2.0)
    bad = tmp_path / "bad.toml"
    bad.write_text("[plan]\nno_such_key = 1\n")
    with pytest.raises(ValueError, match="bad.toml"):
        slither.navigate(maze, params=bad)
    with pytest.raises(ValueError, match="bumpy"):
        slither.evaluate(1, sizes=2, terrain="bumpy:3")
    # A callable actor takes the params file and terrain too (on the default task).
    shipped = slither.Policy()
    run = slither.navigate(maze, seed=1, actor=shipped, params=params_file, terrain="rough:0.03")
    assert run["provenance"]["policy"]["path"] == "python callable"
    assert run["provenance"]["params"]["local"]["sim"]["terrain"] == "rough:0.03"
    with pytest.raises(ValueError, match="not both"):
        slither.navigate(maze, policy="policies/local-nav.safetensors", actor=shipped)
