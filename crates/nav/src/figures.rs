//! The runs behind `slither figures`: the paper's figure groups remade
//! with a policy — random layouts with their plans, sidewinding along a
//! straight corridor, and a corner turn with the primitive motions the
//! policy composed it from. Plain data out; `viz` draws it.

use serde::Serialize;
use slither_gait::CpgParams;
use slither_plan::{Waypoint, plan_on};

use crate::navigator::{LocalPolicy, NavConfig, navigate};
use crate::outcome::NavOutcome;
use crate::world::World;

/// One random maze with its plan (the layouts figure).
#[derive(Clone, Debug, Serialize)]
pub struct Layout {
    /// The maze's occupancy grid (what the figure draws; not in the JSON).
    #[serde(skip)]
    pub grid: slither_plan::OccupancyGrid,
    /// Cells per side.
    pub side: usize,
    /// Maze seed.
    pub seed: u64,
    /// Start and goal (opposite corner cells), m.
    pub start: (f64, f64),
    /// Goal, m.
    pub goal: (f64, f64),
    /// A* path length, m.
    pub path_length_m: f64,
    /// The A* path, m.
    pub path: Vec<(f64, f64)>,
    /// The waypoints handed to the local policy.
    pub waypoints: Vec<Waypoint>,
}

/// One of the primitive motions a run is composed of: a decision of the
/// policy, held for one decision period (or until a waypoint was passed).
#[derive(Clone, Debug, Serialize)]
pub struct Primitive {
    /// When the decision was taken, s from the start of the run.
    pub t_s: f64,
    /// For how long it was held, s.
    pub held_s: f64,
    /// The 7 CPG parameters it set.
    pub params: CpgParams,
}

/// A run of the navigator with a policy, and the part of it a figure shows.
#[derive(Clone, Debug)]
pub struct FigureRun {
    /// Where it ran.
    pub world: World,
    /// What the world is ("5×1 maze, seed 0").
    pub label: String,
    /// The navigator's outcome (trajectory sampled every CPG tick).
    pub outcome: NavOutcome,
    /// The time window the joint figures show, s from the start.
    pub window_s: (f64, f64),
    /// Mean CoM speed over the run, m/s (path of the CoM / time).
    pub mean_speed_mps: f64,
    /// The decisions taken inside `window_s`.
    pub primitives: Vec<Primitive>,
}

impl FigureRun {
    /// The numbers behind its figures (figures.json): the world, the run's
    /// summary, the window, speed, primitives, decisions, the CoM every 0.1 s.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "world": self.label, "summary": self.outcome.summary_json(), "window_s": self.window_s,
            "mean_speed_mps": self.mean_speed_mps, "primitives": self.primitives,
            "decisions": self.outcome.record.decisions,
            // The figures draw every CPG tick (0.02 s).
            "com": self.outcome.record.com_xy.iter().step_by(5).collect::<Vec<_>>(),
        })
    }
}

/// The corner-turn run: a [`FigureRun`] through the corner cell of a 2×2
/// maze, with that cell.
#[derive(Clone, Debug)]
pub struct TurnRun {
    /// The run; `window_s` is when the CoM was inside the corner cell.
    pub run: FigureRun,
    /// The corner cell's square, [(x_min, y_min), (x_max, y_max)], m.
    pub corner: [(f64, f64); 2],
    /// Heading of travel into and out of the corner, degrees (start →
    /// corner centre, corner centre → goal).
    pub headings_deg: (f64, f64),
}

/// Six random mazes from 4×4 to 20×20 (sides 4, 6, 8, 12, 16, 20), each
/// planned corner to corner.
pub fn layouts(cfg: &NavConfig, wall_height_m: f64, seed: u64) -> crate::Result<Vec<Layout>> {
    [4usize, 6, 8, 12, 16, 20]
        .iter()
        .enumerate()
        .map(|(k, &side)| {
            let seed = seed + k as u64;
            let world = World::maze(side, side, seed, wall_height_m);
            let ends = world.endpoints(seed, &cfg.plan, None, None, true)?;
            let plan = plan_on(&world.grid, &world.costs(&cfg.plan), ends.start, ends.goal, &cfg.plan)?;
            Ok(Layout {
                grid: world.grid,
                side,
                seed,
                start: ends.start,
                goal: ends.goal,
                path_length_m: plan.length_m,
                path: plan.path,
                waypoints: plan.waypoints,
            })
        })
        .collect()
}

/// Runs `policy` in `world` from `start` to `goal`, sampling every CPG tick.
fn run(cfg: &NavConfig, world: &World, start: (f64, f64), goal: (f64, f64), policy: &dyn LocalPolicy) -> crate::Result<FigureRun> {
    let mut cfg = cfg.clone();
    cfg.sample_s = cfg.local.gait.cpg.dt_s;
    let outcome = navigate(&cfg, world, start, goal, policy)?;
    let mean_speed_mps = outcome.summary.travelled_m / outcome.summary.sim_time_s.max(1e-9);
    let end = outcome.summary.sim_time_s;
    Ok(FigureRun { world: world.clone(), label: world.label.clone(), window_s: (0.0, end), mean_speed_mps, primitives: vec![], outcome })
}

impl FigureRun {
    /// Narrows the figure to `window_s` and lists the decisions in it.
    fn with_window(mut self, window_s: (f64, f64)) -> FigureRun {
        let d = &self.outcome.record.decisions;
        let end = self.outcome.summary.sim_time_s;
        self.primitives = d
            .iter()
            .enumerate()
            .filter(|(k, (t, _))| {
                let next = d.get(k + 1).map_or(end, |n| n.0);
                next > window_s.0 && *t < window_s.1
            })
            .map(|(k, (t, p))| Primitive { t_s: *t, held_s: d.get(k + 1).map_or(end, |n| n.0) - t, params: *p })
            .collect();
        self.window_s = window_s;
        self
    }
}

/// Sidewinding under the policy along a straight 5-cell corridor (15 m),
/// end to end; the joint figures show 10 s from the middle of the run.
pub fn corridor(cfg: &NavConfig, wall_height_m: f64, policy: &dyn LocalPolicy) -> crate::Result<FigureRun> {
    let world = World::maze(5, 1, 0, wall_height_m);
    let ends = world.endpoints(0, &cfg.plan, None, None, true)?;
    let run = run(cfg, &world, ends.start, ends.goal, policy)?;
    let end = run.outcome.summary.sim_time_s;
    let mid = end / 2.0;
    Ok(run.with_window(((mid - 5.0).max(0.0), (mid + 5.0).min(end))))
}

/// A corner turn under the policy: a 2×2 maze crossed diagonally has
/// exactly one route, through one corner cell, so the run turns once by
/// 90°. The window is the time the CoM spent inside the corner cell.
pub fn corner_turn(cfg: &NavConfig, wall_height_m: f64, policy: &dyn LocalPolicy, seed: u64) -> crate::Result<TurnRun> {
    let world = World::maze(2, 2, seed, wall_height_m);
    let maze = world.maze.as_ref().expect("a maze world has its maze");
    let corner_cell = [(1usize, 0usize), (0, 1)]
        .into_iter()
        .find(|&(x, y)| {
            let n = maze.neighbours(x, y);
            n.contains(&(0, 0)) && n.contains(&(1, 1))
        })
        .ok_or_else(|| crate::error::input!("the 2×2 maze of seed {seed} has no corner route (a maze defect)"))?;
    let (cx, cy) = maze.cell_centre(corner_cell.0, corner_cell.1);
    let half = maze.config.cell_m / 2.0;
    let corner = [(cx - half, cy - half), (cx + half, cy + half)];
    let ends = world.endpoints(seed, &cfg.plan, None, None, true)?;
    let run = run(cfg, &world, ends.start, ends.goal, policy)?;
    let inside: Vec<f64> = run
        .outcome
        .record
        .trajectory
        .iter()
        .filter(|s| s.com[0] > corner[0].0 && s.com[0] < corner[1].0 && s.com[1] > corner[0].1 && s.com[1] < corner[1].1)
        .map(|s| s.t)
        .collect();
    let t0 = run.outcome.record.trajectory.first().map_or(0.0, |s| s.t);
    let window = match (inside.first(), inside.last()) {
        (Some(a), Some(b)) => (a - t0, b - t0),
        _ => (0.0, run.outcome.summary.sim_time_s),
    };
    // Travel direction into and out of the corner: start → corner centre → goal.
    let heading = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1).atan2(b.0 - a.0).to_degrees();
    let headings_deg = (heading(ends.start, (cx, cy)), heading((cx, cy), ends.goal));
    Ok(TurnRun { run: run.with_window(window), corner, headings_deg })
}
