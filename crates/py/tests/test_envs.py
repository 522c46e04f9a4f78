"""The Python envs: Gymnasium's checkers, parity with the Rust env, seeding,
the vector envs, bad input."""

from pathlib import Path

import numpy as np
import pytest
import gymnasium as gym
from gymnasium.utils.env_checker import check_env
from gymnasium.utils.env_match import check_environments_match

import slither

ENVS = [("slither/LocalNav-v0", "local-nav", 7), ("slither/JointSpace-v0", "joint-space", 11)]


@pytest.mark.parametrize("env_id", [e[0] for e in ENVS])
def test_check_env_passes(env_id):
    env = gym.make(env_id).unwrapped
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("env_id,kind,act_dim", ENVS)
def test_python_env_matches_the_rust_env_for_1000_steps(env_id, kind, act_dim):
    # Random actions in [-1, 1]; the reference runs them in one Rust loop.
    rng = np.random.default_rng(7)
    actions = rng.uniform(-1, 1, (1000, act_dim)).astype(np.float32)
    seeds = [5 + e for e in range(1000)]
    ref_obs, ref_rewards = slither._core.reference_trace(kind, seeds, actions.tolist())

    env = gym.make(env_id)
    obs, _ = env.reset(seed=seeds[0])
    got_obs, got_rewards, episodes = [obs], [], 1
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        got_obs.append(obs)
        got_rewards.append(reward)
        if terminated or truncated:
            obs, _ = env.reset(seed=seeds[episodes])
            episodes += 1
            got_obs.append(obs)

    assert len(got_rewards) == 1000
    if kind == "local-nav":
        assert episodes > 10  # 80 decisions per episode: the resets are exercised too
    np.testing.assert_array_equal(np.asarray(got_obs), np.asarray(ref_obs, dtype=np.float32))
    np.testing.assert_array_equal(np.asarray(got_rewards, dtype=np.float32), np.asarray(ref_rewards, dtype=np.float32))
    # The run does something: the robot moves and the rewards vary.
    assert np.ptp(np.asarray(got_rewards)) > 0


@pytest.mark.parametrize("env_id", [e[0] for e in ENVS])
def test_seeding_reproduces(env_id):
    check_environments_match(gym.make(env_id), gym.make(env_id), num_steps=20, seed=3, skip_render=True)

    def run(seed):
        env = gym.make(env_id)
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        rng = np.random.default_rng(0)
        for _ in range(5):
            obs, reward, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
            trace.extend([obs, np.array([reward], dtype=np.float32)])
        return np.concatenate(trace)

    assert np.array_equal(run(3), run(3))
    assert not np.array_equal(run(3), run(4))


@pytest.mark.parametrize("vector_cls,env_id", [(slither.VectorLocalNavEnv, "slither/LocalNav-v0"), (slither.VectorJointSpaceEnv, "slither/JointSpace-v0")])
def test_vector_env_matches_n_single_envs_across_autoresets(vector_cls, env_id):
    n, base = 3, 10
    vec = vector_cls(n)
    assert vec.observation_space.shape == (n, slither.OBS_DIM)
    singles = [gym.make(env_id) for _ in range(n)]
    obs, _ = vec.reset(seed=base)
    # The Rust rollout's seeding rule: episodes numbered over all envs, in order.
    single_obs = np.stack([e.reset(seed=slither.episode_seed(base, k))[0] for k, e in enumerate(singles)])
    next_episode = n
    np.testing.assert_array_equal(obs, single_obs)
    rng = np.random.default_rng(1)
    # LocalNav episodes are 80 decisions: 170 steps cross two autoresets.
    steps = 170 if env_id == "slither/LocalNav-v0" else 40
    ended = 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, vec.action_space.shape).astype(np.float32)
        vobs, vrew, vterm, vtrunc, info = vec.step(actions)
        for k, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(actions[k])
            assert (vterm[k], vtrunc[k]) == (term, trunc)
            assert np.float32(vrew[k]) == np.float32(r)
            if term or trunc:
                ended += 1
                np.testing.assert_array_equal(info["final_obs"][k], o)
                assert info["_final_obs"][k]
                o, _ = e.reset(seed=slither.episode_seed(base, next_episode))
                next_episode += 1
            np.testing.assert_array_equal(vobs[k], o)
    if env_id == "slither/LocalNav-v0":
        assert ended == 2 * n


def test_maze_map_and_planning():
    maze = slither.Maze(4, 3, seed=2)
    assert (maze.width, maze.height, maze.cell_m) == (4, 3, 3.0)
    assert maze.extent_m() == (12.0, 9.0)
    # A perfect maze: a spanning tree has W·H − 1 passages.
    passages = sum(len(maze.neighbours(x, y)) for x in range(4) for y in range(3)) // 2
    assert passages == 4 * 3 - 1
    grid = maze.grid()
    cells = slither.grid_cells(grid)
    assert cells.shape == (grid.height, grid.width)
    assert set(np.unique(cells)) <= {0, 1} and (cells == 1).any() and (cells == 0).any()
    path, waypoints, length = grid.plan(maze.cell_centre(0, 0), maze.cell_centre(3, 2))
    assert length >= np.hypot(9, 6) and waypoints[-1][:2] == pytest.approx(path[-1])
    office = slither.load_map(Path(__file__).parents[3] / "maps" / "office.yaml")
    assert office.resolution_m > 0 and (slither.grid_cells(office) == 2).any()


def test_navigate_returns_the_cli_summary():
    summary, traj = slither.navigate(slither.Maze(2, 2, seed=1), trajectory=True)
    for key in ["reached", "reason", "sim_time_s", "wall_time_s", "path_length_m", "travelled_m", "waypoints", "replans"]:
        assert key in summary
    assert summary["reached"] and summary["reason"] == "reached"
    assert traj.shape[1] == len(slither.TRAJECTORY_COLUMNS) and len(traj) > 10
    # The body's centre comes within the goal tolerance (0.4 m; samples are
    # 0.1 s apart) of the far corner.
    goal = np.asarray(summary["goal"])
    assert np.hypot(*(traj[:, 1:3] - goal).T).min() < 0.5
    # Same seed, same run.
    again = slither.navigate(slither.Maze(2, 2, seed=1))
    assert again["sim_time_s"] == summary["sim_time_s"]
    # A goal in a wall is a failed run with its reason, not an exception.
    failed = slither.navigate(slither.Maze(2, 2, seed=1), start=(1.5, 1.5), goal=(3.0, -0.02))
    assert not failed["reached"] and failed["reason"] == "invalid_endpoint"


def test_bad_arguments_raise_python_exceptions():
    env = gym.make("slither/LocalNav-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="7 entries"):
        env.step(np.zeros(3, dtype=np.float32))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full(7, np.nan, dtype=np.float32))
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="n must be"):
        slither.VectorLocalNavEnv(0)
    with pytest.raises(ValueError, match="num_envs"):
        slither.VectorLocalNavEnv("four")
    vec = slither.VectorLocalNavEnv(2)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="one action per env"):
        vec._env.step(np.zeros((1, 7), dtype="<f4").tobytes())
    with pytest.raises(ValueError, match="one action per env"):
        vec.step(np.zeros((3, 7), dtype=np.float32))
    with pytest.raises(ValueError, match="unknown env"):
        slither._core.CoreEnv("swimmer")
    with pytest.raises(ValueError, match="maze size"):
        slither.Maze(0, 3)
    with pytest.raises(ValueError, match="outside"):
        slither.Maze(2, 2).cell_centre(5, 0)
    with pytest.raises(ValueError, match="No such file|not found|cannot read|could not"):
        slither.load_map("/nonexistent/map.yaml")
    with pytest.raises(ValueError, match="world must be"):
        slither._core.navigate(3.5, None, None, 0, None, None, False)
    with pytest.raises(ValueError):
        slither.navigate(slither.Maze(2, 2), policy="/nonexistent/policy.safetensors")
    with pytest.raises(ValueError, match="wall_height_m"):
        slither.navigate(slither.Maze(2, 2), wall_height_m=-1)


def test_evaluate_returns_the_cli_eval_fields():
    r = slither.evaluate(3, sizes=(2, 3), seed=4)
    for key in ["episodes", "success_rate", "median_time_s", "median_time_per_m", "failures", "runs_over_walls",
                "max_wall_penetration_m", "rejected_draws", "wall_height_m", "by_size"]:
        assert key in r, key
    assert r["episodes"] == 3 and r["wall_height_m"] == 1.0
    assert sum(row["episodes"] for row in r["by_size"]) == 3
    assert all(2 <= row["size"] <= 3 for row in r["by_size"])
    # The same episodes as `slither eval --episodes 3 --sizes 2-3 --seed 4`: deterministic.
    assert slither.evaluate(3, sizes=(2, 3), seed=4)["success_rate"] == r["success_rate"]
    with pytest.raises(ValueError, match="sizes"):
        slither.evaluate(1, sizes=(5, 3))


def test_env_keywords_set_terrain_reward_and_frame_and_match_the_rust_env():
    env = gym.make("slither/LocalNav-v0", terrain="rough:0.05", terrain_seed=3, reward={"progress": 5.0}, frame="head")
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (40, 7)).astype(np.float32)
    obs, _ = env.reset(seed=11)
    rewards = []
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        rewards.append(r)
    overrides = slither.env_overrides(terrain="rough:0.05", terrain_seed=3, reward={"progress": 5.0}, frame="head")
    _, ref_rewards = slither._core.reference_trace("local-nav", [11], actions.tolist(), overrides)
    assert np.array_equal(np.asarray(rewards, dtype=np.float32), np.asarray(ref_rewards, dtype=np.float32))
    # The keywords change the task: flat ground and default rewards differ.
    _, flat_rewards = slither._core.reference_trace("local-nav", [11], actions.tolist())
    assert not np.array_equal(np.asarray(ref_rewards), np.asarray(flat_rewards))


@pytest.mark.parametrize(
    "kwargs,expect",
    [({"terrain": "hills:1"}, "hills:1"), ({"reward": {"speed": 1.0}}, "speed"), ({"frame": "tail"}, "tail")],
)
def test_bad_env_keywords_raise_value_error(kwargs, expect):
    with pytest.raises(ValueError, match=expect):
        slither.LocalNavEnv(**kwargs)


def test_wall_height_puts_the_task_in_an_arena_and_a_run_over_a_wall_ends_the_episode():
    sidewind = np.array([0.33, 0.33, 1.0, 0.32, 0.32, 0.0, 0.0], dtype=np.float32)
    # The walls are drawn in the maps' wall colour where the view reaches them.
    env = gym.make("slither/LocalNav-v0", render_mode="rgb_array", wall_height=1.0, walls={"side_m": 3.0})
    env.reset(seed=0)
    assert np.all(env.render() == (40, 40, 40), axis=-1).sum() > 100
    plain = gym.make("slither/LocalNav-v0", render_mode="rgb_array")
    plain.reset(seed=0)
    assert np.all(plain.render() == (40, 40, 40), axis=-1).sum() == 0, "no walls without the keyword"
    # 5 cm walls are climbed: the episode ends with info["over_wall"].
    low = slither.LocalNavEnv(wall_height=0.05)
    low.reset(seed=0)
    ended = None
    for k in range(40):
        _, _, terminated, _, info = low.step(sidewind)
        if terminated:
            ended = info
            break
    assert ended is not None and ended["over_wall"]
    # 1 m walls hold the same gait for 80 s.
    high = slither.LocalNavEnv(wall_height=1.0)
    high.reset(seed=0)
    for _ in range(40):
        _, _, terminated, _, info = high.step(sidewind)
        assert not terminated and not info["over_wall"]
    with pytest.raises(ValueError, match="height_m"):
        slither.LocalNavEnv(wall_height=-1.0)
    # The vector env reports it per env too.
    vec = slither.VectorLocalNavEnv(2, wall_height=0.05)
    vec.reset(seed=0)
    climbed = np.zeros(2, dtype=bool)
    for _ in range(40):
        _, _, terminated, _, info = vec.step(np.stack([sidewind, sidewind]))
        assert np.array_equal(info["over_wall"], info["over_wall"] & terminated), "an over_wall step ends its episode"
        climbed |= info["over_wall"]
    assert climbed.any()


def test_navigate_and_evaluate_carry_the_cli_provenance():
    summary = slither.navigate(slither.Maze(2, 2, seed=1), seed=5)
    p = summary["provenance"]
    assert p["seed"] == 5 and p["policy"]["path"] == "shipped" and len(p["policy"]["sha256"]) == 64
    assert p["world"]["kind"] == "maze" and "params" in p
    shipped = slither.Policy()
    by_callable = slither.navigate(slither.Maze(2, 2, seed=1), policy=lambda obs: shipped(obs))
    assert by_callable["provenance"]["policy"]["path"] == "python callable"
    # A `Policy` runs as its file, and is recorded as it.
    by_policy = slither.navigate(slither.Maze(2, 2, seed=1), seed=5, policy=shipped)["provenance"]["policy"]
    assert by_policy == p["policy"], by_policy
    r = slither.evaluate(2, sizes=(2, 2), seed=4)
    assert r["provenance"]["world"] == {"kind": "mazes", "sides": [2, 2], "wall_height_m": 1.0, "cell_m": 3.0}


def test_rgb_array_render_draws_the_robot_and_record_video_writes_a_file(tmp_path):
    env = gym.make("slither/LocalNav-v0", render_mode="rgb_array")
    env.reset(seed=3)
    first = env.render()
    assert first.shape == (256, 256, 3) and first.dtype == np.uint8
    body = np.all(first == (43, 108, 176), axis=-1).sum()
    assert body > 50, "the links lying on the ground are drawn in blue"
    env.step(np.array([0.33, 0.33, 1.0, 0.32, 0.32, 0.0, 0.0], dtype=np.float32))
    assert not np.array_equal(first, env.render()), "the view follows the moving body"
    with pytest.raises(ValueError, match="render_mode"):
        slither.LocalNavEnv(render_mode="human")
    from gymnasium.wrappers import RecordVideo

    video = RecordVideo(gym.make("slither/LocalNav-v0", render_mode="rgb_array"), str(tmp_path), episode_trigger=lambda e: True, disable_logger=True)
    video.reset(seed=1)
    for _ in range(5):
        video.step(video.action_space.sample())
    video.close()
    files = list(tmp_path.glob("*.mp4"))
    assert files and files[0].stat().st_size > 1000, files


def test_a_policy_given_as_a_python_callable_drives_the_same_run_as_the_file():
    # A callable obs -> action (how an SB3 or RLlib model plugs in) runs the
    # whole navigator on the default task (0.5 Hz); a policy file of that
    # task wrapped as a Python callable takes exactly the run the navigator
    # takes with the file itself.
    maze = slither.Maze(4, 4, seed=2)
    paper_rate = str(Path(__file__).parents[3] / "policies" / "local-nav-0.5hz.safetensors")
    wrapped = slither.Policy(paper_rate)
    seen = []

    def external(obs):
        seen.append(obs)
        assert obs.shape == (slither.OBS_DIM,) and obs.dtype == np.float32
        return wrapped(obs)

    by_callable = slither.navigate(maze, policy=external)
    by_file = slither.navigate(maze, policy=paper_rate)
    assert by_callable["reached"] and len(seen) > 5
    for key in ("reached", "reason", "sim_time_s", "travelled_m", "waypoints", "replans"):
        assert by_callable[key] == by_file[key], key
    assert by_callable["provenance"]["policy"]["path"] == "python callable"
    # A `Policy` itself runs as its file, on the task its header records:
    # the shipped one at 5 Hz, exactly as `navigate` with no policy.
    by_policy, shipped = slither.navigate(maze, policy=slither.Policy()), slither.navigate(maze)
    for key in ("reached", "reason", "sim_time_s", "travelled_m", "waypoints", "replans"):
        assert by_policy[key] == shipped[key], key
    assert by_policy["sim_time_s"] != by_file["sim_time_s"], "the two policies decide at different rates"

    def broken(obs):
        raise RuntimeError("model exploded")

    with pytest.raises(RuntimeError, match="model exploded"):
        slither.navigate(maze, policy=broken)
    with pytest.raises(ValueError, match="7 entries"):
        slither.navigate(maze, policy=lambda obs: np.zeros(3))


def test_observations_cross_as_float32_bytes_not_lists():
    core = slither._core.CoreEnv("local-nav")
    raw = core.reset(3)
    assert isinstance(raw, bytes) and len(raw) == 4 * slither.OBS_DIM
    env = slither.LocalNavEnv()
    obs, _ = env.reset(seed=3)
    assert obs.dtype == np.float32 and obs.flags.writeable
    assert np.array_equal(obs, np.frombuffer(raw, dtype="<f4"))
    vec = slither.VectorLocalNavEnv(3)
    batch, _ = vec.reset(seed=3)
    assert batch.shape == (3, slither.OBS_DIM) and batch.dtype == np.float32
    assert np.array_equal(batch[1], env.reset(seed=slither.episode_seed(3, 1))[0])


def test_range_sensor_scans_go_to_info_and_the_observation_stays_21_values():
    env = slither.LocalNavEnv(wall_height=1.0, walls={"side_m": 3.0}, range_sensor={"beams": 72, "dropout": 0.0})
    obs, info = env.reset(seed=0)
    assert obs.shape == (21,)
    scan = info["scan"]
    assert scan["ranges_m"].shape == (72,) and scan["angles_rad"].shape == (72,)
    # In a 3 m arena every beam returns within the arena's diagonal.
    assert np.all(np.isfinite(scan["ranges_m"])) and scan["ranges_m"].max() < 4.3
    obs, _, _, _, info = env.step(np.zeros(7, dtype=np.float32))
    assert obs.shape == (21,) and info["scan"]["time_s"] > scan["time_s"]
    assert "scan" not in slither.LocalNavEnv().reset(seed=0)[1]
    with pytest.raises(ValueError, match="beams must be 1 to 4096"):
        slither.LocalNavEnv(range_sensor={"beams": 0})
    with pytest.raises(ValueError, match="unknown field"):
        slither.LocalNavEnv(range_sensor={"beam": 3})


def test_navigate_and_evaluate_without_the_map():
    full = slither.navigate(slither.Maze(3, 3, seed=2), seed=2)
    none = slither.navigate(slither.Maze(3, 3, seed=2), seed=2, knowledge="none")
    assert full["knowledge"] == "full" and full["map_accuracy"] is None
    assert none["knowledge"] == "none" and none["reached"], none["detail"]
    assert none["map_cells_observed"] > 1000 and none["map_accuracy"] > 0.97
    assert set(none["replans_by_cause"]) == {"blocked", "stuck", "recovery"}
    # The same run as `slither navigate --maze 3x3 --seed 2 --knowledge none`: deterministic.
    assert slither.navigate(slither.Maze(3, 3, seed=2), seed=2, knowledge="none")["sim_time_s"] == none["sim_time_s"]
    r = slither.evaluate(2, sizes=3, seed=1, knowledge="stale:1")
    assert r["knowledge"] == "stale:1" and r["full_success_rate"] is not None
    with pytest.raises(ValueError, match="knowledge expects full, none or stale:K"):
        slither.navigate(slither.Maze(2, 2), knowledge="partial")
    with pytest.raises(ValueError, match="K must be in 1"):
        slither.navigate(slither.Maze(2, 2), knowledge="stale:50")


def test_evaluate_takes_the_cell_size():
    r = slither.evaluate(2, sizes=3, seed=4, cell_m=2.5)
    assert r["provenance"]["world"]["cell_m"] == 2.5
    with pytest.raises(ValueError, match="larger than the 0.1 m walls"):
        slither.evaluate(1, sizes=3, cell_m=0.05)
    with pytest.raises(ValueError, match="between walls"):
        slither.evaluate(1, sizes=3, cell_m=1.0)
