//! # slither-nav — where the layers meet
//!
//! Wires the simulator, the gait layer, the planner and the learner together:
//! - [`robot`]: simulator + gait controller stepped as one, ego-centric frames;
//! - [`open_loop`]: fixed-parameter gait runs and the speed sweep;
//! - [`local`]: the SPEC §4 local-navigation env, the look-ahead teacher and
//!   the local evaluation; [`joint_space`]: the joint-space baseline env;
//! - [`mod@train`]: `slither train` (RLPD — TD3 with the teacher's prior
//!   data —, TD3, DDPG, BC, DAgger, DAgger + TD3+BC);
//!   [`mod@compare`]: RL-CPG vs joint-space RL;
//! - [`eval`]: zero-shot evaluation over random mazes or map endpoints,
//!   overall and per maze size; [`figures`]: the runs behind `slither figures`;
//! - [`navigator`]: the hierarchical navigator (plan → waypoints → policy →
//!   CPG → PID → physics) with replanning and failure reasons;
//! - [`params`]: `--params FILE.toml`, the planner/navigator/world settings;
//! - [`provenance`]: what produced an output (version, commit, seed, world,
//!   policy hash, parameters);
//! - [`world`]: mazes and map files as worlds (planner grid + simulator
//!   walls), random start/goal pairs; [`shipped`]: the shipped policy.

pub mod bench;
pub mod compare;
pub mod eval;
pub mod figures;
pub mod joint_space;
pub mod local;
pub mod navigator;
pub mod open_loop;
pub mod params;
pub mod provenance;
pub mod robot;
pub mod shipped;
pub mod train;
pub mod world;

pub use open_loop::{GaitRun, GaitSummary, run_open_loop, sweep, sweep_csv, sweep_text, time_gait_layer};

pub use compare::{AgentSummary, CompareConfig, CompareRow, compare, compare_json};
pub use eval::{EvalReport, EvalWorlds, LocalReport, evaluate};
pub use joint_space::JointSpaceEnv;
pub use local::{
    ArenaWalls, DomainRandomization, LagSigns, LocalEval, LocalNavConfig, LocalNavEnv, LocalTask, LookaheadTeacher, OBS_DIM, RewardWeights,
    TeacherGait, local_eval, local_eval_in,
};
pub use navigator::{LocalPolicy, NavConfig, NavOutcome, Reason, Sample, navigate};
pub use params::{RunSetup, WorldFlags, load_params};
pub use provenance::{PolicySource, Provenance, round_floats, sha256_hex};
pub use robot::{Frame, FrameKind, Robot};
pub use shipped::{SHIPPED_POLICY, load_policy, load_policy_with_source, nav_config_for};
pub use train::{Method, MetricsRow, PriorConfig, ScheduleConfig, TrainConfig, TrainOutcome, machine_description, train};
pub use world::{Endpoints, Route, World, grid_walls, maze_walls, parse_maze_size};
