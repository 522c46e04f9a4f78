//! # slither-nav — the navigator (layer 6 of 7: above the RL task and the planner)
//!
//! The hierarchical navigator of SPEC §6 and the worlds it drives through:
//! - [`world`]: mazes and map files as one [`World`] (planner grid +
//!   simulator walls), and the start/goal rule every command shares;
//! - [`navigator`]: plan → waypoints → the local policy at its rate → CPG →
//!   PID → physics, with waypoint switching, replanning, recovery and a
//!   reason for every failure; [`outcome`]: what a run reports and records;
//! - [`eval`]: zero-shot evaluation over random mazes or map endpoints;
//!   [`figures`]: the runs behind `slither figures`; [`mod@bench`]: `slither bench`;
//!   [`suite`]: SPEC §10's tiers of evaluations, with confidence intervals;
//! - [`params`]: `--params FILE.toml` and [`RunSetup`], what every run starts from;
//!   [`NavRun`]: one run, the same from the CLI, `demo` and Python;
//! - [`trajectory`]: a run's samples, streamed to whoever wants every one and
//!   kept in memory as a bounded, evenly spaced set;
//! - [`recording`]: a run as ROS 2 topics in an MCAP file, written as it goes;
//! - [`provenance`]: what produced an output; [`shipped`]: the shipped policy.
//!
//! ```
//! use slither_nav::{NavRun, RunSetup, World, WorldFlags};
//!
//! // A 3×3 maze (9 m × 9 m), seed 1, with 1 m walls, corner to corner,
//! // with the shipped policy and no params file: `slither navigate --maze 3x3 --seed 1`.
//! let setup = RunSetup::load(None, None, &WorldFlags::default(), 1).unwrap();
//! let world = World::maze(3, 3, 1, setup.world.wall_height_m);
//! let run = NavRun::new(world, setup.cfg.clone(), setup.source.clone(), 1, None, None).unwrap();
//! let outcome = run.drive(&setup.policy).unwrap();
//! assert!(outcome.summary.reached, "{}", outcome.summary.detail);
//! assert_eq!(run.summary_json(&outcome)["reason"], "reached");
//! ```

pub mod bench;
pub mod bench_compare;
pub mod digest;
pub mod error;
pub mod eval;
pub mod figures;
pub mod knowledge;
pub mod navigator;
pub mod outcome;
pub mod params;
pub mod provenance;
pub mod recording;
pub mod run;
mod sensing;
pub mod shipped;
pub mod suite;
pub mod trajectory;
pub mod world;

pub use digest::sha256_hex;
pub use error::{NavError, Result};
pub use eval::{EvalOptions, EvalReport, EvalWorlds, LocalReport, evaluate};
pub use knowledge::Knowledge;
pub use navigator::{Guidance, LocalPolicy, NavConfig, navigate, navigate_observed};
pub use outcome::{NavOutcome, NavRecord, NavSummary, Reason, Replan, ReplanCause, ReplanCounts};
pub use params::{RunSetup, WorldFlags, callable_settings, load_params};
pub use provenance::{PolicySource, Provenance, round_floats};
pub use run::NavRun;
pub use sensing::MAP_INTERVAL_S;
pub use shipped::{SHIPPED_POLICY, load_policy, load_policy_with_source, nav_config_for};
pub use trajectory::{KEPT_SAMPLES, Sample, Thinned, TrajectoryCsv, TrajectoryRows};
pub use world::{Endpoints, Route, World, WorldSettings, WorldSource, grid_walls, maze_walls};
