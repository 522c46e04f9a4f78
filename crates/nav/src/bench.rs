//! `slither bench sim` and `slither bench learn` (SPEC §7): the physics
//! step on flat ground, in mazes and on terrain, the gait layer's share,
//! learner updates and local-navigation decisions per second. The timings
//! of one crate live in that crate's `bench` module; these compose them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;
use slither_learn::{AgentConfig, Algo, Env};
use slither_plan::{Maze, MazeConfig};
use slither_sim::bench::{time_steps, time_steps_on};

use crate::world::maze_walls;
use slither_task::{LocalNavConfig, LocalNavEnv, OBS_DIM};

/// `slither bench sim`'s figures.
#[derive(Clone, Debug, Serialize)]
pub struct SimBench {
    /// Median physics step on flat ground, µs (SPEC §7).
    pub step_us: f64,
    /// Inside a 20×20 maze, µs (SPEC §7).
    pub maze_step_us: f64,
    /// Inside a 5×5 maze, µs.
    pub maze5_step_us: f64,
    /// Inside a 50×50 maze, µs.
    pub maze50_step_us: f64,
    /// Simulated seconds per wall second on flat ground.
    pub realtime_factor: f64,
    /// CPG + 11 PIDs per physics step, µs.
    pub gait_us: f64,
    /// The gait layer as a share of a flat-ground step, %.
    pub gait_overhead_pct: f64,
    /// Each terrain's step time over flat ground's, interleaved (median of 5 rounds).
    pub terrain_vs_flat: BTreeMap<String, f64>,
    /// The step time in a 20×20 maze with the range sensor at its default
    /// rate (SPEC §9) over the same without it, in alternating batches.
    pub range_sensor_vs_none: f64,
    #[serde(skip)]
    text: String,
}

impl SimBench {
    /// Runs every timing.
    pub fn run() -> crate::Result<SimBench> {
        let (batches, steps) = (41, 500);
        let mut text = String::new();
        let flat = time_steps(vec![], 0.0, 0.0, batches, steps)?;
        let mut maze_us = Vec::new();
        for n in [5usize, 20, 50] {
            let maze = Maze::kruskal(n, n, 7, MazeConfig::default());
            let walls = maze_walls(&maze);
            let boxes = walls.len();
            // Start in the middle cell, close to the walls of a corridor.
            let (x, y) = maze.cell_centre(n / 2, n / 2);
            let t = time_steps(walls, x + 0.6, y + 1.0, batches, steps)?;
            let _ =
                writeln!(text, "maze {n}×{n} ({boxes} wall boxes): {:.3} µs/step, {:.1} contacts/step", t.median_step_us, t.mean_contacts);
            maze_us.push(t.median_step_us);
        }
        let _ = writeln!(
            text,
            "flat ground: {:.3} µs/step ({:.1} contacts/step), realtime factor {:.0}×",
            flat.median_step_us, flat.mean_contacts, flat.realtime_factor
        );
        let gait_us = slither_task::time_gait_layer(20_000)?;
        let gait_overhead_pct = 100.0 * gait_us / flat.median_step_us;
        let _ = writeln!(text, "gait layer (CPG + 11 PIDs): {gait_us:.3} µs per physics step = {gait_overhead_pct:.1}% of a step");
        let terrain_vs_flat = terrain_ratios(steps)?;
        for (spec, median) in &terrain_vs_flat {
            let _ = writeln!(text, "terrain {spec}: {median:.3} × the flat-ground step time");
        }
        let sensor = slither_sim::RangeSensorConfig::default();
        let (without, with) = range_sensor_timing(&sensor, batches, steps)?;
        let range_sensor_vs_none = with / without;
        let _ = writeln!(
            text,
            "range sensor ({} beams at {} Hz) in a 20×20 maze: {range_sensor_vs_none:.3} × the step time without",
            sensor.beams, sensor.rate_hz
        );
        Ok(SimBench {
            step_us: flat.median_step_us,
            maze_step_us: maze_us[1],
            maze5_step_us: maze_us[0],
            maze50_step_us: maze_us[2],
            realtime_factor: flat.realtime_factor,
            gait_us,
            gait_overhead_pct,
            terrain_vs_flat,
            range_sensor_vs_none,
            text,
        })
    }

    /// The report for people, a line each.
    pub fn text(&self) -> &str {
        &self.text
    }
}

/// `slither bench learn`'s figures: learner updates per second (batch 256,
/// one thread) and local-navigation decisions per second on one core.
#[derive(Clone, Debug, Serialize)]
pub struct LearnBench {
    /// Updates per second: `default` (TD3, 128-128), `paper` (DDPG, actor
    /// 512-256-128, critic 512-512-256), `paper_td3` (the paper's nets, TD3).
    pub updates_per_s: BTreeMap<&'static str, f64>,
    /// Decisions (2 s simulated each) per second, one core.
    pub decisions_per_s: f64,
}

impl LearnBench {
    /// Runs every timing (about 16 s).
    pub fn run() -> crate::Result<LearnBench> {
        use slither_learn::bench::updates_per_s;
        let act_dim = slither_gait::ACTION_DIM;
        let updates_per_s = BTreeMap::from([
            ("default", updates_per_s(OBS_DIM, act_dim, AgentConfig::default(), 3.0)?),
            ("paper", updates_per_s(OBS_DIM, act_dim, AgentConfig::paper(), 5.0)?),
            ("paper_td3", updates_per_s(OBS_DIM, act_dim, AgentConfig { algo: Algo::Td3, ..AgentConfig::paper() }, 5.0)?),
        ]);
        Ok(LearnBench { updates_per_s, decisions_per_s: decisions_per_s(3.0)? })
    }

    /// The report for people, a line each.
    pub fn text(&self) -> String {
        let u = |k: &str| self.updates_per_s.get(k).copied().unwrap_or(f64::NAN);
        format!(
            "updates/s, batch 256, one thread: default (TD3, 128-128) {:.0}, paper (DDPG, actor 512-256-128, critic 512-512-256) {:.0}, paper with TD3 {:.0}\nlocal-navigation decisions (2 s simulated) per second, one core: {:.0}\n",
            u("default"),
            u("paper"),
            u("paper_td3"),
            self.decisions_per_s
        )
    }
}

/// Each terrain's step time over flat ground's, interleaved in rounds so
/// drift in the machine's speed hits both alike; medians of the rounds.
fn terrain_ratios(steps: usize) -> crate::Result<BTreeMap<String, f64>> {
    let mut ratios: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for _ in 0..5 {
        let base = time_steps(vec![], 0.0, 0.0, 11, steps)?.median_step_us;
        for spec in ["slope:0", "rough:0.05", "slope:10", "patches:0.3-1.0"] {
            let t = time_steps_on(spec, vec![], 0.0, 0.0, 11, steps)?.median_step_us;
            ratios.entry(spec.to_string()).or_default().push(t / base);
        }
    }
    Ok(ratios
        .into_iter()
        .map(|(spec, mut r)| {
            r.sort_by(f64::total_cmp);
            (spec, r[r.len() / 2])
        })
        .collect())
}

/// Step time (µs) in a 20×20 maze without and with the range sensor,
/// alternating batch by batch.
fn range_sensor_timing(sensor: &slither_sim::RangeSensorConfig, batches: usize, steps: usize) -> crate::Result<(f64, f64)> {
    let maze = Maze::kruskal(20, 20, 7, MazeConfig::default());
    let (x, y) = maze.cell_centre(10, 10);
    Ok(slither_sim::bench::time_steps_with_range(maze_walls(&maze), x + 0.6, y + 1.0, batches, steps, sensor)?)
}

/// The fixed action decisions are timed under: a sidewinding gait.
pub const DECISION_ACTION: [f32; 7] = [0.33, -0.33, 1.0, 0.32, 0.32, 0.0, 0.0];

/// Decisions (2 s simulated each) per wall second of the default local
/// task under [`DECISION_ACTION`], over `seconds`, on one thread.
pub fn decisions_per_s(seconds: f64) -> crate::Result<f64> {
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| crate::error::input!("cannot start a one-thread pool: {e}"))?;
    pool.install(|| {
        let mut env = LocalNavEnv::new(LocalNavConfig::default())?;
        env.reset(1);
        let start = Instant::now();
        let mut n = 0;
        while start.elapsed().as_secs_f64() < seconds {
            if env.step(&DECISION_ACTION).truncated {
                env.reset(n);
            }
            n += 1;
        }
        Ok(n as f64 / start.elapsed().as_secs_f64())
    })
}
