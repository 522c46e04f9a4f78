//! The hierarchical navigator (SPEC §6): global plan → waypoints → the local
//! policy at its decision rate per waypoint → CPG → PID → physics, with waypoint
//! switching, progress monitoring, replanning, a bounded recovery sequence
//! and an outcome that says why a run failed.

use std::time::Instant;

use serde::{Deserialize, Serialize};
use slither_gait::CpgParams;
use slither_plan::{MapConfig, PlanConfig, PlanError, Waypoint, plan_on};
use slither_sim::{RangeSensorConfig, Sim};

use slither_task::{Goal, LocalNavConfig, NoObserver, Robot, TickObserver, observation};

use crate::knowledge::Knowledge;
use crate::outcome::{NavOutcome, Reason, Replan, ReplanCause};
use crate::recording::{RunObserver, Unobserved};
use crate::sensing::{Sensing, path_ahead};
use crate::trajectory::Trace;
use crate::world::World;

/// Newly occupied cells this close to the robot do not make it replan: it
/// is steering through its own surroundings already, m.
const BLOCKED_AHEAD_FROM_M: f64 = 1.0;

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
    /// What the robot knows of the world before it moves (SPEC §9), set by
    /// `--knowledge` or `[world] knowledge` in a params file.
    #[serde(skip)]
    pub knowledge: Knowledge,
    /// The range sensor on the head (SPEC §9), used unless knowledge is
    /// `full`; its seed is the run's.
    pub sensor: RangeSensorConfig,
    /// The map built from its scans (SPEC §9).
    pub map: MapConfig,
    /// What the local policy steers for: the A* plan's waypoints (the
    /// paper's hierarchy), or the final goal alone (a baseline that
    /// measures what the global planner adds). Left out of written
    /// configs when it is the default, so provenance reads as it did.
    #[serde(skip_serializing_if = "Guidance::is_waypoints")]
    pub guidance: Guidance,
}

impl Guidance {
    fn is_waypoints(&self) -> bool {
        *self == Guidance::Waypoints
    }
}

/// What the local policy is given to steer for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Guidance {
    /// The A* plan's waypoints, one after another (SPEC §6).
    #[default]
    Waypoints,
    /// Only the final goal, straight from wherever the robot is: no plan
    /// steers it (one is still made, on the true map, for the time limit
    /// and the time per metre). Needs full knowledge.
    GoalOnly,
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
            knowledge: Knowledge::Full,
            sensor: RangeSensorConfig::default(),
            map: MapConfig::default(),
            guidance: Guidance::Waypoints,
        }
    }
}

impl NavConfig {
    /// Whether the guidance works with the knowledge: goal-only steering
    /// builds and reads no map, so it needs the true one.
    pub fn check_guidance(&self) -> Result<(), String> {
        if self.guidance == Guidance::GoalOnly && self.knowledge != Knowledge::Full {
            return Err(format!("guidance = \"goal_only\" needs knowledge full (no map is built or read), got {}", self.knowledge));
        }
        Ok(())
    }

    /// Seeds what a run draws from its seed: the terrain, the sensor's
    /// noise and a stale map's errors.
    pub fn seed_run(&mut self, seed: u64) {
        self.local.sim.terrain_seed = seed;
        self.sensor.seed = seed;
    }

    /// Checks the planner and navigator fields (the local task validates
    /// itself), naming the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        self.plan.validate().map_err(|e| e.to_string())?;
        self.map.validate().map_err(|e| e.to_string())?;
        self.sensor.validate().map_err(|e| e.to_string())?;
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
) -> crate::Result<NavOutcome> {
    navigate_observed(cfg, world, start, goal, policy, &mut Unobserved)
}

/// [`navigate`], telling `observer` about the run as it goes (a
/// recording: [`crate::recording::Ros2Recorder`]).
pub fn navigate_observed(
    cfg: &NavConfig,
    world: &World,
    start: (f64, f64),
    goal: (f64, f64),
    policy: &dyn LocalPolicy,
    observer: &mut dyn RunObserver,
) -> crate::Result<NavOutcome> {
    let wall_clock = Instant::now();
    cfg.check_guidance().map_err(crate::NavError::Input)?;
    let costs = world.costs(&cfg.plan);
    // The walls' height, not the rocks' (SPEC §10's clutter is 1 m tall at any wall height).
    let wall_height_m = world.walls.iter().filter(|w| w.shape == slither_sim::WallShape::Box).map(|w| w.height_m).reduce(f64::max);
    let mut outcome = NavOutcome::new(start, goal, wall_height_m);
    outcome.summary.knowledge = cfg.knowledge.to_string();
    // The plan on the true map: the robot's own under full knowledge, and
    // under any knowledge what the time limit and time per metre are
    // measured against, so every mode is held to the same bar.
    let planning = Instant::now();
    let truth = plan_on(&world.grid, &costs, start, goal, &cfg.plan);
    outcome.summary.plan_ms = planning.elapsed().as_secs_f64() * 1e3;
    let truth = match truth {
        Ok(p) => p,
        Err(e) => return planning_failed(outcome, e, wall_clock),
    };
    let mut sensing = Sensing::new(cfg, world, truth.start, truth.goal)?;
    let first = match &mut sensing {
        None if cfg.guidance == Guidance::GoalOnly => goal_only(truth.start, truth.goal),
        None => truth.clone(),
        Some(s) => {
            let planning = Instant::now();
            let known = s.plan(truth.start, truth.goal);
            outcome.summary.plan_ms = planning.elapsed().as_secs_f64() * 1e3;
            match known {
                Ok(p) => p,
                Err(e) => return planning_failed(outcome, e, wall_clock),
            }
        }
    };
    outcome.summary.path_length_m = truth.length_m;
    outcome.summary.waypoints = first.waypoints.len();
    outcome.summary.start = first.start;
    outcome.summary.goal = first.goal;
    outcome.record.path = first.path.clone();
    outcome.record.plans.push(first.waypoints.clone());
    let mut robot = Robot::new(&cfg.local.sim, &cfg.local.gait, world.walls.clone())?;
    // The run's seed, through the terrain's (SPEC §10's errors, if any).
    robot.set_realism(&cfg.local.realism, cfg.local.sim.terrain_seed, cfg.local.frame);
    if let Err(e) = spawn(&mut robot, cfg, first.start, first.waypoints.first().map_or(0.0, |w| w.heading_rad)) {
        outcome.summary.reason = Reason::Diverged;
        outcome.summary.detail = e.to_string();
        return Ok(outcome);
    }
    let run = Run {
        cfg,
        world,
        costs,
        policy,
        goal: first.goal,
        t0: robot.sim.state.time_s,
        time_limit_s: cfg.time_base_s + cfg.time_per_m_s * truth.length_m,
        plan_length_m: truth.length_m,
        sample_every: ((cfg.sample_s / robot.gait_tick_s()).round() as usize).max(1),
    };
    let settled_s = robot.sim.state.time_s;
    match &mut sensing {
        None => observer.map(settled_s, &world.grid),
        Some(s) => s.show_map(settled_s, observer),
    }
    observer.plan(settled_s, &first.path);
    if let Some(w) = first.waypoints.first() {
        observer.waypoint(settled_s, w);
    }
    let mut drive = Drive::new(robot, first.waypoints, first.path, sensing.take(), outcome, observer);
    drive.sample();
    while drive.step(&run) {}
    drive.sample();
    if let Some(s) = drive.sensing.as_mut() {
        s.show_final_map(drive.robot.sim.state.time_s, &mut *drive.observer);
    }
    let mut outcome = drive.outcome;
    outcome.summary.sim_time_s = drive.robot.sim.state.time_s - run.t0;
    drive.trace.finish(&mut outcome.record);
    if let Some(s) = drive.sensing {
        let accuracy = s.map.accuracy(&world.grid);
        outcome.summary.map_cells_observed = Some(accuracy.cells_observed);
        outcome.summary.map_accuracy = Some(accuracy.accuracy);
        outcome.record.known_map = Some(s.map.grid().clone());
        outcome.record.known = Some(s.into_record());
    }
    outcome.summary.tally_replans(&outcome.record.replans);
    let smoothed_m = outcome.record.smoothed_com_path_m(run.cfg.local.gait.cpg.dt_s);
    outcome.summary.path_efficiency = (smoothed_m > 0.0).then(|| outcome.summary.path_length_m / smoothed_m);
    outcome.summary.wall_time_s = wall_clock.elapsed().as_secs_f64();
    Ok(outcome)
}

/// The "plan" of [`Guidance::GoalOnly`]: one waypoint, the goal, facing
/// away from `from`.
fn goal_only(from: (f64, f64), goal: (f64, f64)) -> slither_plan::Plan {
    let heading_rad = (goal.1 - from.1).atan2(goal.0 - from.0);
    slither_plan::Plan {
        start: from,
        goal,
        path: vec![from, goal],
        length_m: dist(from, goal),
        waypoints: vec![Waypoint { x: goal.0, y: goal.1, heading_rad }],
    }
}

/// The outcome of a run whose first plan failed: unreachable, or an
/// endpoint in or off the map; a bad config is an error.
fn planning_failed(mut outcome: NavOutcome, e: PlanError, wall_clock: Instant) -> crate::Result<NavOutcome> {
    outcome.summary.reason = match e {
        PlanError::Unreachable(_) => Reason::Unreachable,
        PlanError::Blocked(_) | PlanError::OutsideMap(_) => Reason::InvalidEndpoint,
        PlanError::Config(_) | PlanError::Map(_) => return Err(e.into()),
    };
    outcome.summary.detail = e.to_string();
    outcome.summary.wall_time_s = wall_clock.elapsed().as_secs_f64();
    Ok(outcome)
}

/// Lays the robot across the first leg (heading `lead`), centred on
/// `start`, and lets it settle: sidewinding moves the body sideways, so
/// this way it sets off along the corridor. Where the 1.8 m body does not
/// fit across (a corridor or door narrower than it), it is turned toward
/// the leg until no sphere touches a wall: a body spawned inside a wall is
/// thrown out of it by the contact springs.
fn spawn(robot: &mut Robot, cfg: &NavConfig, start: (f64, f64), lead: f64) -> Result<(), slither_sim::SimError> {
    let turns = [0.5, 0.375, 0.625, 0.25, 0.75, 0.125, 0.875, 0.0].map(|f| lead + f * std::f64::consts::PI);
    let mut placement = (f64::INFINITY, turns[0]);
    for heading in turns {
        robot.lay_centred(start.0, start.1, heading);
        let depth = robot.sim.wall_report().max_penetration_m;
        if depth < placement.0 {
            placement = (depth, heading);
        }
        if depth == 0.0 {
            break;
        }
    }
    robot.lay_centred(start.0, start.1, placement.1);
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
struct Drive<'o> {
    robot: Robot,
    waypoints: Vec<Waypoint>,
    /// The current plan's path, m.
    path: Vec<(f64, f64)>,
    /// The sensor and the map it builds (None under full knowledge).
    sensing: Option<Sensing>,
    /// The waypoint being driven to.
    wp: usize,
    /// CoM at the end of the last decision, m.
    last_pos: (f64, f64),
    /// Closest approach to the current waypoint and when, for stall detection.
    best_d: f64,
    best_t: f64,
    ticks: usize,
    replans_since_waypoint: u32,
    /// The samples kept so far.
    trace: Trace,
    outcome: NavOutcome,
    observer: &'o mut dyn RunObserver,
}

/// What watches one decision's hold, tick by tick: the CoM's path, walls,
/// trajectory samples, and whether a waypoint ahead came within reach.
struct Watch<'a> {
    cfg: &'a NavConfig,
    /// The waypoints from the current one on.
    ahead: &'a [Waypoint],
    /// Index of the current waypoint.
    wp: usize,
    sample_every: usize,
    /// CPG ticks since the run started.
    ticks: &'a mut usize,
    /// CoM at the last tick, m.
    prev: (f64, f64),
    moved_m: f64,
    max_penetration_m: f64,
    trace: &'a mut Trace,
    /// Offset into `ahead` of the farthest waypoint within reach.
    arrived: Option<usize>,
    over_wall: bool,
    /// The sensor and map, scanning as the robot goes.
    sensing: Option<&'a mut Sensing>,
    /// The current plan's path, m.
    path: &'a [(f64, f64)],
    /// A scan found the plan ahead blocked.
    blocked: bool,
    observer: &'a mut dyn RunObserver,
}

impl TickObserver for Watch<'_> {
    fn after_tick(&mut self, sim: &Sim, targets: &[f64]) -> bool {
        *self.ticks += 1;
        let c = sim.com();
        self.moved_m += dist(self.prev, (c.x, c.y));
        self.prev = (c.x, c.y);
        let walls = sim.wall_report();
        self.max_penetration_m = self.max_penetration_m.max(walls.max_penetration_m);
        if self.ticks.is_multiple_of(self.sample_every) || walls.over_wall {
            self.trace.take(sim, targets, self.wp, &mut *self.observer);
        }
        if walls.over_wall {
            self.over_wall = true;
            return true;
        }
        let o = self.cfg.local.frame.origin_in(sim);
        let last = self.ahead.len() - 1;
        self.arrived = (0..self.ahead.len()).rev().find(|&k| {
            let r = if k == last { self.cfg.goal_m } else { self.cfg.switch_m };
            dist((o.x, o.y), (self.ahead[k].x, self.ahead[k].y)) < r
        });
        if self.arrived.is_some() {
            return true;
        }
        if let Some(s) = self.sensing.as_deref_mut()
            && s.poll(sim, self.observer).is_some_and(|u| u.newly_blocked > 0)
        {
            let c = sim.com();
            self.blocked = !s.map.path_clear(path_ahead(self.path, (c.x, c.y), BLOCKED_AHEAD_FROM_M));
        }
        self.blocked
    }
}

/// Scans on, and nothing else, while a recovery manoeuvre is held.
struct ScanOnly<'a>(&'a mut Sensing, &'a mut dyn RunObserver);

impl TickObserver for ScanOnly<'_> {
    fn after_tick(&mut self, sim: &Sim, _targets: &[f64]) -> bool {
        self.0.poll(sim, self.1);
        false
    }
}

/// How holding one decision ended.
enum Held {
    /// Waypoint `wp + k` (or a later one) came within reach.
    Arrived(usize),
    /// The decision period ran out.
    Elapsed,
    /// A scan found the plan ahead blocked.
    Blocked,
    /// Part of the body got on top of a wall.
    OverWall,
    /// The simulation diverged.
    Diverged(slither_sim::SimError),
}

impl<'o> Drive<'o> {
    fn new(
        robot: Robot,
        waypoints: Vec<Waypoint>,
        path: Vec<(f64, f64)>,
        sensing: Option<Sensing>,
        outcome: NavOutcome,
        observer: &'o mut dyn RunObserver,
    ) -> Drive<'o> {
        let c = robot.sim.com();
        Drive {
            robot,
            waypoints,
            path,
            sensing,
            wp: 0,
            last_pos: (c.x, c.y),
            best_d: f64::INFINITY,
            best_t: 0.0,
            ticks: 0,
            replans_since_waypoint: 0,
            trace: Trace::new(),
            outcome,
            observer,
        }
    }

    /// A trajectory sample now, outside a hold (the first and the last).
    fn sample(&mut self) {
        self.trace.take(&self.robot.sim, self.robot.gait.targets(), self.wp, &mut *self.observer);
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
                self.outcome.summary.samples_over_walls += 1;
                let h = self.outcome.summary.wall_height_m.unwrap_or(0.0);
                let t = self.robot.sim.state.time_s - run.t0;
                self.fail(Reason::OverWall, format!("part of the body got on top of a {h:.2} m wall after {t:.1} s"))
            }
            Held::Diverged(e) => self.fail(Reason::Diverged, e.to_string()),
            Held::Arrived(reached) => self.pass(run, reached),
            Held::Blocked => {
                self.replan(run, ReplanCause::Blocked);
                true
            }
            Held::Elapsed => self.monitor(run),
        }
    }

    /// Ends the run with `reason`.
    fn fail(&mut self, reason: Reason, detail: String) -> bool {
        self.outcome.summary.reason = reason;
        self.outcome.summary.detail = detail;
        false
    }

    /// Decide: the policy's action for the current waypoint.
    fn decide(&mut self, run: &Run) -> CpgParams {
        let target = self.waypoints[self.wp];
        let obs = observation(&self.robot, &run.cfg.local, Goal { x: target.x, y: target.y, heading_rad: target.heading_rad });
        let action: Vec<f64> = slither_gait::sanitize_action(&run.policy.act(&obs)).iter().map(|&a| a as f64).collect();
        let params = CpgParams::from_action(&action);
        let now = self.robot.sim.state.time_s;
        self.outcome.record.decisions.push((now - run.t0, params));
        if let Some(s) = self.sensing.as_mut() {
            s.show_map(now, self.observer);
        }
        self.observer.decision(now, &params);
        params
    }

    /// Hold and switch: the gait held for one decision period, sampled,
    /// watched for walls, and cut short when a waypoint comes within reach
    /// (the current one or a later one: those between are skipped).
    fn hold_and_switch(&mut self, run: &Run, params: CpgParams) -> Held {
        let mut watch = Watch {
            cfg: run.cfg,
            ahead: &self.waypoints[self.wp..],
            wp: self.wp,
            sample_every: run.sample_every,
            ticks: &mut self.ticks,
            prev: self.last_pos,
            moved_m: 0.0,
            max_penetration_m: self.outcome.summary.max_wall_penetration_m,
            trace: &mut self.trace,
            arrived: None,
            over_wall: false,
            sensing: self.sensing.as_mut(),
            path: &self.path,
            blocked: false,
            observer: &mut *self.observer,
        };
        let held = self.robot.hold(params, run.cfg.local.decision_s, &mut watch);
        let Watch { prev, moved_m, max_penetration_m, arrived, over_wall, blocked, .. } = watch;
        self.outcome.summary.travelled_m += moved_m;
        self.outcome.summary.max_wall_penetration_m = max_penetration_m;
        self.last_pos = prev;
        match (over_wall, held, arrived) {
            (true, _, _) => Held::OverWall,
            (false, Err(e), _) => Held::Diverged(e),
            (false, Ok(_), Some(k)) => Held::Arrived(self.wp + k),
            (false, Ok(_), None) if blocked => Held::Blocked,
            (false, Ok(_), None) => Held::Elapsed,
        }
    }

    /// A waypoint passed: on to the next, or done at the goal.
    fn pass(&mut self, run: &Run, reached: usize) -> bool {
        if reached + 1 == self.waypoints.len() {
            self.outcome.summary.reached = true;
            self.outcome.summary.reason = Reason::Reached;
            self.outcome.summary.detail = format!("reached the goal in {:.1} s", self.robot.sim.state.time_s - run.t0);
            return false;
        }
        self.wp = reached + 1;
        self.observer.waypoint(self.robot.sim.state.time_s, &self.waypoints[self.wp]);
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
        let cause = if self.replans_since_waypoint == 0 { ReplanCause::Stuck } else { ReplanCause::Recovery };
        self.replans_since_waypoint += 1;
        if let Err(e) = self.recover(run) {
            return self.fail(Reason::Diverged, e.to_string());
        }
        self.replan(run, cause);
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
        match self.sensing.as_mut() {
            Some(s) => self.robot.hold(escape, run.cfg.local.decision_s, &mut ScanOnly(s, &mut *self.observer)),
            None => self.robot.hold(escape, run.cfg.local.decision_s, &mut NoObserver),
        }
    }

    /// Replan from wherever the robot is, on the map as known
    /// ([`Sensing::plan`]) or the true one; when no plan
    /// is found (too close to a wall to plan from), it keeps the old plan
    /// and lets the next stall try again. Each replan is recorded with its
    /// cause and the search's wall time.
    fn replan(&mut self, run: &Run, cause: ReplanCause) {
        let c = self.robot.sim.com();
        let from = (c.x, c.y);
        let searching = Instant::now();
        let found = match &mut self.sensing {
            None if run.cfg.guidance == Guidance::GoalOnly => Ok(goal_only(from, run.goal)),
            None => plan_on(&run.world.grid, &run.costs, from, run.goal, &run.cfg.plan),
            Some(s) => s.plan(from, run.goal),
        };
        self.outcome.record.replans.push(Replan {
            t_s: self.robot.sim.state.time_s - run.t0,
            cause,
            latency_ms: searching.elapsed().as_secs_f64() * 1e3,
            found: found.is_ok(),
        });
        self.outcome.summary.replans += 1;
        if let Ok(p) = found {
            self.waypoints = p.waypoints;
            self.path = p.path;
            self.outcome.record.plans.push(self.waypoints.clone());
            self.wp = 0;
            let now = self.robot.sim.state.time_s;
            self.observer.plan(now, &self.path);
            self.observer.waypoint(now, &self.waypoints[0]);
        }
        self.best_d = f64::INFINITY;
        self.best_t = self.robot.sim.state.time_s;
    }
}
