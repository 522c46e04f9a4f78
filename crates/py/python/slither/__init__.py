"""slither: the snake-robot local-navigation task as Gymnasium environments,
mazes, map files and the hierarchical navigator, over the Rust core.

    import gymnasium as gym, slither
    env = gym.make("slither/LocalNav-v0")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    maze = slither.Maze(6, 4, seed=3)
    summary = slither.navigate(maze)          # the shipped policy, like `slither navigate`
    summary = slither.navigate(maze, params="nav.toml", terrain="rough:0.03")   # --params, --terrain

The physics, gaits and rewards are the Rust core's (`slither._core`), the
same code `slither train` uses: `reset(seed=s)` is the Rust env's
`reset(s)`, so observations and rewards match it step for step.
"""

import json

import numpy as np
import gymnasium as gym
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.utils import seeding
from gymnasium.vector.utils import batch_space

from . import _core

__all__ = [
    "LocalNavEnv",
    "JointSpaceEnv",
    "VectorLocalNavEnv",
    "env_overrides",
    "episode_seed",
    "Policy",
    "top_view",
    "VectorJointSpaceEnv",
    "Maze",
    "OccupancyGrid",
    "load_map",
    "navigate",
    "evaluate",
    "suite",
    "grid_cells",
    "OBS_DIM",
    "TRAJECTORY_COLUMNS",
]

OBS_DIM = _core.OBS_DIM
Maze = _core.Maze
OccupancyGrid = _core.OccupancyGrid
TRAJECTORY_COLUMNS = tuple(_core.TRAJECTORY_COLUMNS)

_OBS_SPACE = spaces.Box(-np.inf, np.inf, shape=(OBS_DIM,), dtype=np.float32)
_ACT_DIM = {"local-nav": 7, "joint-space": 11}


def _f32(buffer):
    """float32 bytes from the core as a (writable) NumPy array, no list in between."""
    return np.frombuffer(buffer, dtype="<f4").astype(np.float32)


def _f32_bytes(values):
    """An action (or n actions) as the float32 bytes the core takes."""
    return np.ascontiguousarray(values, dtype="<f4").tobytes()


def episode_seed(run_seed, episode):
    """The seed of episode `episode` of a vector env (or a `slither train`
    rollout) reset with `run_seed`: `run_seed·1_000_003 + episode` (mod 2⁶⁴)."""
    return (int(run_seed) * 1_000_003 + int(episode)) % 2**64


def _fresh_seed(np_random):
    return int(np_random.integers(0, 2**63 - 1))


def _check_seed(seed):
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= seed < 2**64:
        raise ValueError(f"seed must be an integer in [0, 2**64), got {seed!r}")
    return int(seed)


def env_overrides(terrain=None, terrain_seed=None, reward=None, frame=None, randomize=None, wall_height=None, walls=None):
    """The JSON the core takes for an env's keywords (None: the defaults).

    terrain: a SPEC §8 spec such as "rough:0.03+patches:0.3-1.0";
    terrain_seed: its seed; reward: a dict of RewardWeights fields
    (proximity, progress, smoothness, reach_bonus); frame: "robot" or
    "head"; randomize: a dict of DomainRandomization fields
    (friction_scale, mass_scale, torque_limit_nm as [min, max], terrains).
    wall_height: puts the task in a closed square arena with walls this
    high, m (SPEC §4's task is open ground; a body on top of a wall ends
    the episode, `info["over_wall"]`); walls: a dict of ArenaWalls fields
    (height_m, side_m 10, thickness_m 0.1, goal_clearance_m 0.5), which
    also turns the arena on.
    Unknown or bad values raise ValueError when the env is made.
    """
    over = {}
    if walls is not None or wall_height is not None:
        arena = dict(walls or {})
        if wall_height is not None:
            arena["height_m"] = float(wall_height)
        over["walls"] = arena
    sim = {}
    if terrain is not None:
        sim["terrain"] = str(terrain)
    if terrain_seed is not None:
        sim["terrain_seed"] = int(terrain_seed)
    if sim:
        over["sim"] = sim
    if reward is not None:
        over["reward"] = dict(reward)
    if frame is not None:
        over["frame"] = str(frame)
    if randomize is not None:
        over["randomize"] = dict(randomize)
    return json.dumps(over) if over else None


def top_view(links, goal, size_px=256, window_m=4.0, walls=()):
    """An H×W×3 uint8 top view centred on the body: a 1 m grid, wall
    footprints (x_min, y_min, x_max, y_max) in the maps' wall colour, the
    goal (red), the links coloured by height above the ground (blue on it,
    red lifted, the palette of the GIF and the replay page), the head dark."""
    img = np.full((size_px, size_px, 3), 255, dtype=np.uint8)
    pts = np.asarray([l[0] for l in links], dtype=np.float64)
    lift = np.asarray([l[1] for l in links], dtype=np.float64)
    centre = pts[:, :2].mean(axis=0)
    scale = size_px / window_m

    def to_px(xy):
        return np.stack([(xy[..., 0] - centre[0]) * scale + size_px / 2, size_px / 2 - (xy[..., 1] - centre[1]) * scale], -1)

    yy, xx = np.mgrid[0:size_px, 0:size_px]
    wx = (xx - size_px / 2) / scale + centre[0]
    wy = (size_px / 2 - yy) / scale + centre[1]
    on_grid = (np.abs(wx - np.round(wx)) < 0.5 / scale) | (np.abs(wy - np.round(wy)) < 0.5 / scale)
    img[on_grid] = (225, 225, 225)
    for x0, y0, x1, y1 in walls:
        # At least one pixel wide, so a 0.1 m wall shows at any scale.
        pad = 0.5 / scale
        img[(wx >= x0 - pad) & (wx <= x1 + pad) & (wy >= y0 - pad) & (wy <= y1 + pad)] = (40, 40, 40)

    def disc(p, r, colour):
        img[(xx - p[0]) ** 2 + (yy - p[1]) ** 2 <= r * r] = colour

    disc(to_px(np.asarray(goal, dtype=np.float64)), 0.1 * scale, (197, 48, 48))
    px = to_px(pts[:, :2])
    low, high = np.array([43, 108, 176]), np.array([229, 62, 62])
    for k in range(len(px) - 1):
        t = np.clip((0.5 * (lift[k] + lift[k + 1]) - 0.04) / 0.08, 0.0, 1.0)
        colour = tuple(int(v) for v in np.round(low + t * (high - low)))
        for f in np.linspace(0.0, 1.0, 8):
            disc(px[k] + f * (px[k + 1] - px[k]), 0.04 * scale, colour)
    disc(px[0], 0.05 * scale, (15, 15, 15))
    return img


class _CoreEnv(gym.Env):
    """A Gymnasium face on one of the core's envs (actions in [-1, 1]).
    `render_mode="rgb_array"`: `render()` returns a top view (`top_view`)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, kind, render_mode=None, range_sensor=None, **kwargs):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self._env = _core.CoreEnv(kind, env_overrides(**kwargs))
        if range_sensor is not None:
            if not isinstance(range_sensor, dict):
                raise ValueError(f"range_sensor must be a dict of settings (SPEC §9; {{}} for the defaults), got {range_sensor!r}")
            self._env.set_range_sensor(json.dumps(range_sensor))
        self.observation_space = _OBS_SPACE
        self.action_space = spaces.Box(-1.0, 1.0, shape=(_ACT_DIM[kind],), dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        # A given seed is the core's seed; without one, the next seed comes
        # from the generator seeded at the first reset (Gymnasium's rule).
        given = None if seed is None else _check_seed(seed)
        super().reset(seed=given)
        core_seed = given if given is not None else _fresh_seed(self.np_random)
        obs = _f32(self._env.reset(core_seed))
        return obs, self._scan_info({})

    def step(self, action):
        obs, reward, terminated, truncated, reached, over_wall = self._env.step(_f32_bytes(action))
        info = self._scan_info({"goals_reached": reached, "over_wall": bool(over_wall)})
        return _f32(obs), float(reward), bool(terminated), bool(truncated), info

    def _scan_info(self, info):
        """`info["scan"]` when the env has a range sensor: time_s, origin (x, y), angles_rad, ranges_m."""
        scan = self._env.scan()
        if scan is not None:
            time_s, origin, angles, ranges = scan
            info["scan"] = {
                "time_s": time_s,
                "origin": origin,
                "angles_rad": np.asarray(angles, dtype=np.float64),
                "ranges_m": np.asarray(ranges, dtype=np.float64),
            }
        return info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        links, goal, ground, walls = self._env.scene()
        return top_view([(l, l[2] - g) for l, g in zip(links, ground)], goal, walls=walls)


class LocalNavEnv(_CoreEnv):
    """SPEC §4: 21 observations, 7 CPG parameters in [-1, 1] held for 2 s,
    80 decisions per episode (the limit is `truncated`). Keywords:
    `render_mode` ("rgb_array"), `range_sensor` (a dict of SPEC §9 sensor
    settings, {} for the defaults: each reset and step then puts a scan
    from the head in `info["scan"]`; the observation stays the paper's 21
    values) and those of `env_overrides` (terrain, terrain_seed, reward,
    frame, randomize, wall_height, walls)."""

    def __init__(self, render_mode=None, **kwargs):
        super().__init__("local-nav", render_mode=render_mode, **kwargs)


class JointSpaceEnv(_CoreEnv):
    """The joint-space baseline: 11 joint targets in [-1, 1] (× π/2) at 50 Hz,
    8,000 steps per episode."""

    def __init__(self, render_mode=None, **kwargs):
        super().__init__("joint-space", render_mode=render_mode, **kwargs)


class _CoreVectorEnv(VectorEnv):
    """n envs stepped together in Rust threads with the GIL released.

    Same-step autoreset (`gymnasium.vector.AutoresetMode.SAME_STEP`): when an
    episode ends, `step` returns the new episode's first observation and puts
    the last one in `info["final_obs"]` (mask `info["_final_obs"]`). Seeds
    follow the Rust rollout's one rule (`episode_seed`): after `reset(seed=s)`
    env k starts episode k with seed `s·1_000_003 + k`, and every episode that
    ends is followed by the next episode number (counted over all envs, in
    env order within a step), so a run reproduces whatever the thread count.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, kind, num_envs, **kwargs):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise ValueError(f"num_envs must be an integer, got {num_envs!r}")
        self._env = _core.CoreVecEnv(kind, int(num_envs), env_overrides(**kwargs))
        self.num_envs = int(num_envs)
        self.single_observation_space = _OBS_SPACE
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(_ACT_DIM[kind],), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def reset(self, *, seed=None, options=None):
        if isinstance(seed, (list, tuple)):
            raise ValueError("give one integer seed: env k uses seed + k")
        # As for the single envs: a given seed is the core's, otherwise one is
        # drawn from `np_random` (which gymnasium's VectorEnv creates lazily).
        given = None if seed is None else _check_seed(seed)
        if given is not None:
            self._np_random, self._np_random_seed = seeding.np_random(given)
        base = given if given is not None else _fresh_seed(self.np_random)
        return _f32(self._env.reset(base)).reshape(self.num_envs, -1), {}

    def step(self, actions):
        a = np.asarray(actions, dtype=np.float32)
        if a.ndim == 0 or a.shape[0] != self.num_envs:
            raise ValueError(f"one action per env: {self.num_envs} envs, got actions of shape {a.shape}")
        obs, rewards, terminated, truncated, reached, finals, over_wall = self._env.step(_f32_bytes(a))
        obs = _f32(obs).reshape(self.num_envs, -1)
        rewards = _f32(rewards).astype(np.float64)
        terminated = np.asarray(terminated, dtype=bool)
        truncated = np.asarray(truncated, dtype=bool)
        info = {"goals_reached": np.asarray(reached, dtype=np.int64), "over_wall": np.asarray(over_wall, dtype=bool)}
        ended = terminated | truncated
        if ended.any():
            final = np.empty(self.num_envs, dtype=object)
            for k, o in enumerate(finals):
                if o is not None:
                    final[k] = _f32(o)
            info["final_obs"], info["_final_obs"] = final, ended
        return obs, rewards, terminated, truncated, info


class VectorLocalNavEnv(_CoreVectorEnv):
    """`num_envs` LocalNav envs stepped together in Rust threads."""

    def __init__(self, num_envs, **kwargs):
        super().__init__("local-nav", num_envs, **kwargs)


class VectorJointSpaceEnv(_CoreVectorEnv):
    """`num_envs` joint-space envs stepped together in Rust threads."""

    def __init__(self, num_envs, **kwargs):
        super().__init__("joint-space", num_envs, **kwargs)


def load_map(path):
    """A ROS map file (YAML + PGM/PNG) as an `OccupancyGrid`."""
    return _core.load_map(str(path))


def grid_cells(grid):
    """An `OccupancyGrid`'s cells as a (height, width) uint8 array, row 0 at the
    lowest y: 0 free, 1 occupied, 2 unknown."""
    return np.frombuffer(grid.cell_codes(), dtype=np.uint8).reshape(grid.height, grid.width)


class Policy:
    """A policy file from `slither train` (default: the shipped policy) as a
    callable: `Policy()(obs)` is the action the navigator would take. Given
    as `policy=` to `navigate` or `evaluate` it runs as its file, on the task
    its header records (the shipped policy decides at 5 Hz); any other
    callable runs on the default task (SPEC §4: 0.5 Hz)."""

    def __init__(self, path=None):
        self.path = None if path is None else str(path)
        self._policy = _core.PolicyFile(self.path)

    def __call__(self, obs):
        return np.asarray(self._policy(np.asarray(obs, dtype=np.float32).reshape(-1).tolist()), dtype=np.float32)


def _optional_path(path):
    """A file argument as the core takes it: None, a path, or a `Policy`'s file."""
    if isinstance(path, Policy):
        return path.path
    return None if path is None else str(path)


def _optional_terrain(terrain):
    return None if terrain is None else str(terrain)


def _policy_and_actor(policy, actor):
    """(policy file or None, callable actor or None): a `Policy` is its file, any other callable
    `policy` is the actor."""
    if isinstance(policy, Policy):
        if actor is not None:
            raise ValueError("give a policy or an actor, not both")
        return policy.path, None
    if callable(policy):
        if actor is not None:
            raise ValueError("give a callable as policy or as actor, not both")
        policy, actor = None, policy
    if actor is not None and policy is not None:
        raise ValueError("give a policy file or a callable actor, not both")
    if actor is not None and not callable(actor):
        raise ValueError(f"actor must be a callable obs -> action, got {actor!r}")
    return policy, actor


def _as_actor(act):
    """A Python callable obs → action as the core's actor (lists of floats in and out)."""

    def actor(obs):
        return np.asarray(act(np.asarray(obs, dtype=np.float32)), dtype=np.float64).reshape(-1).tolist()

    return actor


def navigate(
    world,
    start=None,
    goal=None,
    *,
    seed=0,
    policy=None,
    wall_height_m=None,
    trajectory=False,
    params=None,
    terrain=None,
    actor=None,
    knowledge=None,
    clutter=None,
    realism=None,
):
    """Runs the hierarchical navigator (A* → waypoints → policy → CPG → PID →
    physics) in `world` — a `Maze`, an `OccupancyGrid` or a map file path —
    exactly as `slither navigate` does: the same arguments give the same
    summary (`slither.navigate(slither.Maze(3, 3, seed=1), seed=1)` is
    `slither navigate --maze 3x3 --seed 1 --json`).

    Without `start`/`goal`, a maze is crossed corner to corner and a map gets a
    random pair drawn from `seed`. `policy` is a .safetensors file from
    `slither train` (default: the shipped policy), or any callable mapping a
    21-float observation of `slither/LocalNav-v0` to its 7-float action — a
    policy trained elsewhere, e.g.
    `policy=lambda obs: model.predict(obs, deterministic=True)[0]` for a
    Stable-Baselines3 model (examples/sb3_td3.py); `actor=` takes such a
    callable too (give one of `policy` and `actor`). A callable runs on the
    default task (SPEC §4), a file on the task its header records.

    `params`: a TOML params file, the CLI's `--params` (planner, navigator
    and `[world]` settings; crates/nav/src/params.rs). `terrain`: a SPEC §8
    spec such as "rough:0.03", the CLI's `--terrain` (seeded by `seed`).
    `wall_height_m`: the CLI's `--wall-height`. `knowledge`: the CLI's
    `--knowledge` (SPEC §9): "full" (default), "none" or "stale:K"; unless
    full, the robot maps the world with its range sensor as it goes and the
    summary adds map_cells_observed, map_accuracy, replans_by_cause and the
    replans' search times. `clutter`: the CLI's `--clutter` (SPEC §10),
    rocks per 100 m² of free floor, drawn from `seed`. `realism`: the CLI's
    `--realism` (SPEC §10), "ideal" (default), "realistic" or
    "KEY=V,…". A map file or grid gets
    walls `wall_height_m` tall, else the params file's `[world]
    wall_height_m`, else 1 m; a `Maze` keeps its own wall height unless
    `wall_height_m` or `params` is given. A setting that contradicts the
    policy or another argument raises ValueError, as the CLI refuses it.

    Returns the summary that `slither navigate --json` prints (reached,
    reason, sim_time_s, …, provenance); with `trajectory=True` also a
    (samples, 33) array with `TRAJECTORY_COLUMNS`. A run that fails is a
    result (`reached` False with its `reason`), not an error.
    """
    if not isinstance(world, (Maze, OccupancyGrid)):
        world = str(world)
    policy, actor = _policy_and_actor(policy, actor)
    summary_text, rows = _core.navigate(
        world,
        None if start is None else tuple(map(float, start)),
        None if goal is None else tuple(map(float, goal)),
        _check_seed(seed),
        _optional_path(policy),
        None if wall_height_m is None else float(wall_height_m),
        bool(trajectory),
        None if actor is None else _as_actor(actor),
        params=_optional_path(params),
        terrain=_optional_terrain(terrain),
        knowledge=None if knowledge is None else str(knowledge),
        clutter=None if clutter is None else float(clutter),
        realism=None if realism is None else str(realism),
    )
    summary = json.loads(summary_text)
    if trajectory:
        return summary, np.asarray(rows, dtype=np.float64).reshape(-1, len(TRAJECTORY_COLUMNS))
    return summary


def evaluate(
    episodes,
    *,
    sizes=(4, 8),
    map=None,
    seed=0,
    policy=None,
    wall_height_m=None,
    params=None,
    terrain=None,
    knowledge=None,
    cell_m=None,
    clutter=None,
    realism=None,
):
    """Zero-shot evaluation, exactly as `slither eval --json`: `episodes`
    random N×N mazes with N in `sizes` (inclusive; one int for one size),
    or random start/goal pairs drawn from one connected part of the map
    file `map`. Episode k uses seed `seed + k`. `policy`: a policy file
    (default: the shipped one). `params`, `terrain` and `wall_height_m` are
    the CLI's `--params`, `--terrain` and `--wall-height` (walls: the
    argument, else the params file's `[world] wall_height_m`, else 1 m);
    `knowledge` its `--knowledge` (unless "full", each episode also runs
    with the true map: full_success_rate, median_time_ratio_to_full);
    `cell_m` its `--cell` (the mazes' cell side, default 3.0 m); `clutter`
    its `--clutter` (rocks per 100 m² of free floor, fresh each episode);
    `realism` its `--realism` (sensing errors and latency, SPEC §10).
    Returns the same fields as the CLI: episodes, success_rate,
    median_time_s, median_time_per_m, failures, runs_over_walls,
    max_wall_penetration_m, rejected_draws, too_close_draws,
    median_path_length_m, wall_height_m, by_size, provenance."""
    return json.loads(
        _evaluation(
            sizes=sizes,
            map=map,
            seed=seed,
            policy=policy,
            wall_height_m=wall_height_m,
            params=params,
            terrain=terrain,
            knowledge=knowledge,
            cell_m=cell_m,
            clutter=clutter,
            realism=realism,
        ).run(int(episodes))
    )


def suite(policies=(None,), tiers=None):
    """SPEC §10's evaluation suite, exactly as `slither suite --json`:
    `policies` a sequence of policy files (None: the shipped policy),
    `tiers` "T0,T2" or a sequence of tier names (default: every tier,
    T0 to T5). Returns suite_version, reports (per policy: its rows, each
    with tier, case, eval_args, episodes, success_rate, success_ci95,
    median_time_per_m, median_path_efficiency, failures, target_success,
    wall_time_s)
    and separated (per pair of policies, the cases whose 95 % intervals
    do not overlap)."""
    if isinstance(policies, (str, bytes)) or hasattr(policies, "__fspath__"):
        policies = [policies]
    if tiers is not None and not isinstance(tiers, str):
        tiers = ",".join(str(t) for t in tiers)
    return json.loads(_core.suite([_optional_path(p) for p in policies], tiers))


def _evaluation(*, sizes, map, seed, policy, wall_height_m, params, terrain, knowledge, cell_m, clutter, realism):
    """The core's evaluation for `evaluate`'s arguments, checked and converted once."""
    lo, hi = (int(sizes), int(sizes)) if np.isscalar(sizes) else tuple(int(v) for v in sizes)
    return _core.Evaluation(
        (lo, hi),
        _optional_path(map),
        _check_seed(seed),
        _optional_path(policy),
        None if wall_height_m is None else float(wall_height_m),
        params=_optional_path(params),
        terrain=_optional_terrain(terrain),
        knowledge=None if knowledge is None else str(knowledge),
        cell_m=None if cell_m is None else float(cell_m),
        clutter=None if clutter is None else float(clutter),
        realism=None if realism is None else str(realism),
    )


gym.register(id="slither/LocalNav-v0", entry_point=LocalNavEnv)
gym.register(id="slither/JointSpace-v0", entry_point=JointSpaceEnv)
