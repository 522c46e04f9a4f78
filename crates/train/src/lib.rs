//! # slither-train — training (layer 6 of 7: above the RL task)
//!
//! `slither train` and `slither compare`, over the task of `slither-task`
//! and the learners of `slither-learn`:
//! - [`config`]: the recipe, one struct ([`TrainConfig`]) with every
//!   setting and its default — RLPD (TD3 with the look-ahead teacher's
//!   prior data, the shipped recipe), TD3, DDPG, BC, DAgger, DAgger + TD3+BC;
//! - [`phases`]: what each method does, phase by phase; [`migrate`]:
//!   older config files;
//! - [`mod@run`]: the loop — evaluate, checkpoint, resume — and [`metrics`],
//!   its `metrics.csv`;
//! - [`mod@compare`]: RL over CPG parameters against RL in joint space (paper Fig. 22);
//! - [`error`]: [`TrainError`], what can go wrong in either.
//!
//! ```no_run
//! // The shipped recipe, seed 1: 7–9 minutes on 2 cores.
//! let cfg = slither_train::TrainConfig::default();
//! let outcome = slither_train::train(&cfg, std::path::Path::new("slither-out/train"), false, |rows| {
//!     println!("{}", rows.last().unwrap().progress_line());
//! })
//! .unwrap();
//! println!("best local success {:.2}", outcome.best_success);
//! ```

pub mod compare;
pub mod config;
pub mod error;
pub mod method;
pub mod metrics;
pub mod migrate;
pub mod phases;
pub mod probe;
pub mod run;
pub mod sections;
pub mod state;

pub use compare::{AgentSummary, CompareConfig, CompareRow, compare, compare_json};
pub use config::TrainConfig;
pub use error::ConfigError;
pub use error::TrainError;
pub use method::Method;
pub use metrics::MetricsRow;
pub use migrate::CONFIG_VERSION;
pub use run::{TrainOutcome, machine_description, train};
pub use sections::{PriorConfig, ScheduleConfig, TeacherConfig};
