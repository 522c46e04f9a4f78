//! # slither-task — the RL task (layer 5 of 7: above sim, gait, plan and learn)
//!
//! The local-navigation task of SPEC §4, the part of the navigator that
//! learns, with everything it is built from:
//! - [`robot`]: simulator + gait controller stepped as one, and the
//!   ego-centric frames observations are expressed in;
//! - [`config`], [`reward`], [`randomize`]: the task's settings, its
//!   reward, and the domain randomisation of training episodes (SPEC §8);
//!   [`realism`]: sensing and actuation errors (SPEC §10);
//! - [`mod@env`]: the environment (every 2 s the agent sets the 7 CPG
//!   parameters from 21 observations); [`teacher`]: the look-ahead teacher;
//!   [`eval`]: the local evaluation;
//! - [`joint_space`]: the joint-space baseline env (paper Fig. 22);
//! - [`maze`]: whole mazes as training worlds (the policy alone, no plan);
//! - [`open_loop`]: fixed-parameter gait runs and the speed sweep;
//! - [`record`]: what a policy file records of its training, typed.
//!
//! It knows no plans, waypoints or training loops, and mazes only as
//! training worlds: `slither-train` trains policies on it and
//! `slither-nav` drives them through worlds with a plan.
//!
//! ```
//! use slither_learn::Env;
//! use slither_task::{LocalNavConfig, LocalNavEnv, OBS_DIM};
//!
//! let mut env = LocalNavEnv::new(LocalNavConfig::default()).unwrap();
//! let obs = env.reset(7);
//! assert_eq!(obs.len(), OBS_DIM);
//! // Hold SPEC §4's sidewinding gait for one 2 s decision.
//! let sidewind = slither_gait::CpgParams::SIDEWIND.to_action().map(|a| a as f32);
//! let step = env.step(&sidewind);
//! assert!(step.reward.is_finite() && !step.terminated);
//! ```

pub mod config;
pub mod env;
pub mod eval;
pub mod joint_space;
pub mod maze;
pub mod open_loop;
pub mod randomize;
pub mod realism;
pub mod record;
pub mod reward;
pub mod robot;
pub mod teacher;

pub use config::{ArenaWalls, LocalNavConfig};
pub use env::{
    BEAMS_PER_SECTOR, Goal, LocalNavEnv, LocalTask, OBS_DIM, ObservationLayout, RANGE_FEATURE_MAX_M, RANGE_SECTORS, ResetOptions, evaluate,
    observation, range_features,
};
pub use eval::{LocalEval, local_eval, local_eval_in};
pub use joint_space::JointSpaceEnv;
pub use maze::{MazeEpisodes, maze_walls};
pub use open_loop::{GaitRun, GaitSummary, run_open_loop, sweep, sweep_csv, sweep_text, time_gait_layer};
pub use randomize::DomainRandomization;
pub use realism::{Realism, SensingErrors};
pub use record::{RecordedConfig, RecordedTask, TrainingRecord};
pub use reward::RewardWeights;
pub use robot::{Controller, Frame, FrameKind, NoObserver, Robot, TickObserver};
pub use teacher::{LagSigns, LookaheadTeacher, TeacherGait};

/// What can go wrong building or running the task.
#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// A setting is out of range; the message names it and what is allowed.
    #[error("{0}")]
    Config(String),
    /// The simulator refused its config or diverged.
    #[error(transparent)]
    Sim(#[from] slither_sim::SimError),
    /// The gait layer refused its config.
    #[error(transparent)]
    Gait(#[from] slither_gait::GaitError),
}
