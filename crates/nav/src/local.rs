//! The local-navigation task of SPEC §4: every 2 s the agent sets the 7 CPG
//! parameters from 21 ego-centric observations to reach a goal on open
//! ground; a look-ahead teacher for imitation; the local evaluation.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use slither_gait::{ACTION_DIM, CpgParams, GaitConfig};
use slither_learn::{Env, Step, Teacher};
use slither_sim::{SimConfig, Vec3, WallBox};

use crate::robot::{FrameKind, Robot, axis_angle, yaw_rotation};

/// Length of the observation.
pub const OBS_DIM: usize = 21;

/// Weights of the reward terms (SPEC §4):
/// r = proximity/(0.1 + d) + progress·(d_prev − d) − smoothness·‖a − a_prev‖ (+ reach_bonus).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardWeights {
    /// w1: closeness. Kept small: with re-spawning goals a large w1 makes
    /// reaching a goal lower the reward (the next one is farther).
    pub proximity: f64,
    /// w2: per metre of progress toward the goal.
    pub progress: f64,
    /// w3: per unit of action change (‖·‖₂ in [-1, 1]⁷ units).
    pub smoothness: f64,
    /// Paid once per goal reached.
    pub reach_bonus: f64,
}

impl RewardWeights {
    /// The reward of one decision that moved the frame origin from
    /// `d_prev` to `d` metres from the goal while changing the action from
    /// `a_prev` to `a`.
    pub fn reward(&self, d_prev: f64, d: f64, a: &[f32], a_prev: &[f32], reached: bool) -> f64 {
        let change = a.iter().zip(a_prev).map(|(x, y)| ((x - y) as f64).powi(2)).sum::<f64>().sqrt();
        let bonus = if reached { self.reach_bonus } else { 0.0 };
        self.proximity / (0.1 + d) + self.progress * (d_prev - d) - self.smoothness * change + bonus
    }
}

impl Default for RewardWeights {
    fn default() -> Self {
        RewardWeights { proximity: 0.1, progress: 10.0, smoothness: 0.02, reach_bonus: 10.0 }
    }
}

/// The local-navigation task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LocalNavConfig {
    /// Physics.
    pub sim: SimConfig,
    /// Gait layer.
    pub gait: GaitConfig,
    /// Observation frame.
    pub frame: FrameKind,
    /// How long an action is held, s.
    pub decision_s: f64,
    /// Decisions per training episode (80 × 2 s = 160 s); the end is a truncation.
    pub episode_decisions: u32,
    /// Side of the square, centred on the robot, goals spawn in, m.
    pub goal_square_m: f64,
    /// A goal within this distance of the frame origin is reached, m.
    pub reach_m: f64,
    /// Reward weights.
    pub reward: RewardWeights,
    /// Time lying still before an episode, s.
    pub settle_s: f64,
    /// Displacements are multiplied by this in the observation, 1/m.
    pub displacement_scale: f64,
    /// Domain randomisation of training episodes (off by default).
    pub randomize: DomainRandomization,
    /// A closed square arena around the task (off by default: SPEC §4's
    /// task is open ground). Left out of written configs when off, so the
    /// policy headers of open-ground runs are as they were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walls: Option<ArenaWalls>,
}

/// Walls around the local task: a square arena of `side_m` inside, centred
/// on the middle of the body as built, with the mazes' wall contact and
/// their `over_wall` rule (a body on top of a wall ends the episode).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArenaWalls {
    /// Wall height, m (SPEC §5's maze walls: 1.0).
    pub height_m: f64,
    /// Inner side of the arena, m (the goal square, 8 m, fits inside).
    pub side_m: f64,
    /// Wall thickness, m.
    pub thickness_m: f64,
    /// Goals spawn at least this far from the walls, m.
    pub goal_clearance_m: f64,
}

impl Default for ArenaWalls {
    fn default() -> Self {
        ArenaWalls { height_m: 1.0, side_m: 10.0, thickness_m: 0.1, goal_clearance_m: 0.5 }
    }
}

impl ArenaWalls {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [("height_m", self.height_m), ("side_m", self.side_m), ("thickness_m", self.thickness_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("env.walls.{name} must be a finite number > 0, got {v}"));
            }
        }
        let c = self.goal_clearance_m;
        if !(c.is_finite() && c >= 0.0 && 2.0 * c < self.side_m) {
            return Err(format!("env.walls.goal_clearance_m must be ≥ 0 and under half of side_m ({}), got {c}", self.side_m));
        }
        Ok(())
    }

    /// The four wall boxes around `centre` (x, y), m.
    pub fn boxes(&self, centre: [f64; 2]) -> Vec<WallBox> {
        let (h, t) = (0.5 * self.side_m, self.thickness_m);
        let [cx, cy] = centre;
        let wall = |min: [f64; 2], max: [f64; 2]| WallBox { min, max, height_m: self.height_m };
        vec![
            wall([cx - h - t, cy - h - t], [cx + h + t, cy - h]),
            wall([cx - h - t, cy + h], [cx + h + t, cy + h + t]),
            wall([cx - h - t, cy - h], [cx - h, cy + h]),
            wall([cx + h, cy - h], [cx + h + t, cy + h]),
        ]
    }

    /// Whether a goal at (x, y) keeps its clearance inside the arena around `centre`.
    fn clear(&self, centre: [f64; 2], x: f64, y: f64) -> bool {
        let half = 0.5 * self.side_m - self.goal_clearance_m;
        (x - centre[0]).abs() <= half && (y - centre[1]).abs() <= half
    }
}

/// Domain randomisation (SPEC §8): each training episode draws its robot
/// and its ground from these ranges, with the episode's seed. Everything
/// off (no range, no terrains) by default; evaluations always run the
/// nominal task.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DomainRandomization {
    /// Multiplies the ground's static and Coulomb friction: [min, max].
    pub friction_scale: Option<[f64; 2]>,
    /// Multiplies every link's mass (one factor per episode): [min, max].
    pub mass_scale: Option<[f64; 2]>,
    /// Motor torque limit, N·m (the robot's, which the simulator clamps at
    /// and the PIDs saturate at): [min, max].
    pub torque_limit_nm: Option<[f64; 2]>,
    /// Terrain specs (SPEC §8); each episode takes one, uniformly, with its
    /// own seed. Empty: the task's own `sim.terrain`.
    pub terrains: Vec<String>,
}

impl DomainRandomization {
    /// The shipped recipe's: friction ×0.8–1.2, link masses ×0.9–1.1,
    /// motor limit 9–11 N·m, and a terrain mix of flat ground (twice), rough
    /// ground (σ 3 and 5 cm), friction patches and 5° and 10° slopes.
    pub fn shipped() -> DomainRandomization {
        DomainRandomization {
            friction_scale: Some([0.8, 1.2]),
            mass_scale: Some([0.9, 1.1]),
            torque_limit_nm: Some([9.0, 11.0]),
            terrains: ["flat", "flat", "rough:0.03", "rough:0.05", "patches:0.3-1.0", "slope:5", "slope:10"].map(String::from).to_vec(),
        }
    }

    /// Whether anything is randomised.
    pub fn is_off(&self) -> bool {
        self.friction_scale.is_none() && self.mass_scale.is_none() && self.torque_limit_nm.is_none() && self.terrains.is_empty()
    }

    /// Checks the ranges and specs, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        for (name, range, low) in [
            ("friction_scale", self.friction_scale, 0.0),
            ("mass_scale", self.mass_scale, 0.0),
            ("torque_limit_nm", self.torque_limit_nm, 0.0),
        ] {
            if let Some([a, b]) = range
                && !(a.is_finite() && b.is_finite() && a > low && a <= b)
            {
                return Err(format!("env.randomize.{name} must be [min, max] with 0 < min ≤ max, got [{a}, {b}]"));
            }
        }
        for spec in &self.terrains {
            slither_sim::terrain::parse(spec).map_err(|e| format!("env.randomize.terrains: {e}"))?;
        }
        Ok(())
    }

    /// The robot and ground of the episode with `seed`.
    pub fn draw(&self, sim: &SimConfig, seed: u64) -> SimConfig {
        let mut rng = StdRng::seed_from_u64(seed ^ 0xD0_4A1D);
        let mut pick = |r: Option<[f64; 2]>| r.map(|[a, b]| if b > a { rng.random_range(a..=b) } else { a });
        let mut sim = sim.clone();
        if let Some(f) = pick(self.friction_scale) {
            sim.ground.mu_static *= f;
            sim.ground.mu_coulomb *= f;
        }
        if let Some(m) = pick(self.mass_scale) {
            sim.robot.link_mass_kg *= m;
            sim.robot.end_mass_kg *= m;
        }
        if let Some(t) = pick(self.torque_limit_nm) {
            sim.robot.torque_limit_nm = t;
        }
        if !self.terrains.is_empty() {
            sim.terrain = self.terrains[rng.random_range(0..self.terrains.len())].clone();
            sim.terrain_seed = seed;
        }
        sim
    }
}

impl Default for LocalNavConfig {
    fn default() -> Self {
        LocalNavConfig {
            sim: SimConfig::default(),
            gait: GaitConfig::default(),
            frame: FrameKind::Robot,
            decision_s: 2.0,
            episode_decisions: 80,
            goal_square_m: 8.0,
            reach_m: 0.4,
            reward: RewardWeights::default(),
            settle_s: 0.5,
            displacement_scale: 0.25,
            randomize: DomainRandomization::default(),
            walls: None,
        }
    }
}

impl LocalNavConfig {
    /// The config checked, without what only older files carry (the PID's
    /// copy of the motor limit, once checked against the robot's).
    pub fn validated(mut self) -> Result<LocalNavConfig, String> {
        self.validate()?;
        self.gait.pid.legacy_torque_limit_nm = None;
        Ok(self)
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        self.sim.validate().map_err(|e| e.to_string())?;
        self.gait.validate().map_err(|e| e.to_string())?;
        if let Some(old) = self.gait.pid.legacy_torque_limit_nm
            && old != self.sim.robot.torque_limit_nm
        {
            return Err(format!(
                "env.gait.pid.torque_limit_nm ({old}) differs from env.sim.robot.torque_limit_nm ({}): the motor limit is the robot's; drop the first",
                self.sim.robot.torque_limit_nm
            ));
        }
        let positive = [
            ("decision_s", self.decision_s),
            ("goal_square_m", self.goal_square_m),
            ("reach_m", self.reach_m),
            ("displacement_scale", self.displacement_scale),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("env.{name} must be a finite number > 0, got {v}"));
            }
        }
        let r = &self.reward;
        for (name, v) in [
            ("settle_s", self.settle_s),
            ("reward.proximity", r.proximity),
            ("reward.progress", r.progress),
            ("reward.smoothness", r.smoothness),
            ("reward.reach_bonus", r.reach_bonus),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("env.{name} must be a finite number ≥ 0, got {v}"));
            }
        }
        if self.episode_decisions == 0 {
            return Err("env.episode_decisions must be ≥ 1".into());
        }
        if let Some(w) = &self.walls {
            w.validate()?;
        }
        self.randomize.validate()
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
    let frame = robot.frame(cfg.frame);
    let mut obs = Vec::with_capacity(OBS_DIM);
    obs.extend(robot.sim.state.joint_pos.iter().map(|&q| q as f32));
    obs.extend(robot.imu_mean().iter().map(|&f| (f / slither_sim::STANDARD_GRAVITY_MPS2) as f32));
    let to_goal = Vec3::new(goal.x - frame.origin.x, goal.y - frame.origin.y, 0.0);
    let local = frame.rot.transpose() * to_goal;
    obs.extend(local.iter().map(|&d| (d * cfg.displacement_scale) as f32));
    let (axis, angle) = axis_angle(&(frame.rot.transpose() * yaw_rotation(goal.heading_rad)));
    obs.extend(axis.iter().map(|&a| a as f32));
    obs.push((angle / std::f64::consts::PI) as f32);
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
    /// Whether reached goals re-spawn.
    pub respawn: bool,
    episode_seed: u64,
    spawns: u64,
    /// Simulator divergences caught (each ends its episode).
    pub divergences: u64,
    /// Decisions that ended with the body on top of an arena wall (each
    /// ends its episode; see [`ArenaWalls`]).
    pub over_walls: u64,
    /// Centre of the arena, (x, y) m, when the task has walls.
    arena_centre: Option<[f64; 2]>,
    /// A discrete action head: when set, an action scores these gaits and
    /// the best-scoring one is held (see [`LocalNavEnv::with_head`]).
    pub head: Option<Vec<[f32; ACTION_DIM]>>,
}

impl LocalNavEnv {
    /// An env; panics never, fails on a bad config.
    pub fn new(cfg: LocalNavConfig) -> anyhow::Result<LocalNavEnv> {
        cfg.validate().map_err(anyhow::Error::msg)?;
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
    /// reached; inside the arena's clear square when there are walls).
    fn spawn_goal(&mut self) {
        let mut rng = StdRng::seed_from_u64(self.episode_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(self.spawns));
        self.spawns += 1;
        let o = self.robot.frame(self.cfg.frame).origin;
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

    /// Holds `action` for one decision, stopping early if the goal is
    /// reached. Returns (reached, diverged).
    /// A test, for each CPG tick, of whether the goal is reached.
    pub(crate) fn reach_test(&self) -> impl FnMut(&slither_sim::Sim) -> bool + use<> {
        let (goal, reach, kind) = (self.goal, self.cfg.reach_m, self.cfg.frame);
        move |sim: &slither_sim::Sim| {
            let o = if kind == FrameKind::Head { sim.state.head_pos } else { sim.com() };
            (goal.x - o.x).powi(2) + (goal.y - o.y).powi(2) < reach * reach
        }
    }

    fn advance(&mut self, action: &[f32]) -> (bool, bool) {
        let a: Vec<f64> = action.iter().map(|&v| v as f64).collect();
        let mut close = self.reach_test();
        match self.robot.hold(CpgParams::from_action(&a), self.cfg.decision_s, |sim, _| close(sim)) {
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

/// An env whose task is [`LocalNavEnv`]'s (the CPG env itself, or the
/// joint-space baseline), so one evaluation serves both.
pub trait LocalTask: Env + Clone + Send + Sync {
    /// The task state (robot, goal, bookkeeping).
    fn task_mut(&mut self) -> &mut LocalNavEnv;
}

impl LocalTask for LocalNavEnv {
    fn task_mut(&mut self) -> &mut LocalNavEnv {
        self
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
    env.reset(seed);
    let task = env.task_mut();
    task.respawn = false;
    let o = task.robot.frame(task.cfg.frame).origin;
    task.set_goal(o.x + dx, o.y + dy, None);
    let t0 = task.robot.sim.state.time_s;
    let mut obs = task.observe();
    loop {
        if env.task_mut().robot.sim.state.time_s - t0 >= seconds - 1e-9 {
            return None;
        }
        let step = env.step(&policy(&obs));
        if step.successes > 0 {
            return Some(env.task_mut().robot.sim.state.time_s - t0);
        }
        if step.terminated {
            return None;
        }
        obs = step.obs;
    }
}

impl Env for LocalNavEnv {
    fn obs_dim(&self) -> usize {
        OBS_DIM
    }

    fn act_dim(&self) -> usize {
        self.head.as_ref().map(|h| h.len()).unwrap_or(ACTION_DIM)
    }

    fn reset(&mut self, seed: u64) -> Vec<f32> {
        if !self.cfg.randomize.is_off() {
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
        self.prev_action.fill(0.0);
        self.decisions = 0;
        self.respawn = true;
        self.episode_seed = seed;
        self.spawns = 0;
        self.spawn_goal();
        self.observe()
    }

    fn step(&mut self, action: &[f32]) -> Step {
        assert_eq!(action.len(), self.act_dim(), "a local-navigation action has {} entries", self.act_dim());
        let action = self.decode(action);
        let action: Vec<f32> = action.iter().map(|&a| if a.is_finite() { a.clamp(-1.0, 1.0) } else { 0.0 }).collect();
        let (reached, diverged) = self.advance(&action);
        self.conclude(&action, reached, diverged, 1.0, self.cfg.episode_decisions as u64)
    }
}

impl LocalNavEnv {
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
        if self.arena_centre.is_some() && self.robot.sim.wall_report().over_wall {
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

/// The look-ahead teacher (SPEC §4): tries each of a few fixed gaits for one
/// decision on a copy of the simulator and picks the one that ends nearest
/// the goal; among those within `tie_m` of the best, the one nearest the
/// student's own action. Uses simulator snapshots, so it exists only in
/// training.
#[derive(Clone, Debug)]
pub struct LookaheadTeacher {
    /// Candidate actions, in [-1, 1]⁷.
    pub candidates: Vec<[f32; ACTION_DIM]>,
    /// Candidates ending within this much of the best count as equally good, m.
    pub tie_m: f64,
    /// Also try the student's own action, and keep it as the label when it
    /// is equally good (so the student is only corrected where it is worse).
    pub accept_student: bool,
    /// Decisions each candidate is held for in the look-ahead.
    pub horizon: u32,
}

/// Which signs of phase lag the look-ahead teacher's gaits take.
///
/// (ω, θ) and (−ω, −θ) are mirror gaits of equal speed. With both signs the
/// labels of like states ask for either, and an actor that regresses on
/// them averages the two into slow θ ≈ 0 gaits; with one sign the two ω
/// signs still travel about 175° apart and δ_yaw steers, so every heading
/// stays reachable.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LagSigns {
    /// θ = ±lag: SPEC §4's 12 gaits (and what a config without the key meant).
    #[default]
    Both,
    /// θ = +lag only: half the gaits, no mirror pairs.
    Positive,
}

impl LagSigns {
    fn signs(self) -> &'static [f64] {
        match self {
            LagSigns::Both => &[-1.0, 1.0],
            LagSigns::Positive => &[1.0],
        }
    }
}

impl Default for LookaheadTeacher {
    /// The 12 gaits of SPEC §4: R_yaw 1.0, R_pitch 0.5, ω ±max, θ ±1 rad,
    /// δ_yaw ∈ {−0.1, 0, 0.1}.
    fn default() -> Self {
        LookaheadTeacher::with_gaits(&[TeacherGait::SPEC], LagSigns::Both)
    }
}

/// The shape of a look-ahead teacher's gait: amplitudes and phase-lag
/// magnitudes (TOML `[R_yaw, R_pitch, θ_yaw, θ_pitch]`, rad); the teacher
/// adds both ω signs, the lag signs of [`LagSigns`] and three δ_yaw.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 4]", into = "[f64; 4]")]
pub struct TeacherGait {
    /// R_yaw, rad.
    pub amplitude_yaw: f64,
    /// R_pitch, rad.
    pub amplitude_pitch: f64,
    /// |θ_yaw|, rad.
    pub lag_yaw: f64,
    /// |θ_pitch|, rad.
    pub lag_pitch: f64,
}

impl TeacherGait {
    /// SPEC §4's gait: R_yaw 1.0, R_pitch 0.5, θ 1 rad on both CPGs.
    pub const SPEC: TeacherGait = TeacherGait::equal_lags(1.0);

    /// R_yaw 1.0, R_pitch 0.5 and this lag on both CPGs, rad.
    pub const fn equal_lags(lag_rad: f64) -> TeacherGait {
        TeacherGait { amplitude_yaw: 1.0, amplitude_pitch: 0.5, lag_yaw: lag_rad, lag_pitch: lag_rad }
    }

    /// Checks that the amplitudes are in SPEC §4's [0, 1.5] and the lags in [0, π].
    pub fn validate(&self) -> Result<(), String> {
        let [ry, rp, ly, lp] = <[f64; 4]>::from(*self);
        let within = |v: f64, max: f64| v.is_finite() && (0.0..=max).contains(&v);
        if within(ry, 1.5) && within(rp, 1.5) && within(ly, std::f64::consts::PI) && within(lp, std::f64::consts::PI) {
            Ok(())
        } else {
            Err(format!("[R_yaw, R_pitch, θ_yaw, θ_pitch] needs amplitudes in [0, 1.5] and lags in [0, π] rad, got {:?}", [ry, rp, ly, lp]))
        }
    }
}

impl From<[f64; 4]> for TeacherGait {
    fn from([amplitude_yaw, amplitude_pitch, lag_yaw, lag_pitch]: [f64; 4]) -> Self {
        TeacherGait { amplitude_yaw, amplitude_pitch, lag_yaw, lag_pitch }
    }
}

impl From<TeacherGait> for [f64; 4] {
    fn from(g: TeacherGait) -> Self {
        [g.amplitude_yaw, g.amplitude_pitch, g.lag_yaw, g.lag_pitch]
    }
}

impl LookaheadTeacher {
    /// The teacher whose candidates are each of `gaits` with ω ±max, its
    /// lags times each sign of `signs`, δ_yaw ∈ {−0.1, 0, 0.1}; no tie, the
    /// student's action not tried, one decision of look-ahead.
    pub fn with_gaits(gaits: &[TeacherGait], signs: LagSigns) -> Self {
        let mut candidates = Vec::new();
        for omega in [-0.1, 0.1] {
            for &sign in signs.signs() {
                for gait in gaits {
                    for offset in [-0.1, 0.0, 0.1] {
                        let p = CpgParams {
                            amplitude_yaw: gait.amplitude_yaw,
                            amplitude_pitch: gait.amplitude_pitch,
                            omega_rad_per_tick: omega,
                            lag_yaw: sign * gait.lag_yaw,
                            lag_pitch: sign * gait.lag_pitch,
                            offset_yaw: offset,
                            offset_pitch: 0.0,
                        };
                        let a = p.to_action();
                        candidates.push(std::array::from_fn(|k| a[k] as f32));
                    }
                }
            }
        }
        LookaheadTeacher { candidates, tie_m: 0.0, accept_student: false, horizon: 1 }
    }
}

impl LookaheadTeacher {
    /// Remaining distance after each candidate, in candidate order.
    pub fn scores(&self, env: &LocalNavEnv) -> Vec<f64> {
        self.candidates.par_iter().map(|a| env.lookahead_for(a, self.horizon)).collect()
    }
}

impl Teacher<LocalNavEnv> for LookaheadTeacher {
    fn label(&self, env: &LocalNavEnv, student: &[f32]) -> Vec<f32> {
        if let Some(head) = &env.head {
            // Discrete head: the label is +1 for one gait and -1 for the rest.
            // Among the gaits within `tie_m` of the best, keep the student's
            // own choice when it is one of them, else take the best.
            assert_eq!(head.len(), self.candidates.len(), "the head scores the teacher's candidates");
            let scores = self.scores(env);
            let best = scores.iter().copied().fold(f64::INFINITY, f64::min);
            let own = slither_learn::checkpoint::argmax(student);
            let pick = if scores[own] <= best + self.tie_m {
                own
            } else {
                (0..scores.len()).min_by(|&a, &b| scores[a].total_cmp(&scores[b])).unwrap_or(0)
            };
            return (0..scores.len()).map(|k| if k == pick { 1.0 } else { -1.0 }).collect();
        }
        let (scores, own) = if self.accept_student {
            rayon::join(|| self.scores(env), || env.lookahead_for(student, self.horizon))
        } else {
            (self.scores(env), f64::INFINITY)
        };
        let best = scores.iter().copied().fold(f64::INFINITY, f64::min);
        if own <= best + self.tie_m {
            return student.to_vec();
        }
        let gap = |c: &[f32; ACTION_DIM]| -> f32 { c.iter().zip(student).map(|(a, b)| (a - b) * (a - b)).sum() };
        let pick = (0..scores.len())
            .filter(|&k| scores[k] <= best + self.tie_m)
            .min_by(|&a, &b| gap(&self.candidates[a]).total_cmp(&gap(&self.candidates[b])).then(scores[a].total_cmp(&scores[b])))
            .unwrap_or(0);
        self.candidates[pick].to_vec()
    }
}

/// Result of the local evaluation.
#[derive(Clone, Debug, Serialize)]
pub struct LocalEval {
    /// Goals.
    pub episodes: usize,
    /// Fraction reached.
    pub success_rate: f64,
    /// Median time to reach, s, over the reached goals.
    pub median_time_s: Option<f64>,
}

/// SPEC §4's local evaluation: `episodes` goals 1–4 m away in a random
/// direction, `seconds` each (60 in the SPEC), success within `reach_m`.
/// Goal k uses seed `seed + k`, so results do not depend on thread count.
pub fn local_eval(
    cfg: &LocalNavConfig,
    policy: &(dyn Fn(&[f32]) -> Vec<f32> + Sync),
    episodes: usize,
    seed: u64,
    seconds: f64,
) -> anyhow::Result<LocalEval> {
    // The nominal task: training's randomisation is not part of the test.
    let nominal = LocalNavConfig { randomize: DomainRandomization::default(), ..cfg.clone() };
    Ok(local_eval_in(&LocalNavEnv::new(nominal)?, policy, episodes, seed, seconds))
}

/// [`local_eval`] in copies of `template` (any env with the local task).
pub fn local_eval_in<E: LocalTask>(
    template: &E,
    policy: &(dyn Fn(&[f32]) -> Vec<f32> + Sync),
    episodes: usize,
    seed: u64,
    seconds: f64,
) -> LocalEval {
    let times: Vec<Option<f64>> = (0..episodes)
        .into_par_iter()
        .map(|k| {
            let mut rng = StdRng::seed_from_u64(seed.wrapping_add(k as u64));
            let (r, phi) = (rng.random_range(1.0..=4.0), rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
            let mut env = template.clone();
            evaluate(&mut env, seed.wrapping_add(k as u64), r * phi.cos(), r * phi.sin(), seconds, policy)
        })
        .collect();
    let mut reached: Vec<f64> = times.iter().flatten().copied().collect();
    reached.sort_by(f64::total_cmp);
    LocalEval {
        episodes,
        success_rate: reached.len() as f64 / episodes.max(1) as f64,
        median_time_s: (!reached.is_empty()).then(|| reached[reached.len() / 2]),
    }
}
