//! The hierarchical navigator (SPEC §6): global plan → waypoints → the local
//! policy at 0.5 Hz per waypoint → CPG → PID → physics, with waypoint
//! switching, progress monitoring, replanning, a bounded recovery sequence
//! and an outcome that says why a run failed.

use std::time::Instant;

use serde::{Deserialize, Serialize};
use slither_gait::CpgParams;
use slither_plan::{PlanConfig, PlanError, Waypoint, plan_on};
use slither_sim::Sim;

use crate::local::{Goal, LocalNavConfig, observation};
use crate::robot::Robot;
use crate::world::World;

/// Navigator settings (SPEC §6 defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NavConfig {
    /// Robot, gait, observation and decision period (as the policy was trained).
    pub local: LocalNavConfig,
    /// Global planner.
    pub plan: PlanConfig,
    /// A waypoint counts as passed within this distance, m.
    pub switch_m: f64,
    /// The goal counts as reached within this distance, m.
    pub goal_m: f64,
    /// Progress toward the waypoint needed within `stall_s`, m …
    pub stall_progress_m: f64,
    /// … else the robot replans from where it is, s.
    pub stall_s: f64,
    /// Replans in a row without passing a waypoint before the run fails as
    /// stuck (a bound per stall, not per run: a 1 km route may stall and
    /// recover many times, each time moving on).
    pub max_replans: u32,
    /// Time limit: this much plus `time_per_m_s` per metre of the plan, s.
    pub time_base_s: f64,
    /// See `time_base_s`.
    pub time_per_m_s: f64,
    /// Trajectory sample period, s.
    pub sample_s: f64,
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig {
            local: LocalNavConfig::default(),
            plan: PlanConfig::default(),
            switch_m: 0.5,
            goal_m: 0.4,
            stall_progress_m: 0.3,
            stall_s: 30.0,
            max_replans: 6,
            time_base_s: 120.0,
            time_per_m_s: 10.0,
            sample_s: 0.1,
        }
    }
}

impl NavConfig {
    /// Checks the planner and navigator fields (the local task validates
    /// itself), naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        self.plan.validate().map_err(|e| e.to_string())?;
        let positive = [
            ("switch_m", self.switch_m),
            ("goal_m", self.goal_m),
            ("stall_progress_m", self.stall_progress_m),
            ("stall_s", self.stall_s),
            ("time_base_s", self.time_base_s),
            ("sample_s", self.sample_s),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{key} must be a finite number > 0, got {v}"));
            }
        }
        if !(self.time_per_m_s.is_finite() && self.time_per_m_s >= 0.0) {
            return Err(format!("time_per_m_s must be a finite number ≥ 0, got {}", self.time_per_m_s));
        }
        Ok(())
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// The goal was reached.
    Reached,
    /// No collision-free path exists.
    Unreachable,
    /// The start or goal is in an obstacle or off the map.
    InvalidEndpoint,
    /// No progress despite every replan and recovery.
    Stuck,
    /// Out of time.
    TimeLimit,
    /// The simulation became non-finite.
    Diverged,
    /// Part of the body got on top of a wall (SPEC §5: a failure at any
    /// wall height; the run stops there).
    OverWall,
}

impl Reason {
    /// The snake_case name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Reached => "reached",
            Reason::Unreachable => "unreachable",
            Reason::InvalidEndpoint => "invalid_endpoint",
            Reason::Stuck => "stuck",
            Reason::TimeLimit => "time_limit",
            Reason::Diverged => "diverged",
            Reason::OverWall => "over_wall",
        }
    }
}

/// One trajectory sample.
#[derive(Clone, Debug, Serialize)]
pub struct Sample {
    /// Simulated time, s.
    pub t: f64,
    /// Centre of mass, m.
    pub com: [f64; 3],
    /// Head position, m.
    pub head: [f64; 3],
    /// Head yaw, pitch, roll (ZYX), rad.
    pub head_ypr: [f64; 3],
    /// Joint angles, rad.
    pub joints: Vec<f64>,
    /// The gait's joint targets (what the PID tracks), rad.
    pub targets: Vec<f64>,
    /// Index of the waypoint being driven to.
    pub waypoint: usize,
    /// Link origins (head first), m: what the replay draws.
    pub links: Vec<[f32; 3]>,
}

impl Sample {
    /// Names of [`Sample::row`]'s values (trajectory.csv's header) for a
    /// body with `joints` joints.
    pub fn columns(joints: usize) -> Vec<String> {
        let pose = ["t_s", "com_x", "com_y", "com_z", "head_x", "head_y", "head_z", "head_yaw", "head_pitch", "head_roll"];
        let q = (1..=joints).map(|j| format!("q{j}"));
        let target = (1..=joints).map(|j| format!("q{j}_target"));
        pose.iter().map(|c| c.to_string()).chain(q).chain(target).chain(["waypoint".to_string()]).collect()
    }

    /// The sample as one row of numbers, in [`Sample::columns`] order.
    pub fn row(&self) -> Vec<f64> {
        let mut row = vec![self.t];
        row.extend(self.com.iter().chain(&self.head).chain(&self.head_ypr).chain(&self.joints).chain(&self.targets));
        row.push(self.waypoint as f64);
        row
    }
}

/// The result of one navigation run (`slither navigate --json` fields and more).
#[derive(Clone, Debug, Serialize)]
pub struct NavOutcome {
    /// Whether the goal was reached.
    pub reached: bool,
    /// Why the run ended.
    pub reason: Reason,
    /// A sentence for people.
    pub detail: String,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Length of the first A* path, m.
    pub path_length_m: f64,
    /// Wall time of the first A* plan (inflation excluded), ms.
    pub plan_ms: f64,
    /// Distance the CoM travelled, m.
    pub travelled_m: f64,
    /// Waypoints of the first plan.
    pub waypoints: usize,
    /// Replans done.
    pub replans: u32,
    /// Trajectory samples with a contact sphere on top of a wall box (see
    /// `slither_sim::Sim::wall_report`); any makes the run fail `over_wall`.
    pub samples_over_walls: u32,
    /// Deepest penetration of a contact sphere into a wall over the run, m.
    pub max_wall_penetration_m: f64,
    /// Height of the walls, m (None without walls).
    pub wall_height_m: Option<f64>,
    /// Waypoints in the order they were passed (indices into the plan in force).
    #[serde(skip)]
    pub visited: Vec<(f64, f64)>,
    /// Start and goal used (after snapping), m.
    pub start: (f64, f64),
    /// See `start`.
    pub goal: (f64, f64),
    /// Every plan made (the first, then each replan): its waypoints.
    #[serde(skip)]
    pub plans: Vec<Vec<Waypoint>>,
    /// The path of the first plan, m.
    #[serde(skip)]
    pub path: Vec<(f64, f64)>,
    /// Samples every `sample_s`.
    #[serde(skip)]
    pub trajectory: Vec<Sample>,
    /// Every decision of the local policy: (simulated time it started, s;
    /// the CPG parameters it chose), for plots of what the policy did.
    #[serde(skip)]
    pub decisions: Vec<(f64, CpgParams)>,
}

impl NavOutcome {
    /// The run's summary: what `slither navigate` writes to summary.json and
    /// prints with `--json` (SPEC §7's fields, then start, goal, detail and
    /// `samples_over_walls`).
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({
            "reached": self.reached, "reason": self.reason.name(), "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s, "path_length_m": self.path_length_m, "plan_ms": self.plan_ms, "travelled_m": self.travelled_m,
            "waypoints": self.waypoints, "replans": self.replans, "start": self.start, "goal": self.goal,
            "detail": self.detail, "samples_over_walls": self.samples_over_walls,
            "max_wall_penetration_m": self.max_wall_penetration_m, "wall_height_m": self.wall_height_m,
        })
    }
}

/// Something that maps an observation to an action.
pub trait LocalPolicy: Sync {
    /// The action for one observation.
    fn act(&self, obs: &[f32]) -> Vec<f32>;
}

impl LocalPolicy for slither_learn::checkpoint::Policy {
    fn act(&self, obs: &[f32]) -> Vec<f32> {
        slither_learn::checkpoint::Policy::act(self, obs)
    }
}

fn sample(sim: &Sim, targets: &[f64], waypoint: usize) -> Sample {
    let com = sim.com();
    let s = &sim.state;
    let (roll, pitch, yaw) = s.head_rot.euler_angles();
    Sample {
        t: s.time_s,
        com: [com.x, com.y, com.z],
        head: [s.head_pos.x, s.head_pos.y, s.head_pos.z],
        head_ypr: [yaw, pitch, roll],
        joints: s.joint_pos.clone(),
        targets: targets.to_vec(),
        waypoint,
        links: sim.link_frames().iter().map(|f| [f.pos.x as f32, f.pos.y as f32, f.pos.z as f32]).collect(),
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

/// Drives from `start` to `goal` in `world` with `policy` (the planner on
/// the world's grid and cached cost map, the robot among its walls).
pub fn navigate(
    cfg: &NavConfig,
    world: &World,
    start: (f64, f64),
    goal: (f64, f64),
    policy: &dyn LocalPolicy,
) -> anyhow::Result<NavOutcome> {
    let wall_clock = Instant::now();
    let (grid, walls) = (&world.grid, world.walls.clone());
    let costs = world.costs(&cfg.plan);
    let mut outcome = NavOutcome {
        reached: false,
        reason: Reason::Unreachable,
        detail: String::new(),
        sim_time_s: 0.0,
        wall_time_s: 0.0,
        path_length_m: 0.0,
        plan_ms: 0.0,
        travelled_m: 0.0,
        waypoints: 0,
        replans: 0,
        samples_over_walls: 0,
        max_wall_penetration_m: 0.0,
        wall_height_m: walls.iter().map(|w| w.height_m).reduce(f64::max),
        visited: vec![],
        start,
        goal,
        plans: vec![],
        path: vec![],
        trajectory: vec![],
        decisions: vec![],
    };
    let planning = Instant::now();
    let first = plan_on(grid, &costs, start, goal, &cfg.plan);
    outcome.plan_ms = planning.elapsed().as_secs_f64() * 1e3;
    let first = match first {
        Ok(p) => p,
        Err(e) => {
            outcome.reason = match e {
                PlanError::Unreachable(_) => Reason::Unreachable,
                PlanError::Blocked(_) | PlanError::OutsideMap(_) => Reason::InvalidEndpoint,
                PlanError::Config(_) | PlanError::Map(_) => return Err(e.into()),
            };
            outcome.detail = e.to_string();
            outcome.wall_time_s = wall_clock.elapsed().as_secs_f64();
            return Ok(outcome);
        }
    };
    outcome.path_length_m = first.length_m;
    outcome.waypoints = first.waypoints.len();
    outcome.start = first.start;
    outcome.goal = first.goal;
    outcome.path = first.path.clone();
    let goal = first.goal;
    let mut waypoints = first.waypoints.clone();
    outcome.plans.push(waypoints.clone());

    // Lie across the first leg, centred on the start: sidewinding moves the
    // body sideways, so this way it sets off along the corridor. Where the
    // 1.8 m body does not fit across (a corridor or door narrower than it),
    // turn it toward the leg until no sphere touches a wall: a body spawned
    // inside a wall is thrown out of it by the contact springs.
    let lead = waypoints.first().map(|w| w.heading_rad).unwrap_or(0.0);
    let mut robot = Robot::new(&cfg.local.sim, &cfg.local.gait, walls)?;
    let half = 0.5 * robot.sim.model().config.robot.n_links as f64 * robot.sim.model().config.robot.link_length_m;
    let turns = [0.5, 0.375, 0.625, 0.25, 0.75, 0.125, 0.875, 0.0].map(|f| lead + f * std::f64::consts::PI);
    let mut placement = (f64::INFINITY, turns[0]);
    for heading in turns {
        robot.sim.place_lying(first.start.0 + half * heading.cos(), first.start.1 + half * heading.sin(), heading);
        let depth = robot.sim.wall_report().max_penetration_m;
        if depth < placement.0 {
            placement = (depth, heading);
        }
        if depth == 0.0 {
            break;
        }
    }
    let heading = placement.1;
    robot.sim.place_lying(first.start.0 + half * heading.cos(), first.start.1 + half * heading.sin(), heading);
    if let Err(e) = robot.settle(cfg.local.settle_s) {
        outcome.reason = Reason::Diverged;
        outcome.detail = e.to_string();
        return Ok(outcome);
    }
    let t0 = robot.sim.state.time_s;
    let time_limit = cfg.time_base_s + cfg.time_per_m_s * first.length_m;
    let mut wp = 0usize;
    let com2 = |r: &Robot| {
        let c = r.sim.com();
        (c.x, c.y)
    };
    let mut last_pos = com2(&robot);
    let mut best_d = f64::INFINITY;
    let mut best_t = t0;
    let sample_every = ((cfg.sample_s / robot.gait_tick_s()).round() as usize).max(1);
    let mut ticks = 0usize;
    let mut replans_since_waypoint = 0u32;
    outcome.trajectory.push(sample(&robot.sim, robot.gait.targets(), 0));
    loop {
        let now = robot.sim.state.time_s - t0;
        if now >= time_limit {
            outcome.reason = Reason::TimeLimit;
            outcome.detail = format!("not at the goal after {time_limit:.0} s (limit for a {:.1} m plan)", first.length_m);
            break;
        }
        let target = waypoints[wp];
        let obs = observation(&robot, &cfg.local, Goal { x: target.x, y: target.y, heading_rad: target.heading_rad });
        let action: Vec<f64> = policy.act(&obs).iter().map(|&a| a as f64).collect();
        outcome.decisions.push((robot.sim.state.time_s - t0, CpgParams::from_action(&action)));
        let frame_kind = cfg.local.frame;
        let mut trace = Vec::new();
        let mut moved = 0.0;
        let mut prev = last_pos;
        // Which waypoint the robot got close to: the current one, or a later
        // one it reached first (then the ones between are skipped).
        let mut arrived: Option<usize> = None;
        let ahead = &waypoints[wp..];
        let mut over_wall = false;
        let max_penetration = &mut outcome.max_wall_penetration_m;
        let held = robot.hold(CpgParams::from_action(&action), cfg.local.decision_s, |sim, targets| {
            ticks += 1;
            let c = sim.com();
            moved += dist(prev, (c.x, c.y));
            prev = (c.x, c.y);
            let walls = sim.wall_report();
            *max_penetration = max_penetration.max(walls.max_penetration_m);
            if ticks.is_multiple_of(sample_every) || walls.over_wall {
                trace.push(sample(sim, targets, wp));
            }
            if walls.over_wall {
                over_wall = true;
                return true;
            }
            let o = if frame_kind == crate::robot::FrameKind::Head { sim.state.head_pos } else { c };
            let last = ahead.len() - 1;
            arrived = (0..ahead.len()).rev().find(|&k| {
                let r = if k == last { cfg.goal_m } else { cfg.switch_m };
                dist((o.x, o.y), (ahead[k].x, ahead[k].y)) < r
            });
            arrived.is_some()
        });
        outcome.trajectory.extend(trace);
        outcome.travelled_m += moved;
        last_pos = prev;
        if over_wall {
            outcome.samples_over_walls += 1;
            outcome.reason = Reason::OverWall;
            let h = outcome.wall_height_m.unwrap_or(0.0);
            outcome.detail = format!("part of the body got on top of a {h:.2} m wall after {:.1} s", robot.sim.state.time_s - t0);
            break;
        }
        match held {
            Err(e) => {
                outcome.reason = Reason::Diverged;
                outcome.detail = e.to_string();
                break;
            }
            Ok(_) => {
                if let Some(k) = arrived {
                    let reached = wp + k;
                    outcome.visited.push((waypoints[reached].x, waypoints[reached].y));
                    if reached + 1 == waypoints.len() {
                        outcome.reached = true;
                        outcome.reason = Reason::Reached;
                        outcome.detail = format!("reached the goal in {:.1} s", robot.sim.state.time_s - t0);
                        break;
                    }
                    wp = reached + 1;
                    replans_since_waypoint = 0;
                    best_d = f64::INFINITY;
                    best_t = robot.sim.state.time_s;
                    continue;
                }
            }
        }
        // Progress monitoring toward the current waypoint.
        let here = com2(&robot);
        let d = dist(here, (target.x, target.y));
        if d < best_d - cfg.stall_progress_m || best_d.is_infinite() {
            best_d = d;
            best_t = robot.sim.state.time_s;
        }
        if robot.sim.state.time_s - best_t > cfg.stall_s {
            if replans_since_waypoint >= cfg.max_replans {
                outcome.reason = Reason::Stuck;
                outcome.detail = format!("no waypoint passed in {replans_since_waypoint} replans and recoveries in a row");
                break;
            }
            outcome.replans += 1;
            replans_since_waypoint += 1;
            // Recovery: back off with the opposite sidewinding direction for
            // one decision, then plan again from wherever the robot ends up.
            let escape = if replans_since_waypoint % 2 == 1 {
                CpgParams::SIDEWIND
            } else {
                CpgParams { omega_rad_per_tick: -0.1, lag_yaw: -1.0, lag_pitch: -1.0, ..CpgParams::SIDEWIND }
            };
            let mut ok = true;
            if let Err(e) = robot.hold(escape, cfg.local.decision_s, |_, _| false) {
                outcome.reason = Reason::Diverged;
                outcome.detail = e.to_string();
                ok = false;
            }
            if !ok {
                break;
            }
            let here = com2(&robot);
            match plan_on(grid, &costs, here, goal, &cfg.plan) {
                Ok(p) => {
                    waypoints = p.waypoints;
                    outcome.plans.push(waypoints.clone());
                    wp = 0;
                }
                Err(_) => {
                    // Too close to a wall to plan from: keep the old plan and
                    // let the next stall try again.
                }
            }
            best_d = f64::INFINITY;
            best_t = robot.sim.state.time_s;
        }
    }
    outcome.trajectory.push(sample(&robot.sim, robot.gait.targets(), wp));
    outcome.sim_time_s = robot.sim.state.time_s - t0;
    outcome.wall_time_s = wall_clock.elapsed().as_secs_f64();
    Ok(outcome)
}
