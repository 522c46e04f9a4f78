//! The local-navigation environment of SPEC §4: every 2 s the agent sets
//! the 7 CPG parameters from 21 ego-centric observations to reach a goal
//! on open ground.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_gait::{ACTION_DIM, CpgParams};
use slither_learn::{Env, Step};
use slither_plan::Maze;
use slither_sim::Vec3;

use crate::TaskError;
use crate::config::{ArenaWalls, LocalNavConfig};
use crate::maze::{MazeEpisodes, maze_walls};
use crate::reward::RewardWeights;
use crate::robot::{FrameKind, Robot, TickObserver, axis_angle, yaw_rotation};

/// Length of the paper's observation ([`ObservationLayout::Paper21`]).
pub const OBS_DIM: usize = 21;

/// What the local policy observes. SPEC §9: the paper's 21 values unless a
/// policy's header names another layout, as `config.env.observation`; a
/// header without it (every paper-21 policy) observes the paper's 21.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ObservationLayout {
    /// The paper's 21: 11 joint angles, the mean IMU specific force (3),
    /// the goal displacement in the ego frame (3), the rotation to the
    /// waypoint frame as axis (3) and angle (1).
    #[default]
    Paper21,
    /// The paper's 21, then [`RANGE_SECTORS`] range features: the nearest
    /// wall or rock in each 45° sector around the observation frame's
    /// heading (straight ahead first, then counter-clockwise), over
    /// [`RANGE_FEATURE_MAX_M`] (1: nothing within reach). Each is the
    /// least of [`BEAMS_PER_SECTOR`] beams cast from the head, levelled,
    /// at the decision (SPEC §9's sensor geometry, without its noise).
    Paper21Sectors8,
}

/// Range sectors of [`ObservationLayout::Paper21Sectors8`].
pub const RANGE_SECTORS: usize = 8;
/// Beams cast per sector, evenly spread across it.
pub const BEAMS_PER_SECTOR: usize = 4;
/// The range features' reach, m (SPEC §9's sensor's maximum range).
pub const RANGE_FEATURE_MAX_M: f64 = 4.0;

impl ObservationLayout {
    /// Every layout this build can produce.
    pub const ALL: [ObservationLayout; 2] = [ObservationLayout::Paper21, ObservationLayout::Paper21Sectors8];

    /// Its name in headers and configs.
    pub fn name(self) -> &'static str {
        match self {
            ObservationLayout::Paper21 => "paper-21",
            ObservationLayout::Paper21Sectors8 => "paper-21+sectors-8",
        }
    }

    /// Whether it is the paper's 21 (the default).
    pub fn is_paper(&self) -> bool {
        *self == ObservationLayout::Paper21
    }

    /// Values per observation.
    pub fn dim(self) -> usize {
        match self {
            ObservationLayout::Paper21 => OBS_DIM,
            ObservationLayout::Paper21Sectors8 => OBS_DIM + RANGE_SECTORS,
        }
    }
}

/// The range features of [`ObservationLayout::Paper21Sectors8`] for a
/// frame heading `yaw_rad`: per sector, the nearest return over
/// [`RANGE_FEATURE_MAX_M`].
pub fn range_features(sim: &slither_sim::Sim, yaw_rad: f64) -> [f32; RANGE_SECTORS] {
    let head = sim.state.head_pos;
    let sector_rad = std::f64::consts::TAU / RANGE_SECTORS as f64;
    let mut features = [1.0f32; RANGE_SECTORS];
    for (s, feature) in features.iter_mut().enumerate() {
        let nearest = (0..BEAMS_PER_SECTOR)
            .filter_map(|b| {
                let offset = ((b as f64 + 0.5) / BEAMS_PER_SECTOR as f64 - 0.5) * sector_rad;
                let angle = yaw_rad + s as f64 * sector_rad + offset;
                sim.wall_grid().cast_ray([head.x, head.y], [angle.cos(), angle.sin()], head.z, RANGE_FEATURE_MAX_M)
            })
            .fold(RANGE_FEATURE_MAX_M, f64::min);
        *feature = (nearest / RANGE_FEATURE_MAX_M) as f32;
    }
    features
}

impl std::fmt::Display for ObservationLayout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ObservationLayout {
    type Err = String;

    fn from_str(s: &str) -> Result<ObservationLayout, String> {
        ObservationLayout::ALL.into_iter().find(|l| l.name() == s).ok_or_else(|| {
            let names: Vec<&str> = ObservationLayout::ALL.iter().map(|l| l.name()).collect();
            format!("observation layout \"{s}\" is not one this build has ({})", names.join(", "))
        })
    }
}

impl serde::Serialize for ObservationLayout {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for ObservationLayout {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

/// A goal and the heading of the waypoint frame's x axis there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Goal {
    /// Position, m.
    pub x: f64,
    /// Position, m.
    pub y: f64,
    /// Direction of the path segment ending at the goal, rad.
    pub heading_rad: f64,
}

/// The SPEC §4 observation of `robot` toward `goal`, each block scaled to
/// order 1: joints (rad), mean IMU specific force (g), displacement to the
/// goal in the ego frame (× `displacement_scale`), rotation ego frame →
/// waypoint frame as unit axis and angle/π.
pub fn observation(robot: &Robot, cfg: &LocalNavConfig, goal: Goal) -> Vec<f32> {
    let frame = robot.observed_frame(cfg.frame);
    let mut obs = Vec::with_capacity(cfg.observation.dim());
    obs.extend(robot.sim.state.joint_pos.iter().map(|&q| q as f32));
    obs.extend(robot.imu_mean().iter().map(|&f| (f / slither_sim::STANDARD_GRAVITY_MPS2) as f32));
    let to_goal = Vec3::new(goal.x - frame.origin.x, goal.y - frame.origin.y, 0.0);
    let local = frame.rot.transpose() * to_goal;
    obs.extend(local.iter().map(|&d| (d * cfg.displacement_scale) as f32));
    let (axis, angle) = axis_angle(&(frame.rot.transpose() * yaw_rotation(goal.heading_rad)));
    obs.extend(axis.iter().map(|&a| a as f32));
    obs.push((angle / std::f64::consts::PI) as f32);
    if cfg.observation == ObservationLayout::Paper21Sectors8 {
        obs.extend(range_features(&robot.sim, frame.yaw()));
    }
    obs
}

/// The SPEC §4 environment. Goals re-spawn when reached (training); in
/// [`evaluate`] each episode has one fixed goal.
#[derive(Clone, Debug)]
pub struct LocalNavEnv {
    cfg: LocalNavConfig,
    /// The robot.
    pub robot: Robot,
    /// Settled robot every episode starts from.
    start: Robot,
    /// Current goal.
    pub goal: Goal,
    prev_action: Vec<f32>,
    prev_distance: f64,
    decisions: u64,
    /// Whether reached goals re-spawn (set by [`LocalTask::reset_with`]).
    respawn: bool,
    episode_seed: u64,
    spawns: u64,
    /// Simulator divergences caught (each ends its episode).
    pub divergences: u64,
    /// Decisions that ended with the body on top of an arena's or a maze's
    /// wall (each ends its episode; see [`ArenaWalls`]).
    pub over_walls: u64,
    /// Centre of the arena, (x, y) m, when the task has an arena.
    arena_centre: Option<[f64; 2]>,
    /// This episode's maze, when episodes are in mazes (`cfg.maze`).
    maze: Option<Maze>,
    /// A discrete action head: when set, an action scores these gaits and
    /// the best-scoring one is held (see [`LocalNavEnv::with_head`]).
    pub head: Option<Vec<[f32; ACTION_DIM]>>,
}

impl LocalNavEnv {
    /// An env; panics never, fails on a bad config.
    pub fn new(cfg: LocalNavConfig) -> Result<LocalNavEnv, TaskError> {
        cfg.validate().map_err(TaskError::Config)?;
        let mut start = Robot::new(&cfg.sim, &cfg.gait, vec![])?;
        let arena_centre = cfg.walls.as_ref().map(|_| {
            let c = start.sim.com();
            [c.x, c.y]
        });
        if let (Some(walls), Some(centre)) = (&cfg.walls, arena_centre) {
            start = Robot::new(&cfg.sim, &cfg.gait, walls.boxes(centre))?;
        }
        start.settle(cfg.settle_s)?;
        let mut env = LocalNavEnv {
            robot: start.clone(),
            start,
            goal: Goal { x: 1.0, y: 0.0, heading_rad: 0.0 },
            prev_action: vec![0.0; ACTION_DIM],
            prev_distance: 1.0,
            decisions: 0,
            respawn: true,
            episode_seed: 0,
            spawns: 0,
            divergences: 0,
            over_walls: 0,
            arena_centre,
            maze: None,
            head: None,
            cfg,
        };
        env.prev_distance = env.distance();
        Ok(env)
    }

    /// The env with a discrete action head over `gaits`: actions are
    /// `gaits.len()` scores and the best-scoring gait is held.
    pub fn with_head(mut self, gaits: Vec<[f32; ACTION_DIM]>) -> LocalNavEnv {
        self.head = Some(gaits);
        self
    }

    /// The 7 CPG action values an env action stands for.
    pub fn decode(&self, action: &[f32]) -> Vec<f32> {
        match &self.head {
            Some(gaits) => slither_learn::checkpoint::head_action(gaits, action).to_vec(),
            None => action.to_vec(),
        }
    }

    /// The config.
    pub fn config(&self) -> &LocalNavConfig {
        &self.cfg
    }

    /// Distance from the frame origin to the goal in the ground plane, m.
    pub fn distance(&self) -> f64 {
        let o = self.robot.frame(self.cfg.frame).origin;
        ((self.goal.x - o.x).powi(2) + (self.goal.y - o.y).powi(2)).sqrt()
    }

    /// Sets the goal; the waypoint frame points from the robot toward it
    /// unless `heading_rad` is given.
    pub fn set_goal(&mut self, x: f64, y: f64, heading_rad: Option<f64>) {
        let o = self.robot.frame(self.cfg.frame).origin;
        let heading_rad = heading_rad.unwrap_or_else(|| (y - o.y).atan2(x - o.x));
        self.goal = Goal { x, y, heading_rad };
        self.prev_distance = self.distance();
    }

    /// The arena and its centre, when the task has walls.
    fn arena(&self) -> Option<(&ArenaWalls, [f64; 2])> {
        self.cfg.walls.as_ref().zip(self.arena_centre)
    }

    /// A new goal uniform in the square around the robot (not already
    /// reached; inside the arena's clear square when there are walls); in a
    /// maze, the centre of a random other cell.
    fn spawn_goal(&mut self) {
        let mut rng = StdRng::seed_from_u64(self.episode_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(self.spawns));
        self.spawns += 1;
        let o = self.robot.frame(self.cfg.frame).origin;
        if let Some(maze) = &self.maze {
            let cell_m = maze.config.cell_m;
            let here = ((o.x / cell_m).floor() as i64, (o.y / cell_m).floor() as i64);
            loop {
                let (x, y) = (rng.random_range(0..maze.width), rng.random_range(0..maze.height));
                if (x as i64, y as i64) != here {
                    let (gx, gy) = maze.cell_centre(x, y);
                    self.set_goal(gx, gy, None);
                    return;
                }
            }
        }
        let half = 0.5 * self.cfg.goal_square_m;
        loop {
            let (x, y) = (o.x + rng.random_range(-half..half), o.y + rng.random_range(-half..half));
            let inside = self.arena().is_none_or(|(walls, centre)| walls.clear(centre, x, y));
            if inside && ((x - o.x).powi(2) + (y - o.y).powi(2)).sqrt() > self.cfg.reach_m {
                self.set_goal(x, y, None);
                return;
            }
        }
    }

    /// The observation (SPEC §4), each block scaled to order 1.
    pub fn observe(&self) -> Vec<f32> {
        observation(&self.robot, &self.cfg, self.goal)
    }

    /// The test, at each sample of a hold, of whether the goal is reached.
    pub(crate) fn reach_test(&self) -> ReachTest {
        ReachTest { goal: self.goal, reach_m: self.cfg.reach_m, frame: self.cfg.frame }
    }

    /// Holds `action` (the 7 CPG values, sanitised) for one decision,
    /// stopping early if the goal is reached. Returns (reached, diverged).
    fn advance(&mut self, action: &[f32]) -> (bool, bool) {
        let a: Vec<f64> = action.iter().map(|&v| v as f64).collect();
        let mut reach = self.reach_test();
        match self.robot.hold(CpgParams::from_action(&a), self.cfg.decision_s, &mut reach) {
            Ok(reached) => (reached, false),
            Err(_) => (false, true),
        }
    }

    /// Where the robot would be after holding `action` for `decisions`
    /// decisions, as distance to the goal (0 if it gets there, infinite if
    /// the simulation diverges); the env is not changed.
    pub fn lookahead_for(&self, action: &[f32], decisions: u32) -> f64 {
        let mut probe = self.clone();
        for _ in 0..decisions.max(1) {
            match probe.advance(action) {
                (true, _) => return 0.0,
                (false, true) => return f64::INFINITY,
                (false, false) => {}
            }
        }
        probe.distance()
    }
}

/// Whether the frame origin is within `reach_m` of the goal: the env's
/// stop condition for a hold.
pub(crate) struct ReachTest {
    goal: Goal,
    reach_m: f64,
    frame: FrameKind,
}

impl TickObserver for ReachTest {
    fn after_tick(&mut self, sim: &slither_sim::Sim, _: &[f64]) -> bool {
        let o = self.frame.origin_in(sim);
        (self.goal.x - o.x).powi(2) + (self.goal.y - o.y).powi(2) < self.reach_m * self.reach_m
    }
}

/// How an episode starts, in Gymnasium's `reset(seed, options)` style.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ResetOptions {
    /// One fixed goal at this displacement (x, y) from the frame origin, m,
    /// that does not re-spawn when reached (evaluation). None: goals drawn
    /// in the goal square, a new one each time one is reached (training).
    pub goal: Option<(f64, f64)>,
}

/// An env whose task is [`LocalNavEnv`]'s (the CPG env itself, or the
/// joint-space baseline), so one evaluation serves both.
pub trait LocalTask: Env + Clone + Send + Sync {
    /// The task state (robot, goal, bookkeeping).
    fn task(&self) -> &LocalNavEnv;

    /// Starts an episode with `seed` as [`ResetOptions`] say; the observation.
    fn reset_with(&mut self, seed: u64, options: ResetOptions) -> Vec<f32>;
}

impl LocalTask for LocalNavEnv {
    fn task(&self) -> &LocalNavEnv {
        self
    }

    fn reset_with(&mut self, seed: u64, options: ResetOptions) -> Vec<f32> {
        self.start_episode(seed);
        match options.goal {
            Some((dx, dy)) => {
                self.respawn = false;
                let o = self.robot.frame(self.cfg.frame).origin;
                self.set_goal(o.x + dx, o.y + dy, None);
            }
            None => self.spawn_goal(),
        }
        self.observe()
    }
}

/// Runs `policy` in `env` from a fresh episode toward one goal at (dx, dy)
/// from the frame origin for at most `seconds`; the time to reach it, or None.
pub fn evaluate<E: LocalTask>(
    env: &mut E,
    seed: u64,
    dx: f64,
    dy: f64,
    seconds: f64,
    policy: &(impl Fn(&[f32]) -> Vec<f32> + ?Sized),
) -> Option<f64> {
    let mut obs = env.reset_with(seed, ResetOptions { goal: Some((dx, dy)) });
    let t0 = env.task().robot.sim.state.time_s;
    loop {
        if env.task().robot.sim.state.time_s - t0 >= seconds - 1e-9 {
            return None;
        }
        let step = env.step(&policy(&obs));
        if step.successes > 0 {
            return Some(env.task().robot.sim.state.time_s - t0);
        }
        if step.terminated {
            return None;
        }
        obs = step.obs;
    }
}

impl Env for LocalNavEnv {
    fn obs_dim(&self) -> usize {
        self.cfg.observation.dim()
    }

    fn act_dim(&self) -> usize {
        self.head.as_ref().map(|h| h.len()).unwrap_or(ACTION_DIM)
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        self.reset_with(seed, ResetOptions::default())
    }

    fn step(&mut self, action: &[f32]) -> Step {
        assert_eq!(action.len(), self.act_dim(), "a local-navigation action has {} entries", self.act_dim());
        let action = slither_gait::sanitize_action(&self.decode(action));
        let (reached, diverged) = self.advance(&action);
        self.conclude(&action, reached, diverged, 1.0, self.cfg.episode_decisions as u64)
    }
}

impl LocalNavEnv {
    /// The episode's robot (settled, randomised when training randomises)
    /// and fresh bookkeeping; the goal is the caller's.
    fn start_episode(&mut self, seed: u64) {
        if let Some(episodes) = &self.cfg.maze {
            self.start_in_maze(*episodes, seed);
        } else if self.cfg.randomize.changes_the_robot() {
            // This episode's robot and ground, settled like the nominal one.
            let sim = self.cfg.randomize.draw(&self.cfg.sim, seed);
            let walls = self.arena().map(|(walls, centre)| walls.boxes(centre)).unwrap_or_default();
            if let Ok(mut start) = Robot::new(&sim, &self.cfg.gait, walls)
                && start.settle(self.cfg.settle_s).is_ok()
            {
                self.start = start;
            }
        }
        self.robot = self.start.clone();
        let realism = self.cfg.randomize.draw_realism(&self.cfg.realism, seed);
        self.robot.set_realism(&realism, seed, self.cfg.frame);
        self.prev_action.fill(0.0);
        self.decisions = 0;
        self.respawn = true;
        self.episode_seed = seed;
        self.spawns = 0;
    }

    /// This episode's maze ([`MazeEpisodes::draw`]) and the robot
    /// (randomised when training randomises) lying straight in a random cell,
    /// centred on it, at a random heading, settled. Everything comes from
    /// `seed`: a randomised robot that fails to settle gives way to the
    /// nominal one in the same maze.
    fn start_in_maze(&mut self, episodes: MazeEpisodes, seed: u64) {
        let mut rng = StdRng::seed_from_u64(seed ^ 0x6D61_7A65); // "maze"
        let maze = episodes.draw(&mut rng);
        let (cx, cy) = maze.cell_centre(rng.random_range(0..maze.width), rng.random_range(0..maze.height));
        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let drawn = self.cfg.randomize.changes_the_robot().then(|| self.cfg.randomize.draw(&self.cfg.sim, seed));
        for sim in drawn.iter().chain([&self.cfg.sim]) {
            if let Ok(mut robot) = Robot::new(sim, &self.cfg.gait, maze_walls(&maze)) {
                robot.lay_centred(cx, cy, heading);
                if robot.settle(self.cfg.settle_s).is_ok() {
                    self.start = robot;
                    self.maze = Some(maze);
                    return;
                }
            }
        }
    }

    /// Bookkeeping after the robot moved under `action`: the reward (its
    /// proximity and smoothness terms × `time_scale`, the step's share of a
    /// decision, so a faster control rate pays the same per second), goal
    /// re-spawn, truncation after `episode_steps` steps, and a reset after a
    /// divergence.
    pub(crate) fn conclude(&mut self, action: &[f32], reached: bool, diverged: bool, time_scale: f64, episode_steps: u64) -> Step {
        self.decisions += 1;
        if diverged {
            self.divergences += 1;
            // The state is not finite: start over and end the episode.
            self.robot = self.start.clone();
            return Step { obs: self.observe(), reward: 0.0, terminated: true, truncated: false, successes: 0 };
        }
        if (self.arena_centre.is_some() || self.maze.is_some()) && self.robot.sim.wall_report().over_wall {
            // The mazes' rule: a body on top of a wall has left the task.
            self.over_walls += 1;
            let d = self.distance();
            self.prev_distance = d;
            return Step { obs: self.observe(), reward: 0.0, terminated: true, truncated: false, successes: 0 };
        }
        let d = self.distance();
        let w = &self.cfg.reward;
        let scaled = RewardWeights { proximity: w.proximity * time_scale, smoothness: w.smoothness * time_scale, ..w.clone() };
        if self.prev_action.len() != action.len() {
            self.prev_action = vec![0.0; action.len()];
        }
        let reward = scaled.reward(self.prev_distance, d, action, &self.prev_action, reached);
        self.prev_action.copy_from_slice(action);
        self.prev_distance = d;
        if reached && self.respawn {
            self.spawn_goal();
        }
        let truncated = self.decisions >= episode_steps;
        Step { obs: self.observe(), reward: reward as f32, terminated: false, truncated, successes: reached as u32 }
    }
}
