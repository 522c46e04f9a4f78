//! `slither eval` over worlds: zero-shot navigation in random mazes or
//! between random start/goal pairs on a map, summarised overall and per maze
//! size. The local evaluation of SPEC §4 lives beside it in `slither_task::eval`.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use slither_plan::{MazeSize, PlanConfig, SideRange};

use crate::knowledge::Knowledge;
use crate::navigator::{LocalPolicy, NavConfig, navigate};
use crate::outcome::{NavOutcome, Reason, quantile};
use crate::recording::navigate_recorded;
use crate::world::{World, WorldSettings, WorldSource};

/// Where the episodes run.
#[derive(Clone, Debug)]
pub enum EvalWorlds {
    /// A fresh square maze per episode, its side uniform in `min..=max` cells.
    Mazes {
        /// Smallest side, cells.
        min: usize,
        /// Largest side, cells.
        max: usize,
        /// Walls and cells.
        world: WorldSettings,
    },
    /// Random start/goal pairs on one map, with fresh clutter per episode
    /// when it asks for some.
    Map {
        /// The map.
        world: Box<World>,
        /// Rocks per 100 m² of its free floor (SPEC §10).
        clutter_per_100m2: f64,
    },
}

impl EvalWorlds {
    /// Random start/goal pairs on the map file at `path`, with `settings`'
    /// wall height and clutter.
    pub fn map(path: &Path, settings: &WorldSettings) -> crate::Result<EvalWorlds> {
        Ok(EvalWorlds::Map { world: Box::new(World::map(path, settings.wall_height_m)?), clutter_per_100m2: settings.clutter_per_100m2 })
    }

    /// Random square mazes from `slither eval`'s flags: `size` (one side,
    /// square), or `sides` "A-B" (sides uniform in A..=B), else 4-8; sides
    /// 2..=200. An error says what was expected ("a square maze …",
    /// "A-B with …"), for the caller to name its flag.
    pub fn mazes(size: Option<MazeSize>, sides: Option<SideRange>, world: WorldSettings) -> Result<EvalWorlds, String> {
        let SideRange { min, max } = match (size, sides) {
            (Some(s), _) if s.width != s.height => return Err(format!("a square maze (eval draws N×N mazes), got {s}")),
            (Some(s), _) => SideRange::new(s.width, s.width)?,
            (None, Some(range)) => range,
            (None, None) => SideRange { min: 4, max: 8 },
        };
        Ok(EvalWorlds::Mazes { min, max, world })
    }

    /// What the episodes run on, in words.
    pub fn describe(&self) -> String {
        match self {
            EvalWorlds::Map { world, clutter_per_100m2: 0.0 } => format!("random start/goal pairs on {}", world.label),
            EvalWorlds::Map { world, clutter_per_100m2 } => {
                format!("random start/goal pairs on {}, {clutter_per_100m2} rocks per 100 m²", world.label)
            }
            EvalWorlds::Mazes { min, max, .. } => format!("random mazes {min}×{min} to {max}×{max}"),
        }
    }

    /// The worlds as provenance records them: the map's source (path and
    /// hashes), or the range of maze sides.
    pub fn source(&self) -> WorldSource {
        match self {
            EvalWorlds::Map { world, clutter_per_100m2 } => {
                let mut source = world.source.clone();
                source.set_clutter(*clutter_per_100m2);
                source
            }
            EvalWorlds::Mazes { min, max, world } => WorldSource::Mazes {
                sides: [*min, *max],
                wall_height_m: world.wall_height_m,
                cell_m: world.cell_m,
                clutter_per_100m2: world.clutter_per_100m2,
            },
        }
    }
}

/// One episode's result: what a shard of an evaluation returns
/// ([`run_episodes`]) and [`EvalReport::of_episodes`] sums up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
    /// Random endpoint pairs closer than the minimum before this one.
    pub too_close_draws: u32,
    /// Deepest penetration of a contact sphere into a wall, m.
    pub max_wall_penetration_m: f64,
    /// The same episode under full knowledge (None when it ran under full,
    /// or when [`EvalOptions::compare_to_full`] was off).
    pub full: Option<FullKnowledgeRun>,
    /// The built map's accuracy at the end (None under full knowledge).
    pub map_accuracy: Option<f64>,
    /// Replans by cause.
    pub replans_by_cause: crate::outcome::ReplanCounts,
    /// Every replan's search time, ms.
    pub replan_ms: Vec<f64>,
    /// Plan length over the smoothed CoM path
    /// ([`crate::NavSummary::path_efficiency`]).
    #[serde(default)]
    pub path_efficiency: Option<f64>,
}

/// An episode run again with the true map, to compare against.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FullKnowledgeRun {
    /// Whether it reached the goal.
    pub reached: bool,
    /// Simulated time, s.
    pub sim_time_s: f64,
}

impl EvalEpisode {
    /// This episode's time over the same episode's under full knowledge,
    /// when both reached the goal.
    pub fn time_ratio_to_full(&self) -> Option<f64> {
        self.full.filter(|f| f.reached && self.reached).map(|f| self.sim_time_s / f.sim_time_s.max(1e-9))
    }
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
    /// Random start/goal draws rejected as closer than
    /// `plan.min_endpoint_distance_m` along the plan.
    pub too_close_draws: u64,
    /// Median length of the episodes' first plans, m.
    pub median_path_length_m: Option<f64>,
    /// Wall height, m.
    pub wall_height_m: f64,
    /// What the robot knew before it moved (SPEC §9).
    pub knowledge: String,
    /// Success of the same episodes under full knowledge (None under full,
    /// or when [`EvalOptions::compare_to_full`] was off).
    pub full_success_rate: Option<f64>,
    /// Median, over episodes reached both ways, of the time over the same
    /// episode's under full knowledge (None as `full_success_rate` is).
    pub median_time_ratio_to_full: Option<f64>,
    /// Lowest end-of-run map accuracy over the episodes (None under full).
    pub min_map_accuracy: Option<f64>,
    /// Replans by cause, over all episodes.
    pub replans_by_cause: crate::outcome::ReplanCounts,
    /// Median search time of every replan of every episode, ms.
    pub replan_ms_median: Option<f64>,
    /// 99th percentile of the same, ms.
    pub replan_ms_p99: Option<f64>,
    /// Per maze size (empty on a map).
    pub by_size: Vec<SizeRow>,
    /// Every episode.
    #[serde(skip)]
    pub runs: Vec<EvalEpisode>,
}

impl EvalReport {
    /// The report as `slither eval` prints it: the totals, a row per maze
    /// size, and the seeds of the failures by reason.
    pub fn text(&self, worlds: &EvalWorlds) -> String {
        use std::fmt::Write as _;
        let secs = |t: Option<f64>, unit: &str| t.map(|t| format!("{t:.1} {unit}")).unwrap_or_else(|| "–".into());
        let mut text = format!(
            "eval: {} episodes on {}, walls {:.2} m, median plan {}: success rate {:.2}, median time {} ({} per metre of plan), {} failures ({} over a wall); deepest wall penetration {:.1} mm; endpoint draws rejected: {} not joined, {} too close\n",
            self.episodes,
            worlds.describe(),
            self.wall_height_m,
            secs(self.median_path_length_m, "m"),
            self.success_rate,
            secs(self.median_time_s, "s"),
            secs(self.median_time_per_m, "s"),
            self.failures.len(),
            self.runs_over_walls,
            self.max_wall_penetration_m * 1e3,
            self.rejected_draws,
            self.too_close_draws,
        );
        if self.knowledge != Knowledge::Full.to_string() {
            let full = self.full_success_rate.map_or_else(|| "–".into(), |f| format!("{f:.2}"));
            let ratio = self.median_time_ratio_to_full.map_or_else(|| "–".into(), |r| format!("{r:.2}×"));
            let ms = |v: Option<f64>| v.map_or_else(|| "–".into(), |v| format!("{v:.1} ms"));
            let _ = writeln!(
                text,
                "  knowledge {}: the same episodes with the true map succeed {full}; median time {ratio} theirs; map accuracy ≥ {:.3}; replans {} blocked, {} stuck, {} recovery, search median {} (p99 {})",
                self.knowledge,
                self.min_map_accuracy.unwrap_or(1.0),
                self.replans_by_cause.blocked,
                self.replans_by_cause.stuck,
                self.replans_by_cause.recovery,
                ms(self.replan_ms_median),
                ms(self.replan_ms_p99),
            );
        }
        if !self.by_size.is_empty() {
            text += "  size      episodes  success  median s/m\n";
            for row in &self.by_size {
                let _ = writeln!(
                    text,
                    "  {:<9} {:>8}  {:>7.2}  {:>10}",
                    format!("{0}×{0}", row.size),
                    row.episodes,
                    row.success_rate,
                    row.median_time_per_m.map(|t| format!("{t:.2}")).unwrap_or_else(|| "–".into())
                );
            }
        }
        let mut reasons: Vec<&str> = self.failures.iter().map(|f| f.reason.name()).collect();
        reasons.sort_unstable();
        reasons.dedup();
        for reason in reasons {
            let seeds: Vec<String> = self.failures.iter().filter(|f| f.reason.name() == reason).map(|f| f.seed.to_string()).collect();
            let _ = writeln!(text, "  {reason}: seeds {}", seeds.join(", "));
        }
        text
    }
}

/// The median every evaluation reports: the upper middle value of an even
/// count (None when empty).
pub(crate) fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[v.len() / 2])
}

fn per_m(e: &EvalEpisode) -> f64 {
    e.sim_time_s / e.path_length_m.max(1e-6)
}

/// The world of episode `seed`: a maze drawn from the seed, or the map,
/// with its clutter drawn from the seed too (rocks clear of `plan`'s
/// clearance).
pub fn episode_world(worlds: &EvalWorlds, seed: u64, plan: &PlanConfig) -> crate::Result<(World, Option<usize>)> {
    match worlds {
        EvalWorlds::Map { world, clutter_per_100m2 } => Ok(((**world).clone().with_clutter(*clutter_per_100m2, seed, plan, &[])?, None)),
        EvalWorlds::Mazes { min, max, world } => {
            let side = StdRng::seed_from_u64(seed ^ 0x51CE).random_range(*min..=*max);
            Ok((World::maze_with(side, side, seed, world.maze()).with_clutter(world.clutter_per_100m2, seed, plan, &[])?, Some(side)))
        }
    }
}

/// What an evaluation does besides driving its episodes.
#[derive(Clone, Copy, Debug)]
pub struct EvalOptions<'a> {
    /// Records each episode into this folder (which is created) as
    /// `seed_<episode seed>.mcap` (`eval --record DIR`).
    pub record: Option<&'a Path>,
    /// Drives each episode again with the true map when the knowledge is
    /// not full, for [`EvalReport::full_success_rate`] and
    /// [`EvalReport::median_time_ratio_to_full`]: it doubles such an
    /// evaluation's cost, and the suite reports neither.
    pub compare_to_full: bool,
}

impl Default for EvalOptions<'_> {
    /// No recording; compared with the true map.
    fn default() -> Self {
        EvalOptions { record: None, compare_to_full: true }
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
    options: EvalOptions,
) -> crate::Result<EvalReport> {
    if episodes == 0 {
        return Err(crate::error::input!("the number of episodes must be ≥ 1"));
    }
    let runs = run_episodes(cfg, worlds, seed, 0..episodes as u64, policy, on_episode, options)?;
    Ok(EvalReport::of_episodes(runs, worlds, cfg))
}

/// Episodes `range` of the evaluation [`evaluate`] runs with the same
/// arguments: a shard, for evaluations split across processes or
/// machines; [`EvalReport::of_episodes`] over every shard's episodes, in
/// order, is [`evaluate`]'s report.
pub fn run_episodes(
    cfg: &NavConfig,
    worlds: &EvalWorlds,
    seed: u64,
    range: std::ops::Range<u64>,
    policy: &dyn LocalPolicy,
    on_episode: &(dyn Fn() + Sync),
    options: EvalOptions,
) -> crate::Result<Vec<EvalEpisode>> {
    if let Some(dir) = options.record {
        std::fs::create_dir_all(dir).map_err(|cause| crate::NavError::Io { path: dir.display().to_string(), cause })?;
    }
    if let EvalWorlds::Map { world: w, .. } = worlds {
        // Inflated once here; every episode's copy of the map shares it.
        w.costs(&cfg.plan);
    }
    let runs: Vec<crate::Result<EvalEpisode>> = range
        .into_par_iter()
        .map(|k| {
            let episode = run_episode(cfg, worlds, seed.wrapping_add(k), policy, options);
            on_episode();
            episode
        })
        .collect();
    runs.into_iter().collect()
}

/// Episode `ep_seed`: its world, endpoints and terrain, driven by `policy`.
fn run_episode(
    cfg: &NavConfig,
    worlds: &EvalWorlds,
    ep_seed: u64,
    policy: &dyn LocalPolicy,
    options: EvalOptions,
) -> crate::Result<EvalEpisode> {
    let (world, size) = episode_world(worlds, ep_seed, &cfg.plan)?;
    let ends = world.random_endpoints(ep_seed, &cfg.plan)?;
    // Each episode on its own draw of the terrain.
    let mut cfg = cfg.clone();
    cfg.seed_run(ep_seed);
    let o: NavOutcome = match options.record {
        None => navigate(&cfg, &world, ends.start, ends.goal, policy)?,
        Some(dir) => navigate_recorded(&cfg, &world, ends.start, ends.goal, policy, &dir.join(format!("seed_{ep_seed}.mcap")))?,
    };
    let full = match cfg.knowledge {
        Knowledge::Full => None,
        _ if !options.compare_to_full => None,
        _ => {
            let full_cfg = NavConfig { knowledge: Knowledge::Full, ..cfg.clone() };
            let f = navigate(&full_cfg, &world, ends.start, ends.goal, policy)?;
            Some(FullKnowledgeRun { reached: f.summary.reached, sim_time_s: f.summary.sim_time_s })
        }
    };
    Ok(EvalEpisode {
        full,
        map_accuracy: o.summary.map_accuracy,
        replans_by_cause: o.summary.replans_by_cause,
        replan_ms: o.record.replans.iter().map(|r| r.latency_ms).collect(),
        path_efficiency: o.summary.path_efficiency,
        seed: ep_seed,
        size,
        reached: o.summary.reached,
        reason: o.summary.reason,
        sim_time_s: o.summary.sim_time_s,
        path_length_m: o.summary.path_length_m,
        rejected_draws: ends.rejected,
        too_close_draws: ends.too_close,
        max_wall_penetration_m: o.summary.max_wall_penetration_m,
    })
}

impl EvalReport {
    /// The summary of `runs` (overall, per maze size, failures).
    /// The report of `runs`, episodes of an evaluation of `worlds` with `cfg`.
    pub fn of_episodes(runs: Vec<EvalEpisode>, worlds: &EvalWorlds, cfg: &NavConfig) -> EvalReport {
        let wall_height_m = match worlds {
            EvalWorlds::Mazes { world, .. } => world.wall_height_m,
            EvalWorlds::Map { world, .. } => world.walls.first().map(|b| b.height_m).unwrap_or(0.0),
        };
        EvalReport::of(runs, wall_height_m, cfg.knowledge)
    }

    fn of(runs: Vec<EvalEpisode>, wall_height_m: f64, knowledge: Knowledge) -> EvalReport {
        let reached: Vec<&EvalEpisode> = runs.iter().filter(|e| e.reached).collect();
        // The comparison with the true map, only where every episode made it.
        let compared = knowledge != Knowledge::Full && runs.iter().all(|e| e.full.is_some());
        let mut replan_ms: Vec<f64> = runs.iter().flat_map(|e| e.replan_ms.iter().copied()).collect();
        replan_ms.sort_by(f64::total_cmp);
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
        EvalReport {
            episodes: runs.len(),
            success_rate: reached.len() as f64 / runs.len() as f64,
            median_time_s: median(reached.iter().map(|e| e.sim_time_s).collect()),
            median_time_per_m: median(reached.iter().map(|e| per_m(e)).collect()),
            failures: runs.iter().filter(|e| !e.reached).map(|e| Failure { seed: e.seed, reason: e.reason }).collect(),
            runs_over_walls: runs.iter().filter(|e| e.reason == Reason::OverWall).count(),
            max_wall_penetration_m: runs.iter().map(|e| e.max_wall_penetration_m).fold(0.0, f64::max),
            rejected_draws: runs.iter().map(|e| e.rejected_draws as u64).sum(),
            too_close_draws: runs.iter().map(|e| e.too_close_draws as u64).sum(),
            median_path_length_m: median(runs.iter().map(|e| e.path_length_m).collect()),
            wall_height_m,
            knowledge: knowledge.to_string(),
            full_success_rate: compared
                .then(|| runs.iter().filter(|e| e.full.is_some_and(|f| f.reached)).count() as f64 / runs.len() as f64),
            median_time_ratio_to_full: compared
                .then(|| median(runs.iter().filter_map(EvalEpisode::time_ratio_to_full).collect()))
                .flatten(),
            min_map_accuracy: runs.iter().filter_map(|e| e.map_accuracy).reduce(f64::min),
            replans_by_cause: runs.iter().fold(Default::default(), |sum, e| crate::outcome::ReplanCounts {
                blocked: sum.blocked + e.replans_by_cause.blocked,
                stuck: sum.stuck + e.replans_by_cause.stuck,
                recovery: sum.recovery + e.replans_by_cause.recovery,
            }),
            replan_ms_median: quantile(&replan_ms, 0.5),
            replan_ms_p99: quantile(&replan_ms, 0.99),
            by_size,
            runs,
        }
    }
}

/// `slither eval --local`: SPEC §4's local evaluation of a policy file on
/// the task its header records (60 s per goal).
#[derive(Clone, Debug, Serialize)]
pub struct LocalReport {
    /// Goals.
    pub episodes: usize,
    /// Fraction reached.
    pub success_rate: f64,
    /// Median time to reach, s, over the reached goals.
    pub median_time_s: Option<f64>,
    /// Wall time of the evaluation, s.
    pub wall_time_s: f64,
}

impl LocalReport {
    /// Runs `episodes` goals from `seed` on `nav`'s local task (for a
    /// policy file, [`crate::nav_config_for`] it).
    pub fn run(policy: &slither_learn::checkpoint::Policy, nav: &NavConfig, episodes: usize, seed: u64) -> crate::Result<LocalReport> {
        let started = std::time::Instant::now();
        let e = slither_task::local_eval(&nav.local, &|obs: &[f32]| policy.act(obs), episodes, seed, 60.0)?;
        let wall_time_s = started.elapsed().as_secs_f64();
        Ok(LocalReport { episodes: e.episodes, success_rate: e.success_rate, median_time_s: e.median_time_s, wall_time_s })
    }

    /// The task as provenance records it.
    pub fn task() -> WorldSource {
        WorldSource::Local { task: "SPEC §4: open ground, goals 1–4 m away, 60 s each".into() }
    }

    /// One line for people.
    pub fn text(&self) -> String {
        let median = self.median_time_s.map_or_else(|| "–".to_string(), |t| format!("{t:.1} s"));
        format!(
            "local evaluation: {} goals 1–4 m away, 60 s each: success rate {:.2}, median time {median}",
            self.episodes, self.success_rate
        )
    }
}
