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
        let pose =
            ["t_s", "com_x_m", "com_y_m", "com_z_m", "head_x_m", "head_y_m", "head_z_m", "head_yaw_rad", "head_pitch_rad", "head_roll_rad"];
        let q = (1..=joints).map(|j| format!("q{j}_rad"));
        let target = (1..=joints).map(|j| format!("q{j}_target_rad"));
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
        // The struct's own serde form: every field but the bulky ones it skips.
        serde_json::to_value(self).expect("a NavOutcome serialises")
    }

    /// One line for people: reached or failed, why, times, lengths, waypoints, replans.
    pub fn text(&self) -> String {
        format!(
            "{}: {} — {:.1} s simulated ({:.1} s wall), plan {:.1} m, travelled {:.1} m, {} waypoints, {} replans",
            if self.reached { "reached" } else { "failed" },
            self.detail,
            self.sim_time_s,
            self.wall_time_s,
            self.path_length_m,
            self.travelled_m,
            self.waypoints,
            self.replans
        )
    }

    /// (time from the start, measured, target) joint angles of every
    /// sample, as the joint plots take them.
    pub fn joint_samples(&self) -> Vec<(f64, &[f64], &[f64])> {
        let t0 = self.trajectory.first().map_or(0.0, |s| s.t);
        self.trajectory.iter().map(|s| (s.t - t0, s.joints.as_slice(), s.targets.as_slice())).collect()
    }

    /// The CoM's (x, y) at every sample, m: the trace the map figures draw.
    pub fn com_xy(&self) -> Vec<(f64, f64)> {
        self.trajectory.iter().map(|s| (s.com[0], s.com[1])).collect()
    }

    /// `trajectory.csv`: a [`Sample`] per CPG tick, time to the
    /// millisecond, pose and joints to 10 µm / 10 µrad, the waypoint whole.
    pub fn trajectory_csv(&self) -> String {
        use std::fmt::Write as _;
        let joints = self.trajectory.first().map_or(0, |s| s.joints.len());
        let mut csv = Sample::columns(joints).join(",") + "\n";
        for s in &self.trajectory {
            let row = s.row();
            let _ = write!(csv, "{:.3}", row[0]);
            for v in &row[1..row.len() - 1] {
                let _ = write!(csv, ",{v:.5}");
            }
            let _ = writeln!(csv, ",{}", s.waypoint);
        }
        csv
    }

    /// `decisions.csv`: the 7 CPG parameters the policy chose, a row per decision.
    pub fn decisions_csv(&self) -> String {
        let mut csv =
            String::from("t_s,R_yaw_rad,R_pitch_rad,omega_rad_per_tick,lag_yaw_rad,lag_pitch_rad,offset_yaw_rad,offset_pitch_rad\n");
        for (t, p) in &self.decisions {
            csv += &format!("{t:.3},{}\n", p.as_array().map(|x| format!("{x:.5}")).join(","));
        }
        csv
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
///
/// In the shape of `Sim::step`: a `Run` holds what stays fixed (settings,
/// world, cost map, policy, limits), a `Drive` what changes (robot, plan,
/// progress, the outcome so far), and each decision goes through named
/// stages — decide, hold and switch, monitor, and when progress stalls,
/// recover and replan.
pub fn navigate(
    cfg: &NavConfig,
    world: &World,
    start: (f64, f64),
    goal: (f64, f64),
    policy: &dyn LocalPolicy,
) -> anyhow::Result<NavOutcome> {
    let wall_clock = Instant::now();
    let costs = world.costs(&cfg.plan);
    let mut outcome = NavOutcome::new(start, goal, world.walls.iter().map(|w| w.height_m).reduce(f64::max));
    let planning = Instant::now();
    let first = plan_on(&world.grid, &costs, start, goal, &cfg.plan);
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
    outcome.plans.push(first.waypoints.clone());
    let mut robot = Robot::new(&cfg.local.sim, &cfg.local.gait, world.walls.clone())?;
    if let Err(e) = spawn(&mut robot, cfg, first.start, first.waypoints.first().map_or(0.0, |w| w.heading_rad)) {
        outcome.reason = Reason::Diverged;
        outcome.detail = e.to_string();
        return Ok(outcome);
    }
    let run = Run {
        cfg,
        world,
        costs,
        policy,
        goal: first.goal,
        t0: robot.sim.state.time_s,
        time_limit_s: cfg.time_base_s + cfg.time_per_m_s * first.length_m,
        plan_length_m: first.length_m,
        sample_every: ((cfg.sample_s / robot.gait_tick_s()).round() as usize).max(1),
    };
    let mut drive = Drive::new(robot, first.waypoints, outcome);
    drive.outcome.trajectory.push(sample(&drive.robot.sim, drive.robot.gait.targets(), 0));
    while drive.step(&run) {}
    let mut outcome = drive.outcome;
    outcome.trajectory.push(sample(&drive.robot.sim, drive.robot.gait.targets(), drive.wp));
    outcome.sim_time_s = drive.robot.sim.state.time_s - run.t0;
    outcome.wall_time_s = wall_clock.elapsed().as_secs_f64();
    Ok(outcome)
}

impl NavOutcome {
    /// A run that has not started: `unreachable` until the planner says otherwise.
    fn new(start: (f64, f64), goal: (f64, f64), wall_height_m: Option<f64>) -> NavOutcome {
        NavOutcome {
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
            wall_height_m,
            visited: vec![],
            start,
            goal,
            plans: vec![],
            path: vec![],
            trajectory: vec![],
            decisions: vec![],
        }
    }
}

/// Lays the robot across the first leg (heading `lead`), centred on
/// `start`, and lets it settle: sidewinding moves the body sideways, so
/// this way it sets off along the corridor. Where the 1.8 m body does not
/// fit across (a corridor or door narrower than it), it is turned toward
/// the leg until no sphere touches a wall: a body spawned inside a wall is
/// thrown out of it by the contact springs.
fn spawn(robot: &mut Robot, cfg: &NavConfig, start: (f64, f64), lead: f64) -> Result<(), slither_sim::SimError> {
    let model = &robot.sim.model().config.robot;
    let half = 0.5 * model.n_links as f64 * model.link_length_m;
    let turns = [0.5, 0.375, 0.625, 0.25, 0.75, 0.125, 0.875, 0.0].map(|f| lead + f * std::f64::consts::PI);
    let mut placement = (f64::INFINITY, turns[0]);
    for heading in turns {
        robot.sim.place_lying(start.0 + half * heading.cos(), start.1 + half * heading.sin(), heading);
        let depth = robot.sim.wall_report().max_penetration_m;
        if depth < placement.0 {
            placement = (depth, heading);
        }
        if depth == 0.0 {
            break;
        }
    }
    let heading = placement.1;
    robot.sim.place_lying(start.0 + half * heading.cos(), start.1 + half * heading.sin(), heading);
    robot.settle(cfg.local.settle_s)
}

/// What a navigation run keeps fixed.
struct Run<'a> {
    cfg: &'a NavConfig,
    world: &'a World,
    costs: std::sync::Arc<slither_plan::CostMap>,
    policy: &'a dyn LocalPolicy,
    /// The goal after snapping to the grid, m.
    goal: (f64, f64),
    /// Simulated time when the robot had settled, s.
    t0: f64,
    time_limit_s: f64,
    plan_length_m: f64,
    /// Trajectory samples every this many CPG ticks.
    sample_every: usize,
}

/// What a navigation run changes as it goes.
struct Drive {
    robot: Robot,
    waypoints: Vec<Waypoint>,
    /// The waypoint being driven to.
    wp: usize,
    /// CoM at the end of the last decision, m.
    last_pos: (f64, f64),
    /// Closest approach to the current waypoint and when, for stall detection.
    best_d: f64,
    best_t: f64,
    ticks: usize,
    replans_since_waypoint: u32,
    outcome: NavOutcome,
}

/// How holding one decision ended.
enum Held {
    /// Waypoint `wp + k` (or a later one) came within reach.
    Arrived(usize),
    /// The decision period ran out.
    Elapsed,
    /// Part of the body got on top of a wall.
    OverWall,
    /// The simulation diverged.
    Diverged(slither_sim::SimError),
}

impl Drive {
    fn new(robot: Robot, waypoints: Vec<Waypoint>, outcome: NavOutcome) -> Drive {
        let c = robot.sim.com();
        Drive {
            robot,
            waypoints,
            wp: 0,
            last_pos: (c.x, c.y),
            best_d: f64::INFINITY,
            best_t: 0.0,
            ticks: 0,
            replans_since_waypoint: 0,
            outcome,
        }
    }

    /// One decision through every stage; false once the run is over.
    fn step(&mut self, run: &Run) -> bool {
        let now = self.robot.sim.state.time_s - run.t0;
        if now >= run.time_limit_s {
            return self.fail(
                Reason::TimeLimit,
                format!("not at the goal after {:.0} s (limit for a {:.1} m plan)", run.time_limit_s, run.plan_length_m),
            );
        }
        let action = self.decide(run);
        match self.hold_and_switch(run, action) {
            Held::OverWall => {
                self.outcome.samples_over_walls += 1;
                let h = self.outcome.wall_height_m.unwrap_or(0.0);
                let t = self.robot.sim.state.time_s - run.t0;
                self.fail(Reason::OverWall, format!("part of the body got on top of a {h:.2} m wall after {t:.1} s"))
            }
            Held::Diverged(e) => self.fail(Reason::Diverged, e.to_string()),
            Held::Arrived(reached) => self.pass(run, reached),
            Held::Elapsed => self.monitor(run),
        }
    }

    /// Ends the run with `reason`.
    fn fail(&mut self, reason: Reason, detail: String) -> bool {
        self.outcome.reason = reason;
        self.outcome.detail = detail;
        false
    }

    /// Decide: the policy's action for the current waypoint.
    fn decide(&mut self, run: &Run) -> CpgParams {
        let target = self.waypoints[self.wp];
        let obs = observation(&self.robot, &run.cfg.local, Goal { x: target.x, y: target.y, heading_rad: target.heading_rad });
        let action: Vec<f64> = run.policy.act(&obs).iter().map(|&a| a as f64).collect();
        let params = CpgParams::from_action(&action);
        self.outcome.decisions.push((self.robot.sim.state.time_s - run.t0, params));
        params
    }

    /// Hold and switch: the gait held for one decision period, sampled,
    /// watched for walls, and cut short when a waypoint comes within reach
    /// (the current one or a later one: those between are skipped).
    fn hold_and_switch(&mut self, run: &Run, params: CpgParams) -> Held {
        let cfg = run.cfg;
        let frame_kind = cfg.local.frame;
        let (wp, sample_every) = (self.wp, run.sample_every);
        let ahead = &self.waypoints[wp..];
        let last = ahead.len() - 1;
        let mut trace = Vec::new();
        let mut moved = 0.0;
        let mut prev = self.last_pos;
        let mut arrived: Option<usize> = None;
        let mut over_wall = false;
        let ticks = &mut self.ticks;
        let max_penetration = &mut self.outcome.max_wall_penetration_m;
        let held = self.robot.hold(params, cfg.local.decision_s, |sim, targets| {
            *ticks += 1;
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
            arrived = (0..ahead.len()).rev().find(|&k| {
                let r = if k == last { cfg.goal_m } else { cfg.switch_m };
                dist((o.x, o.y), (ahead[k].x, ahead[k].y)) < r
            });
            arrived.is_some()
        });
        self.outcome.trajectory.extend(trace);
        self.outcome.travelled_m += moved;
        self.last_pos = prev;
        match (over_wall, held, arrived) {
            (true, _, _) => Held::OverWall,
            (false, Err(e), _) => Held::Diverged(e),
            (false, Ok(_), Some(k)) => Held::Arrived(wp + k),
            (false, Ok(_), None) => Held::Elapsed,
        }
    }

    /// A waypoint passed: on to the next, or done at the goal.
    fn pass(&mut self, run: &Run, reached: usize) -> bool {
        self.outcome.visited.push((self.waypoints[reached].x, self.waypoints[reached].y));
        if reached + 1 == self.waypoints.len() {
            self.outcome.reached = true;
            self.outcome.reason = Reason::Reached;
            self.outcome.detail = format!("reached the goal in {:.1} s", self.robot.sim.state.time_s - run.t0);
            return false;
        }
        self.wp = reached + 1;
        self.replans_since_waypoint = 0;
        self.best_d = f64::INFINITY;
        self.best_t = self.robot.sim.state.time_s;
        true
    }

    /// Monitor: progress toward the current waypoint; a stall of `stall_s`
    /// without `stall_progress_m` of progress recovers and replans, and
    /// `max_replans` of those in a row without passing a waypoint is stuck.
    fn monitor(&mut self, run: &Run) -> bool {
        let cfg = run.cfg;
        let target = self.waypoints[self.wp];
        let c = self.robot.sim.com();
        let d = dist((c.x, c.y), (target.x, target.y));
        if d < self.best_d - cfg.stall_progress_m || self.best_d.is_infinite() {
            self.best_d = d;
            self.best_t = self.robot.sim.state.time_s;
        }
        if self.robot.sim.state.time_s - self.best_t <= cfg.stall_s {
            return true;
        }
        if self.replans_since_waypoint >= cfg.max_replans {
            let n = self.replans_since_waypoint;
            return self.fail(Reason::Stuck, format!("no waypoint passed in {n} replans and recoveries in a row"));
        }
        self.outcome.replans += 1;
        self.replans_since_waypoint += 1;
        if let Err(e) = self.recover(run) {
            return self.fail(Reason::Diverged, e.to_string());
        }
        self.replan(run);
        true
    }

    /// Recover: back off with a sidewinding direction for one decision,
    /// alternating between the two mirror gaits on successive stalls.
    fn recover(&mut self, run: &Run) -> Result<bool, slither_sim::SimError> {
        let escape = if self.replans_since_waypoint % 2 == 1 {
            CpgParams::SIDEWIND
        } else {
            CpgParams { omega_rad_per_tick: -0.1, lag_yaw: -1.0, lag_pitch: -1.0, ..CpgParams::SIDEWIND }
        };
        self.robot.hold(escape, run.cfg.local.decision_s, |_, _| false)
    }

    /// Replan from wherever the robot is; too close to a wall to plan from,
    /// it keeps the old plan and lets the next stall try again.
    fn replan(&mut self, run: &Run) {
        let c = self.robot.sim.com();
        if let Ok(p) = plan_on(&run.world.grid, &run.costs, (c.x, c.y), run.goal, &run.cfg.plan) {
            self.waypoints = p.waypoints;
            self.outcome.plans.push(self.waypoints.clone());
            self.wp = 0;
        }
        self.best_d = f64::INFINITY;
        self.best_t = self.robot.sim.state.time_s;
    }
}
