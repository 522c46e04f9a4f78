//! What a resumable checkpoint holds beyond the networks: the run's
//! counters and its replay data.

use std::path::Path;

use serde::{Deserialize, Serialize};
use slither_learn::Replay;

use crate::error::TrainError;

/// Counters saved with a resumable checkpoint (`state.safetensors`).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Counters {
    pub(crate) format: String,
    pub(crate) env_steps: u64,
    pub(crate) updates: u64,
    pub(crate) labels: u64,
    pub(crate) episodes: u64,
    pub(crate) iteration: u64,
    pub(crate) next_eval: u64,
    pub(crate) best: f64,
    /// The best evaluation's median time to a goal, s (none before a goal
    /// is reached, and in checkpoints from before the tie-break).
    #[serde(default)]
    pub(crate) best_median_s: Option<f64>,
    /// Whether the best policy so far is one RL has trained.
    #[serde(default)]
    pub(crate) best_trained_by_rl: bool,
    pub(crate) wall_s: f64,
    pub(crate) fine_tuning: bool,
    pub(crate) divergences: u64,
}

pub(crate) const STATE_FORMAT: &str = "slither-train-state-1";

/// What a checkpoint held beyond the counters and networks.
#[derive(Default)]
pub(crate) struct Saved {
    pub(crate) replay: Option<Replay>,
    pub(crate) prior: Option<Replay>,
}

/// Refuses to resume `out`'s run under a config that differs from the one it
/// was started with (its `config.toml`) in anything but the schedule: the
/// state's tensors have the same sizes under many configs (a critic's
/// action layer, a learning rate), so a mismatch would load silently.
/// Extending the schedule to run longer is what resuming is for.
pub fn check_same_run(out: &Path, cfg: &crate::TrainConfig) -> Result<(), TrainError> {
    let saved = out.join("config.toml");
    let Ok(text) = std::fs::read_to_string(&saved) else {
        return Ok(()); // a state without its config: nothing to compare
    };
    let before =
        crate::TrainConfig::from_toml(&text).map_err(|cause| TrainError::ConfigFile { path: saved.display().to_string(), cause })?;
    let unscheduled = |c: &crate::TrainConfig| toml::Value::try_from(crate::TrainConfig { schedule: Default::default(), ..c.clone() }).ok();
    match first_difference(&unscheduled(&before), &unscheduled(cfg), String::new()) {
        None => Ok(()),
        Some(key) => Err(TrainError::Resume(format!(
            "{} was started with another `{key}` than this config's; resume with the run's own config (leave out --config) \
             or start a new run in another directory",
            out.display()
        ))),
    }
}

/// The first dotted key at which two TOML values differ.
fn first_difference(a: &Option<toml::Value>, b: &Option<toml::Value>, at: String) -> Option<String> {
    use toml::Value;
    match (a, b) {
        (Some(Value::Table(x)), Some(Value::Table(y))) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            keys.into_iter().find_map(|k| {
                let path = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
                first_difference(&x.get(k).cloned(), &y.get(k).cloned(), path)
            })
        }
        (x, y) if x == y => None,
        _ => Some(at),
    }
}

/// Refuses `resume` into a folder without a training state, before anything
/// is written into it.
pub fn check_resume(out: &Path, resume: bool) -> Result<(), TrainError> {
    let state = out.join("state.safetensors");
    if resume && !state.exists() {
        return Err(TrainError::NoCheckpoint { path: state.display().to_string() });
    }
    Ok(())
}
