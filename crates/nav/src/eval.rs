//! `slither eval` over worlds: zero-shot navigation in random mazes or
//! between random start/goal pairs on a map, summarised overall and per maze
//! size. The local evaluation of SPEC §4 lives beside it in [`crate::local`].

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

use crate::navigator::{LocalPolicy, NavConfig, NavOutcome, Reason, navigate};
use crate::world::World;

/// Where the episodes run.
#[derive(Clone, Debug)]
pub enum EvalWorlds {
    /// A fresh square maze per episode, its side uniform in `min..=max` cells.
    Mazes {
        /// Smallest side, cells.
        min: usize,
        /// Largest side, cells.
        max: usize,
        /// Wall height, m.
        wall_height_m: f64,
    },
    /// Random start/goal pairs on one map.
    Map(Box<World>),
}

/// One episode's result.
#[derive(Clone, Debug, Serialize)]
pub struct EvalEpisode {
    /// The episode's seed (maze and endpoints).
    pub seed: u64,
    /// Maze side, cells (None on a map).
    pub size: Option<usize>,
    /// Whether the goal was reached.
    pub reached: bool,
    /// Why the run ended.
    pub reason: Reason,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Length of the first A* plan, m.
    pub path_length_m: f64,
    /// Random endpoint pairs the planner could not join before this one.
    pub rejected_draws: u32,
    /// Deepest penetration of a contact sphere into a wall, m.
    pub max_wall_penetration_m: f64,
}

/// A failed episode.
#[derive(Clone, Debug, Serialize)]
pub struct Failure {
    /// The episode's seed.
    pub seed: u64,
    /// Why it failed.
    pub reason: Reason,
}

/// Success and speed for one maze size.
#[derive(Clone, Debug, Serialize)]
pub struct SizeRow {
    /// Maze side, cells.
    pub size: usize,
    /// Episodes of this size.
    pub episodes: usize,
    /// Fraction reached.
    pub success_rate: f64,
    /// Median simulated time per metre of plan over the reached ones, s/m.
    pub median_time_per_m: Option<f64>,
}

/// What `slither eval --json` prints (SPEC §7's fields first).
#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    /// Episodes run.
    pub episodes: usize,
    /// Fraction reached (an `over_wall` run is a failure).
    pub success_rate: f64,
    /// Median simulated time of the reached runs, s.
    pub median_time_s: Option<f64>,
    /// Median simulated time per metre of plan of the reached runs, s/m.
    pub median_time_per_m: Option<f64>,
    /// Every failed episode.
    pub failures: Vec<Failure>,
    /// Runs in which the body got on top of a wall (each also a failure).
    pub runs_over_walls: usize,
    /// Deepest penetration of a contact sphere into a wall over all runs, m.
    pub max_wall_penetration_m: f64,
    /// Random start/goal draws rejected because the planner could not join them.
    pub rejected_draws: u64,
    /// Wall height, m.
    pub wall_height_m: f64,
    /// Per maze size (empty on a map).
    pub by_size: Vec<SizeRow>,
    /// Every episode.
    #[serde(skip)]
    pub runs: Vec<EvalEpisode>,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[v.len() / 2])
}

fn per_m(e: &EvalEpisode) -> f64 {
    e.sim_time_s / e.path_length_m.max(1e-6)
}

/// The world of episode `seed`: a maze drawn from the seed, or the map.
pub fn episode_world(worlds: &EvalWorlds, seed: u64) -> (World, Option<usize>) {
    match worlds {
        EvalWorlds::Map(w) => ((**w).clone(), None),
        EvalWorlds::Mazes { min, max, wall_height_m } => {
            let side = StdRng::seed_from_u64(seed ^ 0x51CE).random_range(*min..=*max);
            (World::maze(side, side, seed, *wall_height_m), Some(side))
        }
    }
}

/// Runs `episodes` navigation episodes (episode k has seed `seed + k` for
/// its world, endpoints and terrain, so the result does not depend on the
/// thread count) and summarises them.
/// `on_episode` is called after each (progress bars).
pub fn evaluate(
    cfg: &NavConfig,
    worlds: &EvalWorlds,
    episodes: usize,
    seed: u64,
    policy: &dyn LocalPolicy,
    on_episode: &(dyn Fn() + Sync),
) -> anyhow::Result<EvalReport> {
    anyhow::ensure!(episodes >= 1, "the number of episodes must be ≥ 1");
    if let EvalWorlds::Map(w) = worlds {
        // Inflated once here; every episode's copy of the map shares it.
        w.costs(&cfg.plan);
    }
    let runs: Vec<anyhow::Result<EvalEpisode>> = (0..episodes as u64)
        .into_par_iter()
        .map(|k| {
            let ep_seed = seed.wrapping_add(k);
            let (world, size) = episode_world(worlds, ep_seed);
            let ends = world.random_endpoints(ep_seed, &cfg.plan)?;
            // Each episode on its own draw of the terrain.
            let mut cfg = cfg.clone();
            cfg.local.sim.terrain_seed = ep_seed;
            let o: NavOutcome = navigate(&cfg, &world, ends.start, ends.goal, policy)?;
            on_episode();
            Ok(EvalEpisode {
                seed: ep_seed,
                size,
                reached: o.reached,
                reason: o.reason,
                sim_time_s: o.sim_time_s,
                path_length_m: o.path_length_m,
                rejected_draws: ends.rejected,
                max_wall_penetration_m: o.max_wall_penetration_m,
            })
        })
        .collect();
    let runs: Vec<EvalEpisode> = runs.into_iter().collect::<anyhow::Result<_>>()?;
    let reached: Vec<&EvalEpisode> = runs.iter().filter(|e| e.reached).collect();
    let mut sizes: Vec<usize> = runs.iter().filter_map(|e| e.size).collect();
    sizes.sort_unstable();
    sizes.dedup();
    let by_size = sizes
        .into_iter()
        .map(|size| {
            let of: Vec<&EvalEpisode> = runs.iter().filter(|e| e.size == Some(size)).collect();
            let ok: Vec<f64> = of.iter().filter(|e| e.reached).map(|e| per_m(e)).collect();
            SizeRow { size, episodes: of.len(), success_rate: ok.len() as f64 / of.len() as f64, median_time_per_m: median(ok) }
        })
        .collect();
    let wall_height_m = match worlds {
        EvalWorlds::Mazes { wall_height_m, .. } => *wall_height_m,
        EvalWorlds::Map(w) => w.walls.first().map(|b| b.height_m).unwrap_or(0.0),
    };
    Ok(EvalReport {
        episodes,
        success_rate: reached.len() as f64 / episodes as f64,
        median_time_s: median(reached.iter().map(|e| e.sim_time_s).collect()),
        median_time_per_m: median(reached.iter().map(|e| per_m(e)).collect()),
        failures: runs.iter().filter(|e| !e.reached).map(|e| Failure { seed: e.seed, reason: e.reason }).collect(),
        runs_over_walls: runs.iter().filter(|e| e.reason == Reason::OverWall).count(),
        max_wall_penetration_m: runs.iter().map(|e| e.max_wall_penetration_m).fold(0.0, f64::max),
        rejected_draws: runs.iter().map(|e| e.rejected_draws as u64).sum(),
        wall_height_m,
        by_size,
        runs,
    })
}
