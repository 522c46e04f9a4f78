//! # slither-nav — where the layers meet
//!
//! Wires the simulator, the gait layer, the planner and the learner together:
//! open-loop gait runs (this issue), and later the local-navigation
//! environment, the hierarchical navigator and the training and evaluation
//! loops.

pub mod compare;
pub mod joint_space;
pub mod local;
pub mod navigator;
pub mod open_loop;
pub mod robot;
pub mod train;

pub use open_loop::{GaitRun, GaitSummary, run_open_loop, sweep, time_gait_layer};
pub mod world;

pub use compare::{AgentSummary, CompareConfig, CompareRow, compare};
pub use joint_space::JointSpaceEnv;
pub use local::{LocalEval, LocalNavConfig, LocalNavEnv, LocalTask, LookaheadTeacher, OBS_DIM, RewardWeights, local_eval, local_eval_in};
pub use navigator::{LocalPolicy, NavConfig, NavOutcome, Reason, Sample, navigate};
pub use robot::{Frame, FrameKind, Robot};
pub use train::{Method, MetricsRow, ScheduleConfig, TrainConfig, TrainOutcome, train};
pub use world::{grid_walls, maze_walls};
